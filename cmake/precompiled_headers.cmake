# Precompiled headers (GCC builds only). Parsing the heavy headers every file includes -
# the standard library, Eigen, OpenCV core, spdlog, nlohmann-json and, in the tests,
# gtest - was most of a file's compile time (a test file: 11.5 s of 13 s was the front
# end), and a clean build on CI's two cores took 19 minutes. One PCH per group of
# targets with the same flags is built once and reused (REUSE_FROM).
# Clang builds (fuzz, tsan) compile without them: clang refuses a PCH whose command-line
# macros differ, and those builds double as the check that every file includes what it uses.
option(IMP_PRECOMPILE_HEADERS "Precompile the common heavy headers (GCC)" ${imp_gcc_default})

set(IMP_PCH_COMMON_HEADERS
    <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <cstring> <expected> <filesystem> <fstream>
    <functional> <map> <memory> <optional> <span> <sstream> <string> <thread> <vector>
    <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp> <opencv2/imgproc.hpp> <spdlog/spdlog.h> <nlohmann/json.hpp>)

# imp_use_pch(TARGET FROM): TARGET compiles with FROM's precompiled headers, and takes
# their libraries' usage requirements (include paths, macros): a target that links fewer
# would find the PCH's macros differ and fall back to parsing its headers, and fail where
# it lacks their include paths.
function(imp_use_pch target from)
  if(IMP_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} REUSE_FROM ${from})
    target_link_libraries(${target} PRIVATE ${from}_usage)
  endif()
endfunction()

# imp_pch_target(NAME HEADERS... LIBS... DEFINES... OPTIONS...): an object library whose
# only job is to build the PCH of HEADERS with the usage requirements of LIBS, DEFINES and
# compile OPTIONS - the macros and flags of the targets that reuse it (a PCH whose macros
# or optimization level differ is not used).
function(imp_pch_target name)
  if(NOT IMP_PRECOMPILE_HEADERS)
    return()
  endif()
  cmake_parse_arguments(P "" "" "HEADERS;LIBS;DEFINES;OPTIONS" ${ARGN})
  set(anchor ${CMAKE_CURRENT_BINARY_DIR}/${name}_anchor.cpp)
  if(NOT EXISTS ${anchor})
    file(WRITE ${anchor} "// The translation unit that builds ${name}'s precompiled headers.\n")
  endif()
  add_library(${name}_usage INTERFACE)
  target_link_libraries(${name}_usage INTERFACE ${P_LIBS})
  target_compile_definitions(${name}_usage INTERFACE ${P_DEFINES})
  target_compile_options(${name}_usage INTERFACE ${P_OPTIONS})
  add_library(${name} OBJECT ${anchor})
  target_link_libraries(${name} PRIVATE ${name}_usage)
  target_precompile_headers(${name} PRIVATE ${P_HEADERS})
endfunction()
