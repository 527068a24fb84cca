# Simulated backends of every HAL interface, with ground truth and fault injection.
# They depend on hal/, runtime/core (config text, calibration files, the product model,
# the frame pool) and libraries (OpenCV, libapriltag for tag bitmaps) - nothing else.

# Switch, encoder, haptic device and null devices.
add_library(imp_sim_inputs STATIC
  sim_switch.cpp sim_encoder.cpp sim_haptic.cpp null_devices.cpp register_inputs.cpp)
target_include_directories(imp_sim_inputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_sim_inputs PUBLIC imp_hal imp_core)

# The simulated world, its stereo camera and the replay camera.
add_library(imp_sim_camera STATIC
  trajectory.cpp scene.cpp eye_renderer.cpp sim_camera.cpp replay_camera.cpp
  register_cameras.cpp)
target_include_directories(imp_sim_camera PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_sim_camera PUBLIC imp_hal imp_core
  PRIVATE apriltag::apriltag apriltag::apriltag-utils opencv_core opencv_imgproc
          opencv_imgcodecs opencv_calib3d Threads::Threads)

add_library(imp_sim INTERFACE)
target_link_libraries(imp_sim INTERFACE imp_sim_inputs imp_sim_camera)
