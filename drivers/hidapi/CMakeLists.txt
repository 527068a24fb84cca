add_library(imp_driver_hidapi STATIC hid_report.cpp hid_devices.cpp hidapi_source.cpp hid_probe.cpp hid_probe_report.cpp)
target_include_directories(imp_driver_hidapi PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${IMP_HIDAPI_INCLUDE_DIRS})
target_link_libraries(imp_driver_hidapi PUBLIC imp_hal imp_core PRIVATE ${IMP_HIDAPI_LIBRARIES})
