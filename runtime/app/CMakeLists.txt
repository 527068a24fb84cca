# The composition root: the only place that knows drivers/ and sim_devices/. The
# drivers it registers are the ones drivers/CMakeLists.txt enabled; the calls are
# generated (registered_drivers.cmake), so adding a driver does not touch this folder.
set(IMP_REGISTERED_DRIVERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/registered_drivers.cpp)
execute_process(COMMAND ${CMAKE_COMMAND} "-DDRIVERS=${IMP_ENABLED_DRIVERS}" -DOUTPUT=${IMP_REGISTERED_DRIVERS_CPP}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/registered_drivers.cmake)

add_library(imp_app STATIC rig_builder.cpp run_setup.cpp hardware_probe.cpp
            ${IMP_REGISTERED_DRIVERS_CPP})
target_link_libraries(imp_app PUBLIC imp_hal imp_pipeline imp_haptics imp_media PRIVATE imp_sim imp_core imp_tracking imp_behavior
                      opencv_imgproc)
foreach(driver IN LISTS IMP_ENABLED_DRIVERS)
  string(TOUPPER ${driver} upper)
  target_link_libraries(imp_app PRIVATE imp_driver_${driver})
  target_compile_definitions(imp_app PUBLIC IMP_HAVE_DRIVER_${upper})
endforeach()

add_executable(imp main.cpp command.cpp run_command.cpp devices_command.cpp track_command.cpp
               bench_command.cpp bench_composition.cpp calibrate_command.cpp calibrate_color.cpp calibrate_color_live.cpp
               daemon_command.cpp systemd_protocol.cpp
               bench_video.cpp calibrate_haptic.cpp fmu_command.cpp sim_peer_command.cpp behavior_command.cpp
               capture_scene_command.cpp recover_command.cpp study_command.cpp study_simulate.cpp study_labels.cpp
               session_preview.cpp display_check.cpp
               replay_command.cpp ctl_command.cpp bench_console.cpp)
target_link_libraries(imp PRIVATE imp_app imp_core imp_tracking imp_bench imp_faults imp_ibr imp_vhmr imp_render imp_vision imp_sim_camera
                          imp_calibration_tools imp_interaction imp_color_calibration imp_behavior imp_study imp_study_report
                          imp_control imp_console imp_console_http imp_console_bench
                          CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs PkgConfig::IMP_SYSTEMD)
target_compile_definitions(imp PRIVATE IMP_VERSION="${PROJECT_VERSION}")
# The live preview of `imp calibrate color --live` (a window with trackbars): only
# this binary links highgui; without it --live says so and points at the headless mode.
find_package(OpenCV 4 QUIET COMPONENTS highgui)
if(TARGET opencv_highgui)
  target_link_libraries(imp PRIVATE opencv_highgui)
  target_compile_definitions(imp PRIVATE IMP_HAVE_HIGHGUI)
else()
  message(STATUS "imp: no OpenCV highgui - `imp calibrate color --live` is not available")
endif()
install(TARGETS imp RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/console/ DESTINATION share/imp/console)
