# The logic (switch debounce, quadrature, the merge of the lines' edges) links nothing;
# libgpiod only behind the seam (libgpiod_lines.cpp).
add_library(imp_driver_gpiod STATIC gpio_devices.cpp gpio_edge_reader.cpp libgpiod_lines.cpp gpio_probe.cpp gpio_probe_report.cpp)
target_include_directories(imp_driver_gpiod PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${IMP_LIBGPIOD_INCLUDE_DIRS})
target_link_libraries(imp_driver_gpiod PUBLIC imp_hal imp_core Threads::Threads PRIVATE ${IMP_LIBGPIOD_LIBRARIES})
