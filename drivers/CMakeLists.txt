# Real backends, one folder each; each is the only code that includes and links its
# library. Every driver is behind IMP_DRIVER_<NAME>, ON by default when its library
# is found, and its imp_driver() line below is its one registration: the composition
# root (runtime/app) links the enabled ones and calls each one's
# imp::drivers::<name>::registerBackends() (drivers/<name>/register.hpp).
set(IMP_ENABLED_DRIVERS "" CACHE INTERNAL "drivers built into imp")

# imp_driver(NAME [FOUND_VAR]): declares the option IMP_DRIVER_<NAME> (ON by default when
# FOUND_VAR is true; a driver that needs no library leaves it out) and adds the folder
# when it is ON. This line is a driver's whole registration.
function(imp_driver name)
  string(TOUPPER ${name} upper)
  set(found TRUE)
  if(ARGC GREATER 1)
    set(found ${${ARGV1}})
  endif()
  option(IMP_DRIVER_${upper} "Build the ${name} driver" ${found})
  if(IMP_DRIVER_${upper})
    if(NOT found)
      message(FATAL_ERROR "IMP_DRIVER_${upper}=ON but its library was not found")
    endif()
    add_subdirectory(${name})
    set(IMP_ENABLED_DRIVERS ${IMP_ENABLED_DRIVERS} ${name} CACHE INTERNAL "drivers built into imp")
    message(STATUS "imp: driver ${name} ON")
  else()
    message(STATUS "imp: driver ${name} OFF")
  endif()
endfunction()

# sample: the backend to copy (drivers/sample/sample_switch.hpp) - a switch fed from a
# FIFO or stdin. Always built, so that it stays valid; registered only when asked for.
add_subdirectory(sample)
option(IMP_DRIVER_SAMPLE "Register the sample driver (backend: sample, a switch read from a FIFO)" OFF)
if(IMP_DRIVER_SAMPLE)
  set(IMP_ENABLED_DRIVERS ${IMP_ENABLED_DRIVERS} sample CACHE INTERNAL "drivers built into imp")
endif()

# file: composited frames as PNG files (OpenCV imgcodecs, a hard dependency anyway).
set(IMP_HAVE_IMGCODECS ${OpenCV_FOUND})
imp_driver(file IMP_HAVE_IMGCODECS)

# gpiod: glove switch and knob encoder on GPIO lines (libgpiod 1.6). The driver is
# written against the 1.x API (gpiod_line_request_*, gpiod_line_event_read); libgpiod
# 2.0 replaced it (gpiod_request_lines, edge-event buffers) and the driver would not
# compile, so a 2.x is refused here by name rather than by a wall of compiler errors.
pkg_check_modules(IMP_LIBGPIOD QUIET libgpiod)
if(IMP_LIBGPIOD_FOUND AND IMP_LIBGPIOD_VERSION VERSION_GREATER_EQUAL 2)
  if(NOT DEFINED IMP_DRIVER_GPIOD OR IMP_DRIVER_GPIOD)
    message(FATAL_ERROR "libgpiod ${IMP_LIBGPIOD_VERSION} found, but drivers/gpiod needs libgpiod < 2 (the 1.x API; "
                        "Debian 12's libgpiod-dev is 1.6). Install libgpiod 1.6, or configure with -DIMP_DRIVER_GPIOD=OFF.")
  endif()
  set(IMP_LIBGPIOD_FOUND FALSE)
endif()
imp_driver(gpiod IMP_LIBGPIOD_FOUND)

# hidapi: glove switch and knob as HID devices (hidraw backend of hidapi).
pkg_check_modules(IMP_HIDAPI QUIET hidapi-hidraw)
imp_driver(hidapi IMP_HIDAPI_FOUND)

# evdev: a knob or switch the kernel turns into input events (libevdev), e.g. the
# Griffin PowerMate, which drivers/input/misc/powermate.c claims (no hidraw node).
pkg_check_modules(IMP_LIBEVDEV QUIET libevdev)
imp_driver(evdev IMP_LIBEVDEV_FOUND)

# v4l2: the HMD's stereo USB cameras (kernel headers from linux-libc-dev).
include(CheckIncludeFile)
check_include_file(linux/videodev2.h IMP_HAVE_V4L2_HEADERS)
imp_driver(v4l2 IMP_HAVE_V4L2_HEADERS)

# egl: the compositor's GL context - headless, an X11 window, or the HMD via DRM/KMS.
pkg_check_modules(IMP_EGL QUIET IMPORTED_TARGET egl)
imp_driver(egl IMP_EGL_FOUND)

# falcon: the Novint Falcon haptic device over libusb (its FT232 and Novint's firmware).
pkg_check_modules(IMP_LIBUSB QUIET libusb-1.0)
imp_driver(falcon IMP_LIBUSB_FOUND)

# openhaptics: 3D Systems' HD API (Touch / Phantom Omni), dlopened at run time, so it
# always builds; without libHD.so the backend says it is not installed.
imp_driver(openhaptics)
foreach(lib IMP_HAVE_V4L2_HEADERS IMP_LIBGPIOD_FOUND IMP_HIDAPI_FOUND IMP_LIBEVDEV_FOUND IMP_LIBUSB_FOUND IMP_EGL_FOUND)
  if(${lib})
    list(APPEND found_libs ${lib})
  else()
    list(APPEND missing_libs ${lib})
  endif()
endforeach()
message(STATUS "imp: libraries for the hardware drivers found: ${found_libs}; missing: ${missing_libs}")
