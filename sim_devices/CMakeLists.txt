# Simulated backends of every HAL interface, with ground truth and fault injection.
# They depend on hal/, runtime/core (config text, calibration files, the product model,
# the frame pool) and libraries (OpenCV, libapriltag for tag bitmaps) - nothing else.

# Switch, encoder, haptic device and null devices.
add_library(imp_sim_inputs STATIC
  sim_switch.cpp sim_encoder.cpp sim_haptic.cpp sim_arm.cpp null_devices.cpp replay_inputs.cpp register_inputs.cpp)
target_include_directories(imp_sim_inputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_sim_inputs PUBLIC imp_hal imp_core)

# The simulated world (its room, the arm on the desk), its stereo camera and the replay camera.
add_library(imp_sim_camera STATIC
  trajectory.cpp scenario_values.cpp scene.cpp scene_grip.cpp scene_background.cpp procedural_textures.cpp canvas_painter.cpp
  room_painter.cpp eye_renderer.cpp sim_camera.cpp replay_camera.cpp register_cameras.cpp)
target_include_directories(imp_sim_camera PUBLIC ${PROJECT_SOURCE_DIR})
# The arm the camera draws is the sim haptic device's (sim_arm.hpp).
target_link_libraries(imp_sim_camera PUBLIC imp_hal imp_core imp_sim_inputs
  PRIVATE apriltag::apriltag apriltag::apriltag-utils opencv_core opencv_imgproc
          opencv_imgcodecs opencv_calib3d Threads::Threads)

add_library(imp_sim INTERFACE)
target_link_libraries(imp_sim INTERFACE imp_sim_inputs imp_sim_camera)
