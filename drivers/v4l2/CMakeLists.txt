# V4L2 headers come with linux-libc-dev; pixel conversion uses OpenCV.
add_library(imp_driver_v4l2 STATIC v4l2_io.cpp v4l2_capture.cpp v4l2_controls.cpp stereo_pairer.cpp v4l2_stereo_camera.cpp
            v4l2_probe.cpp v4l2_probe_report.cpp v4l2_eye.cpp mjpeg_frame.cpp frame_convert.cpp)
target_include_directories(imp_driver_v4l2 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_driver_v4l2 PUBLIC imp_hal imp_core PRIVATE opencv_core opencv_imgproc
                      opencv_imgcodecs)
