# The pipeline's stages. They depend on hal/ and libraries, never on drivers/ or
# sim_devices/; runtime/app/ (added from the top level) is the composition root.

add_subdirectory(core)

add_library(imp_tracking STATIC tracking/apriltag_detector.cpp tracking/roi_tag_detector.cpp
            tracking/pose_estimator.cpp tracking/stereo_tracker.cpp tracking/pose_filter.cpp tracking/tracking_config.cpp
            tracking/detect_stage.cpp tracking/pose_stage.cpp tracking/frame_tracker.cpp)
target_link_libraries(imp_tracking PUBLIC imp_hal imp_core PRIVATE apriltag::apriltag opencv_imgproc)

# The haptic loop (issue 13): servo and physics threads, the virtual coupling, the
# watchdog; Bullet for the physics, linked here only.
add_library(imp_haptics STATIC haptics/coupling.cpp haptics/tick_clock.cpp haptics/lockstep_time.cpp
            haptics/realtime.cpp haptics/scene_config.cpp haptics/haptic_calibration.cpp haptics/haptics_config.cpp
            haptics/physics_world.cpp haptics/servo_loop.cpp haptics/physics_loop.cpp haptics/watchdog.cpp
            haptics/haptic_stats.cpp haptics/haptic_loop.cpp haptics/calibration_fit.cpp haptics/calibration_session.cpp haptics/timer_probe.cpp
            haptics/force_gain.cpp haptics/stepped_time.cpp)
target_link_libraries(imp_haptics PUBLIC imp_hal imp_core Threads::Threads PRIVATE PkgConfig::IMP_BULLET)

add_library(imp_pipeline STATIC pipeline/frame_loop.cpp pipeline/loop_run.cpp pipeline/loop_run_setup.cpp
            pipeline/degrade_policy.cpp pipeline/overlay.cpp pipeline/calibration_guide.cpp pipeline/recorder.cpp
            pipeline/raw_recording.cpp pipeline/run_stats.cpp pipeline/state_stage.cpp pipeline/haptic_bodies.cpp
            pipeline/vhmr_stage.cpp pipeline/run_section.cpp
            pipeline/frame_source.cpp pipeline/calibration_guide_feed.cpp pipeline/scene_capture.cpp pipeline/contact_sheet.cpp
            pipeline/session_feed.cpp pipeline/haptic_calibration_run.cpp pipeline/run_config_stages.cpp pipeline/rig_open.cpp pipeline/loop_health.cpp
            pipeline/haptic_setup.cpp pipeline/session_desk.cpp)
target_link_libraries(imp_pipeline PUBLIC imp_hal imp_core imp_tracking imp_interaction imp_behavior imp_render imp_haptics imp_study imp_control
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)

# Hand-based interaction (issue 4): key-colour segmentation and fingertip ...
add_library(imp_vision STATIC vision/hsi_segmenter.cpp vision/fingertip_finder.cpp)
target_link_libraries(imp_vision PUBLIC imp_hal imp_core PRIVATE opencv_core opencv_imgproc)
# ... and ray casting to the prototype's controls, glove switch and knob events.
add_library(imp_interaction STATIC interaction/ray_caster.cpp interaction/interaction.cpp interaction/hand_stage.cpp)
target_link_libraries(imp_interaction PUBLIC imp_hal imp_core imp_vision)
# Key-colour calibration (imp calibrate color).
add_library(imp_color_calibration STATIC calibration/color_calibration.cpp calibration/color_calibration_live.cpp
            calibration/color_images.cpp)
target_link_libraries(imp_color_calibration PUBLIC imp_hal imp_core imp_vision PRIVATE opencv_core opencv_imgcodecs)

# Benchmark logic above the frame loop (each `imp bench` but the fault matrix): the
# stages, the loop and the frame source, with the parts only the app can make handed in
# (bench/composition.hpp).
add_library(imp_bench STATIC bench/plot.cpp bench/pose_bound.cpp bench/tracking_bench.cpp bench/hand_alignment.cpp
            bench/detect_bench.cpp bench/vision_bench.cpp bench/vhmr_bench.cpp bench/pipeline_bench.cpp
            bench/soak_bench.cpp bench/soak_samples.cpp bench/soak_session.cpp bench/haptics_bench.cpp bench/timer_floor.cpp bench/video_bench.cpp bench/video_bench_run.cpp)
target_link_libraries(imp_bench PUBLIC imp_hal imp_core imp_pipeline imp_haptics imp_media imp_study imp_control
                      PRIVATE imp_tracking imp_vision imp_interaction imp_ibr imp_vhmr imp_render opencv_core
                      opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d opencv_aruco)

# The fault matrix of `imp bench faults` (issue 17): each fault injected on the sim rig
# through the loop prepared by the composition root, which also hands in the drivers'
# parts two rows test through a seam (runtime/faults/fault_parts.hpp).
add_library(imp_faults STATIC faults/fault_matrix.cpp faults/fault_loop.cpp faults/fault_loop_cases.cpp
            faults/fault_behavior_cases.cpp faults/fault_process_cases.cpp)
target_link_libraries(imp_faults PUBLIC imp_hal imp_core imp_pipeline imp_behavior
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)

# Calibration from images (OpenCV calib3d); uses the tag detector for tag boards.
add_library(imp_calibration_tools STATIC calibration/camera_calibration.cpp calibration/ros_camera_info.cpp)
target_link_libraries(imp_calibration_tools PUBLIC imp_hal imp_core imp_tracking
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)

add_subdirectory(behavior)
add_subdirectory(media)
add_subdirectory(study)

# The compositor (issue 6): OpenGL ES 3 through whatever GpuSurface it is given, GLM
# for the matrices, tinygltf for product bodies, OpenCV only to draw the LCD atlas.
# Its CPU parts (the LCD atlas, the output state, meshes and the glTF reader) are a library of
# their own: they read outside input, and the sanitized tier builds them without GL.
add_library(imp_render_parts STATIC render/lcd_atlas.cpp render/output_state.cpp render/mesh.cpp
            render/gltf_mesh.cpp)
target_link_libraries(imp_render_parts PUBLIC imp_hal imp_core imp_behavior
                      PRIVATE TinyGLTF::TinyGLTF opencv_core opencv_imgproc)
add_library(imp_render STATIC render/product_mesh.cpp render/compositor.cpp render/frame_readback.cpp render/render_config.cpp
            render/body_buffers.cpp render/vhmr_pass.cpp)
target_link_libraries(imp_render PUBLIC imp_render_parts imp_hal imp_core imp_core_gl imp_behavior imp_ibr imp_vhmr
                      PkgConfig::IMP_GLES PRIVATE glm::glm opencv_core opencv_imgproc)

# The image-based background (issue 14; dissertation 3.2, 6.3.1): the geometric proxy, the
# camera blend field, the scene capture dataset and its GLES 3 renderer. On hal/ and core.
add_library(imp_ibr STATIC ibr/proxy_mesh.cpp ibr/blend_field.cpp ibr/ibr_region.cpp ibr/ibr_geometry.cpp
            ibr/ibr_renderer.cpp ibr/scene_dataset.cpp ibr/ibr_config.cpp ibr/capture_selector.cpp ibr/coverage_map.cpp
            ibr/ibr_figures.cpp)
target_link_libraries(imp_ibr PUBLIC imp_hal imp_core imp_core_gl PkgConfig::IMP_GLES opencv_core
                      PRIVATE opencv_imgproc opencv_imgcodecs)

# Visuo-haptic masks (issue 14; dissertation 6.5, 6.6): the device mask D from the kinematic
# model, the mask algebra R, O, B, the hand's shift by S, the virtual tool's silhouettes.
# CPU only, on hal/ and core; the compositor (render/vhmr_pass) draws with them.
add_library(imp_vhmr STATIC vhmr/capsule_raster.cpp vhmr/device_mask.cpp vhmr/mask_algebra.cpp vhmr/hand_shift.cpp
            vhmr/tool_model.cpp vhmr/eye_masks.cpp vhmr/vhmr_settings.cpp)
target_link_libraries(imp_vhmr PUBLIC imp_hal imp_core opencv_core PRIVATE opencv_imgproc)

# The control protocol (issue 28): the daemon's socket server, the client of `imp ctl`, the
# table of requests the web console checks. On hal/ and core only.
add_library(imp_control STATIC control/requests.cpp control/control_client.cpp control/control_server.cpp)
target_link_libraries(imp_control PUBLIC imp_hal imp_core Threads::Threads)

# The web console's parts apart from HTTP (issue 28): the live view's latest-value slot and
# its JPEG, the followed timeline, the operator token and rate limits, the API's request
# checks, the session pages.
add_library(imp_console STATIC console/live_view.cpp console/timeline_feed.cpp console/access.cpp
            console/console_api.cpp console/session_pages.cpp)
target_link_libraries(imp_console PUBLIC imp_hal imp_core imp_control PRIVATE imp_study_plan opencv_core opencv_imgproc
                      opencv_imgcodecs)
# Its HTTP server (cpp-httplib, linked here and by the console bench only): the routes, the
# live view's multipart stream, the events; its pages from console/ (IMP_CONSOLE_SOURCE_DIR
# when not installed).
add_library(imp_console_http STATIC console/console_server.cpp console/console_routes.cpp)
target_link_libraries(imp_console_http PUBLIC imp_console PRIVATE PkgConfig::IMP_HTTPLIB Threads::Threads)
target_compile_definitions(imp_console_http PRIVATE IMP_CONSOLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}/console")

# `imp bench console` (issue 28): observers of the web console over HTTP (cpp-httplib's
# client), apart from imp_bench so that only this bench links the HTTP library.
add_library(imp_console_bench STATIC bench/console_bench.cpp bench/console_bench_run.cpp)
target_link_libraries(imp_console_bench PUBLIC imp_hal imp_core PRIVATE PkgConfig::IMP_HTTPLIB Threads::Threads)
# The default run config of the bench: the source tree's config/ (the oven study).
target_compile_definitions(imp_console_bench PRIVATE IMP_CONSOLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}/console")
