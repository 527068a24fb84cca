# Unity builds (GCC builds only): the files of a target compiled eight to a translation
# unit, so the heavy headers (OpenCV, Eigen, nlohmann-json, spdlog, gtest) are parsed and
# their templates instantiated once per eight files instead of once per file (issue 26: the
# clean release build took about 12 minutes on two cores). Names in anonymous namespaces
# must then differ across a target's files; the FMU models never build this way
# (runtime/behavior/models). Clang builds (fuzz, tsan) compile file by file: they are the
# check that every file includes what it uses, which a unity file would hide.
option(IMP_UNITY_BUILD "Compile each target's files in batches (GCC)" ${imp_gcc_default})
if(IMP_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()
