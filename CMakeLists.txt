cmake_minimum_required(VERSION 3.25)
project(imp VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Runtime for interactive mixed prototyping stations")

# C++23 mode for std::expected (GCC 12 has it only with -std=c++2b).
set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(IMP_BUILD_TESTS "Build the gtest suite" ON)
option(IMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IMP_FUZZ "Instrument for libFuzzer (clang) and build the harnesses of tests/fuzz" OFF)
option(IMP_TSAN "Build with ThreadSanitizer" OFF)
include(cmake/sanitizers.cmake)
# The build's speed-ups (precompiled headers, unity builds) are on by default for GCC only:
# the clang builds (fuzz, tsan) compile file by file, as the check that every file includes
# what it uses.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(imp_gcc_default ON)
else()
  set(imp_gcc_default OFF)
endif()
include(cmake/precompiled_headers.cmake)
include(cmake/unity_build.cmake)
# GCC builds link with lld where it is installed (scripts/setup installs it): GNU ld took
# about a second for each of the ~80 binaries, lld about a sixth of that (issue 26).
find_program(IMP_LD_LLD ld.lld)
option(IMP_USE_LLD "Link with lld (GCC builds)" ${imp_gcc_default})
if(IMP_USE_LLD AND IMP_LD_LLD)
  add_link_options(-fuse-ld=lld)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

# --- Dependencies: Debian 12 packages (scripts/setup installs them) -------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(apriltag REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
# JSON in and out: the control socket, the JSON-lines link, stats and --json figures.
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# The compositor (runtime/render) draws with OpenGL ES 3; EGL stays in drivers/egl.
pkg_check_modules(IMP_GLES REQUIRED IMPORTED_TARGET glesv2)
# sd_notify, the watchdog and socket activation for `imp daemon` (runtime/app only).
pkg_check_modules(IMP_SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# The daemon's web console (runtime/app only): HTTP, server-sent events, multipart JPEG.
pkg_check_modules(IMP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(glm REQUIRED)
# The haptic loop's physics (runtime/haptics): rigid bodies, contact, the tool.
pkg_check_modules(IMP_BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(TinyGLTF REQUIRED)
# The study report's F, Student t, normal and chi-squared distributions and quadrature
# (runtime/study only; header-only).
find_package(Boost 1.71 REQUIRED)

add_subdirectory(hal)
add_subdirectory(runtime)
add_subdirectory(sim_devices)
add_subdirectory(drivers)
add_subdirectory(runtime/app)
# The targets of many files compile with the runtime's precompiled headers.
foreach(target imp_core imp_tracking imp_haptics imp_pipeline imp_behavior imp_study imp_study_report imp_ibr
               imp_vhmr imp_render imp_sim_camera imp_sim_inputs imp_app imp)
  imp_use_pch(${target} imp_pch)
endforeach()

if(IMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(FILES systemd/imp.service systemd/imp.socket DESTINATION lib/systemd/system)
install(FILES systemd/70-imp.rules DESTINATION lib/udev/rules.d)
