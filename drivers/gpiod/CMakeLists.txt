# The logic (switch debounce, quadrature) links nothing; libgpiod only behind the seam.
add_library(imp_driver_gpiod STATIC gpio_devices.cpp libgpiod_lines.cpp gpio_probe.cpp)
target_include_directories(imp_driver_gpiod PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${IMP_LIBGPIOD_INCLUDE_DIRS})
target_link_libraries(imp_driver_gpiod PUBLIC imp_hal imp_core PRIVATE ${IMP_LIBGPIOD_LIBRARIES})
