# No SDK at build time: libHD.so is dlopened when the backend is asked for.
add_library(imp_driver_openhaptics STATIC hd_api.cpp hd_device.cpp hd_backend.cpp)
target_include_directories(imp_driver_openhaptics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_driver_openhaptics PUBLIC imp_hal imp_core PRIVATE ${CMAKE_DL_LIBS})
