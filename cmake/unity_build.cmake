# Unity builds (GCC builds only): the files of a library compiled sixteen to a translation
# unit (a test binary's eight: tests/CMakeLists.txt), so the heavy headers (OpenCV, Eigen,
# nlohmann-json, spdlog, gtest) are parsed and their templates instantiated once per batch
# instead of once per file (issue 26: the clean release build took about 12 minutes on two
# cores; sixteen took the libraries from 61 translation units to 43). Names in anonymous namespaces
# must then differ across a target's files; the FMU models never build this way
# (runtime/behavior/models). Clang builds (fuzz, tsan) compile file by file: they are the
# check that every file includes what it uses, which a unity file would hide.
option(IMP_UNITY_BUILD "Compile each target's files in batches (GCC)" ${imp_gcc_default})
if(IMP_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
endif()
