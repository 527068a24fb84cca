add_library(imp_driver_file STATIC file_display.cpp avi_recovery.cpp avi_chunks.cpp)
target_include_directories(imp_driver_file PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_driver_file PUBLIC imp_hal imp_core PRIVATE opencv_core opencv_imgcodecs opencv_imgproc opencv_videoio)
