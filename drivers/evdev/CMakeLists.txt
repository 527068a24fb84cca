# The logic (frames, SYN_DROPPED, the switch and knob) links nothing of its own;
# libevdev only behind the seam (libevdev_source.cpp).
add_library(imp_driver_evdev STATIC evdev_frames.cpp evdev_spec.cpp evdev_devices.cpp libevdev_source.cpp)
target_include_directories(imp_driver_evdev PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${IMP_LIBEVDEV_INCLUDE_DIRS})
target_link_libraries(imp_driver_evdev PUBLIC imp_hal imp_core PRIVATE ${IMP_LIBEVDEV_LIBRARIES})
