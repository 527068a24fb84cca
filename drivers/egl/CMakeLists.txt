# egl: the GL context the compositor draws with - headless (surfaceless/device/pbuffer)
# and, as displays, an X11 window and the HMD output through DRM/KMS + GBM.
add_library(imp_driver_egl STATIC egl_context.cpp egl_headless.cpp kms_select.cpp kms_scanout.cpp)
target_include_directories(imp_driver_egl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_driver_egl PUBLIC imp_hal PRIVATE PkgConfig::IMP_EGL PkgConfig::IMP_GLES)
