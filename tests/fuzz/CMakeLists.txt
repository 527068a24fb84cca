# Fuzz harnesses: one input format each, seeded from tests/fuzz/corpus/<name>/.
# With IMP_FUZZ (the fuzz preset, clang + libFuzzer) each runs as a fuzzer: fuzz.<name> for
# IMP_FUZZ_SECONDS in the default suite, fuzz_long.<name> for IMP_FUZZ_LONG_SECONDS in the
# long tier (`ctest --preset fuzz-long`). Without it each is linked with replay_main.cpp and
# fuzz_replay.<name> feeds it the corpus once - so the regression inputs of every crash
# fixed run in the release suite too.
set(IMP_FUZZ_SECONDS 15 CACHE STRING "Seconds per harness in the default suite (fuzz preset)")
set(IMP_FUZZ_LONG_SECONDS 600 CACHE STRING "Seconds per harness in the long tier (fuzz preset)")

# SANITIZED: the harness is in the sanitized tier of scripts/test (label sanitized, built by the
# target sanitized_tier); run_config is not, as it links the whole pipeline (imp_app).
function(imp_fuzz name)
  cmake_parse_arguments(F "SANITIZED" "" "SOURCES;LIBS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${name}.cpp ${F_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${F_LIBS})
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(NOT IMP_FUZZ)
    target_sources(${target} PRIVATE replay_main.cpp)
    add_test(NAME fuzz_replay.${name} COMMAND ${target} ${seeds})
    return()
  endif()
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  # New inputs go to the build folder; the seeds in the source tree are only read.
  set(found ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  file(MAKE_DIRECTORY ${found} ${artifacts})
  set(common -timeout=10 -rss_limit_mb=2560 -print_final_stats=1 -artifact_prefix=${artifacts}/${name}-)
  add_test(NAME fuzz.${name} COMMAND ${target} -max_total_time=${IMP_FUZZ_SECONDS} ${common} ${found} ${seeds})
  if(F_SANITIZED)
    set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz;sanitized" TIMEOUT 300)
    set_property(GLOBAL APPEND PROPERTY IMP_SANITIZED_TARGETS ${target})
  else()
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  # Run by the long tier only (IMP_LONG_TIER, set by the fuzz-long preset): a plain `ctest`
  # in this build skips it rather than fuzzing for 10 minutes.
  add_test(NAME fuzz_long.${name}
           COMMAND sh -c "[ -n \"$IMP_LONG_TIER\" ] || { echo 'the long tier: ctest --preset fuzz-long'; exit 77; }; exec \"$0\" \"$@\""
                   $<TARGET_FILE:${target}> -max_total_time=${IMP_FUZZ_LONG_SECONDS} ${common} ${found} ${seeds})
  math(EXPR long_timeout "${IMP_FUZZ_LONG_SECONDS} + 300")
  set_tests_properties(fuzz_long.${name} PROPERTIES LABELS "long;fuzz" TIMEOUT ${long_timeout} SKIP_RETURN_CODE 77)
endfunction()

imp_fuzz(run_config LIBS imp_pipeline imp_sim imp_core)
imp_fuzz(calibration SANITIZED LIBS imp_core)
imp_fuzz(model_description SANITIZED LIBS imp_behavior)
imp_fuzz(fmu_archive SANITIZED LIBS imp_behavior)
imp_fuzz(tcp_raw_frames SANITIZED LIBS imp_behavior)
imp_fuzz(tcp_json_lines SANITIZED LIBS imp_behavior)
# The server lives in the imp binary; its framing is compiled in here directly.
imp_fuzz(control_requests SANITIZED SOURCES ${PROJECT_SOURCE_DIR}/runtime/control/control_server.cpp LIBS imp_core imp_hal)
imp_fuzz(gltf SANITIZED LIBS imp_render_parts)
if(TARGET imp_driver_v4l2)
  imp_fuzz(camera_frames SANITIZED LIBS imp_driver_v4l2 opencv_core)
endif()
