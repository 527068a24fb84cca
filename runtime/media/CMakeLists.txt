# Session video (issue 27): FFmpeg's libavcodec/libavformat/libswscale (Debian's FFmpeg 5.1)
# are included and linked here only - the stream encoder, its thread, the reader.
pkg_check_modules(IMP_FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
add_library(imp_media STATIC video_settings.cpp stream_encoder.cpp encoder_thread.cpp video_reader.cpp)
target_include_directories(imp_media PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_media PUBLIC imp_hal imp_core opencv_core Threads::Threads PRIVATE PkgConfig::IMP_FFMPEG)
