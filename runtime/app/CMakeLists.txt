# The composition root: the only place that knows drivers/ and sim_devices/.
add_library(imp_app STATIC rig_builder.cpp)
target_link_libraries(imp_app PUBLIC imp_hal imp_pipeline PRIVATE imp_sim imp_log)
foreach(driver IN LISTS IMP_ENABLED_DRIVERS)
  string(TOUPPER ${driver} upper)
  target_link_libraries(imp_app PRIVATE imp_driver_${driver})
  target_compile_definitions(imp_app PRIVATE IMP_HAVE_DRIVER_${upper})
endforeach()

add_executable(imp main.cpp behavior_setup.cpp bench_command.cpp fmu_command.cpp sim_peer_command.cpp)
target_link_libraries(imp PRIVATE imp_app imp_behavior imp_config imp_log CLI11::CLI11)
target_compile_definitions(imp PRIVATE IMP_VERSION="${PROJECT_VERSION}")
install(TARGETS imp RUNTIME DESTINATION bin)
