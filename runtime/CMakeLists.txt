# The pipeline's stages. They depend on hal/ and libraries, never on drivers/ or
# sim_devices/; runtime/app/ (added from the top level) is the composition root.

add_library(imp_log STATIC common/log.cpp)
target_include_directories(imp_log PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_log PUBLIC spdlog::spdlog)

add_library(imp_json STATIC common/json_object.cpp)
target_link_libraries(imp_json PUBLIC imp_hal)

file(GLOB_RECURSE IMP_CONFIG_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/*.yaml)
set(IMP_EMBEDDED_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cpp)
add_custom_command(
  OUTPUT ${IMP_EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DCONFIG_DIR=${PROJECT_SOURCE_DIR}/config -DOUTPUT=${IMP_EMBEDDED_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/config/embed_config.cmake
  DEPENDS ${IMP_CONFIG_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/config/embed_config.cmake
  COMMENT "Embedding config/ into the imp binary")

add_library(imp_config STATIC config/config_files.cpp config/yaml_loader.cpp config/geometry_params.cpp
            ${IMP_EMBEDDED_CPP})
target_include_directories(imp_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_config PUBLIC imp_hal PRIVATE yaml-cpp)
target_compile_definitions(imp_config PUBLIC IMP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

add_library(imp_calibration STATIC calibration/calibration_io.cpp)
target_link_libraries(imp_calibration PUBLIC imp_hal PRIVATE imp_config opencv_core)

add_library(imp_tracking STATIC tracking/apriltag_detector.cpp tracking/roi_tag_detector.cpp tracking/board.cpp
            tracking/pose_estimator.cpp
            tracking/stereo_tracker.cpp tracking/pose_filter.cpp tracking/tracking_config.cpp)
target_link_libraries(imp_tracking PUBLIC imp_hal PRIVATE imp_config apriltag::apriltag)

add_library(imp_pipeline STATIC pipeline/frame_loop.cpp pipeline/degrade_policy.cpp pipeline/overlay.cpp pipeline/recorder.cpp
            pipeline/run_stats.cpp pipeline/behavior_bridge.cpp)
target_link_libraries(imp_pipeline PUBLIC imp_hal imp_tracking imp_interaction imp_behavior imp_render imp_log
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)

# Hand-based interaction (issue 4): key-colour segmentation and fingertip ...
add_library(imp_vision STATIC vision/hsi_segmenter.cpp vision/fingertip_finder.cpp)
target_link_libraries(imp_vision PUBLIC imp_hal PRIVATE opencv_core opencv_imgproc)
# ... and ray casting to the prototype's controls, glove switch and knob events.
add_library(imp_interaction STATIC interaction/prototype_model.cpp interaction/ray_caster.cpp
            interaction/interaction.cpp interaction/hand_stage.cpp)
target_link_libraries(imp_interaction PUBLIC imp_hal imp_vision imp_log)
# Key-colour calibration (imp calibrate color).
add_library(imp_color_calibration STATIC calibration/color_calibration.cpp calibration/color_calibration_live.cpp)
target_link_libraries(imp_color_calibration PUBLIC imp_hal imp_vision)

add_library(imp_bench STATIC bench/plot.cpp bench/pose_bound.cpp bench/tracking_bench.cpp)
target_link_libraries(imp_bench PUBLIC imp_hal PRIVATE imp_tracking opencv_core opencv_imgproc opencv_imgcodecs
                      opencv_calib3d)

# Calibration from images (OpenCV calib3d); uses the tag detector for tag boards.
add_library(imp_calibration_tools STATIC calibration/camera_calibration.cpp calibration/ros_camera_info.cpp)
target_link_libraries(imp_calibration_tools PUBLIC imp_hal imp_tracking
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)

add_subdirectory(behavior)

# The compositor (issue 6): OpenGL ES 3 through whatever GpuSurface it is given, GLM
# for the matrices, tinygltf for product bodies, OpenCV only to draw the LCD atlas.
add_library(imp_render STATIC render/gl_program.cpp render/lcd_atlas.cpp render/output_state.cpp render/mesh.cpp
            render/product_mesh.cpp render/gltf_mesh.cpp render/compositor.cpp render/render_config.cpp)
target_link_libraries(imp_render PUBLIC imp_hal imp_interaction imp_behavior PkgConfig::IMP_GLES
                      PRIVATE imp_config glm::glm TinyGLTF::TinyGLTF opencv_core opencv_imgproc)
