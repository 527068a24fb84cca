# egl: the GL context the compositor draws with - headless (surfaceless/device/pbuffer)
# and, as displays, an X11 window (egl-window) and the HMD through DRM/KMS + GBM
# (egl-kms). Each display needs its own library; without it that backend is built as
# a stub that says so, and the rest of the driver still builds.
# GLOBAL: the egl-window tests read the window back through Xlib as well.
pkg_check_modules(IMP_X11 QUIET IMPORTED_TARGET GLOBAL x11>=1.7.99)  # XSetIOErrorExitHandler
pkg_check_modules(IMP_GBM QUIET IMPORTED_TARGET gbm)
pkg_check_modules(IMP_LIBDRM QUIET IMPORTED_TARGET libdrm)

add_library(imp_driver_egl STATIC egl_context.cpp egl_headless.cpp egl_device_choice.cpp image_quads.cpp surface_display.cpp
            kms_select.cpp kms_scanout.cpp kms_modifiers.cpp kms_device.cpp egl_kms.cpp register_egl.cpp)
target_include_directories(imp_driver_egl PUBLIC ${PROJECT_SOURCE_DIR})
# EGL PUBLIC: egl_context.hpp speaks EGL types, and the tests check which context is current.
target_link_libraries(imp_driver_egl PUBLIC imp_hal imp_core imp_core_gl PkgConfig::IMP_EGL PRIVATE PkgConfig::IMP_GLES)

if(IMP_X11_FOUND)
  target_sources(imp_driver_egl PRIVATE egl_window.cpp)
  target_link_libraries(imp_driver_egl PRIVATE PkgConfig::IMP_X11)
  # PUBLIC: the tests skip what the build left out.
  target_compile_definitions(imp_driver_egl PUBLIC IMP_EGL_HAVE_X11)
  message(STATUS "imp: egl-window ON (x11 ${IMP_X11_VERSION})")
else()
  message(STATUS "imp: egl-window OFF (pkg-config x11 >= 1.7.99 not found)")
endif()

if(IMP_GBM_FOUND AND IMP_LIBDRM_FOUND)
  target_sources(imp_driver_egl PRIVATE kms_io.cpp)
  target_link_libraries(imp_driver_egl PRIVATE PkgConfig::IMP_GBM PkgConfig::IMP_LIBDRM)
  target_compile_definitions(imp_driver_egl PUBLIC IMP_EGL_HAVE_KMS)
  message(STATUS "imp: egl-kms ON (gbm ${IMP_GBM_VERSION}, libdrm ${IMP_LIBDRM_VERSION})")
else()
  message(STATUS "imp: egl-kms OFF (pkg-config gbm and libdrm not both found)")
endif()
