# The kinematics and packets need no libusb, but they are the Falcon's alone: one library.
add_library(imp_driver_falcon STATIC falcon_packet.cpp falcon_firmware.cpp falcon_kinematics.cpp
            falcon_device.cpp falcon_backend.cpp libusb_usb.cpp)
target_include_directories(imp_driver_falcon PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${IMP_LIBUSB_INCLUDE_DIRS})
target_link_libraries(imp_driver_falcon PUBLIC imp_hal imp_core PRIVATE ${IMP_LIBUSB_LIBRARIES})
