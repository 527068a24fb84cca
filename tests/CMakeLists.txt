find_package(GTest REQUIRED)
include(GoogleTest)

# imp_test(NAME SOURCES... LIBS ... LABELS ... RUNS ... [PREFIX P]): one gtest binary, its tests
# discovered by ctest (named P<Suite>.<Test>: a prefix lets `ctest -R` pick a binary's tests by
# one word). RUNS names the targets its tests run or load (the imp binary, FMUs, a fake
# library): the build of all and of the tiers builds them, but the binary's own files do not
# wait for them to compile - an add_dependencies would hold them until imp is linked, at the
# end of the build.
# Label "long": the long tier only. Label "threads": the threaded parts (behaviour thread, control
# server, V4L2 reopen, the frame loop's threads, the haptic loop's servo, physics and watchdog
# threads, a session's video encoder) that `ctest --preset tsan` runs under ThreadSanitizer.
# Label "sanitized": the sanitized tier of scripts/test (`ctest --preset sanitized`): the tests of
# the libraries that read outside input, which build without the imp binary; the target
# sanitized_tier builds exactly them (and the fuzz harnesses), so the tier fits the CI budget.
# The tests' own code is compiled without optimization in a GCC release build (issue 26: the
# 96 test files were 416 of the clean build's 1035 CPU-seconds, and -O0 compiles one in 0.58 of
# -O3's time); the libraries they test keep the build type's -O3, and so do the benchmarks.
# Clang builds (fuzz, tsan) keep their own flags.
if(imp_gcc_default AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(IMP_TEST_OPTIONS -O0)
endif()
# The tests' precompiled headers: the runtime's and gtest, with the tests' macros and flags.
imp_pch_target(imp_test_pch HEADERS ${IMP_PCH_COMMON_HEADERS} <gtest/gtest.h>
               LIBS GTest::gtest imp_hal spdlog::spdlog opencv_core opencv_imgproc nlohmann_json::nlohmann_json Eigen3::Eigen
               DEFINES IMP_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                       IMP_BINARY_DIR="${PROJECT_BINARY_DIR}"
               OPTIONS ${IMP_TEST_OPTIONS})

function(imp_test name)
  cmake_parse_arguments(T "" "PREFIX" "SOURCES;LIBS;LABELS;RUNS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  # Eight files to a unit, not the libraries' sixteen: an edited test recompiles its batch.
  set_target_properties(${name} PROPERTIES UNITY_BUILD_BATCH_SIZE 8)
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${IMP_TEST_OPTIONS})
  imp_use_pch(${name} imp_test_pch)
  target_compile_definitions(${name} PRIVATE IMP_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                                             IMP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${T_PREFIX}" TEST_LIST ${name}_TESTS)
  # The labels are set by a file ctest reads after the discovered tests: through
  # gtest_discover_tests' PROPERTIES a second label would be read as a property name.
  if(T_LABELS)
    set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    file(WRITE ${labels_file} "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  endif()
  set_property(TARGET ${name} PROPERTY IMP_TEST_RUNS ${T_RUNS})
  if("sanitized" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY IMP_SANITIZED_TARGETS ${name})
  endif()
  if("threads" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY IMP_THREADS_TARGETS ${name})
  endif()
endfunction()

# The test binaries are few and each holds many files (issue 26): a translation unit costs
# about 1.5 s before its first line - the precompiled headers' deferred template work - and
# each binary a link and a test discovery, so the files that need the same labels and the
# same built targets share a binary. A binary waits for what it depends on (the imp binary,
# the FMUs) before it compiles, so the tests that run `imp` are binaries of their own.

# The libraries that read outside input, built without the imp binary (label sanitized): the
# HAL and its parameter tree, the config loader, JSON, the product model, glTF and the render
# parts, the fuzzers' findings, the sample series.
imp_test(sanitized_test
         SOURCES hal_lifecycle_test.cpp hal_registry_test.cpp param_tree_test.cpp switch_debouncer_test.cpp
                 yaml_loader_test.cpp file_write_test.cpp json_test.cpp product_model_test.cpp
                 render_parts_test.cpp fuzz_findings_test.cpp sample_series_test.cpp
         LIBS imp_hal imp_core imp_behavior imp_render_parts LABELS sanitized)

# The same, threaded (labels threads and sanitized): the FMU host, its crash guard and the TCP
# links; the V4L2 driver against the fake uvcvideo.
set(sanitized_threads_sources hot_mixer_fmu_test.cpp behavior_link_test.cpp tcp_link_test.cpp
    oven_fmu_test.cpp model_crash_test.cpp)
set(sanitized_threads_libs imp_behavior imp_core PkgConfig::LIBZIP)
if(TARGET imp_driver_v4l2)
  list(APPEND sanitized_threads_sources v4l2_driver_test.cpp fake_uvcvideo.cpp)
  list(APPEND sanitized_threads_libs imp_driver_v4l2 opencv_core opencv_imgcodecs)
endif()
imp_test(sanitized_threads_test SOURCES ${sanitized_threads_sources} LIBS ${sanitized_threads_libs}
         LABELS threads sanitized RUNS faulty_fmu)
imp_fmu(faulty SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fmus/faulty.c DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/fmus/faulty.xml
        TEST_ONLY)

# The threaded parts (label threads, run under TSan by `ctest --preset tsan`): the stereo
# pair's slot, the haptic loop (coupling, watchdog, config, calibration, force gain, the timer
# probe, the loop closed on the sim arm), the session video encoder, the web console, the GPIO
# driver.
set(threads_sources eye_pair_test.cpp haptics_coupling_test.cpp haptics_watchdog_test.cpp
    haptics_config_test.cpp haptics_calibration_test.cpp haptics_force_gain_test.cpp
    haptics_timer_probe_test.cpp haptics_sim_test.cpp media_test.cpp console_test.cpp)
set(threads_libs imp_haptics imp_pipeline imp_sim_inputs imp_media imp_console imp_core opencv_core opencv_imgproc
    opencv_imgcodecs Threads::Threads)
if(TARGET imp_driver_gpiod)
  list(APPEND threads_sources gpiod_driver_test.cpp gpiod_merge_test.cpp)
  list(APPEND threads_libs imp_driver_gpiod)
endif()
imp_test(threads_test SOURCES ${threads_sources} LIBS ${threads_libs} LABELS threads)

# The unit tests of the stages and drivers (no label): simulated inputs and camera,
# record/replay, tracking, calibration, vision, interaction, the contact sheet, the daemon's
# session desk, the sim haptic desk, IBR and VHMR masks, the bench's helpers, the haptic
# physics, the device drivers against their fakes.
set(unit_sources sim_switch_test.cpp sim_encoder_test.cpp sim_haptic_test.cpp null_devices_test.cpp
    sim_camera_test.cpp record_replay_test.cpp tracking_test.cpp tracking_bench_test.cpp pose_filter_test.cpp
    calibration_test.cpp vision_test.cpp interaction_test.cpp hand_sim_test.cpp contact_sheet_test.cpp
    session_desk_test.cpp sim_haptic_desk_test.cpp ibr_test.cpp scene_dataset_test.cpp vhmr_test.cpp
    hand_alignment_test.cpp soak_samples_test.cpp timer_floor_test.cpp fault_rows_test.cpp haptics_force_audit_test.cpp haptics_servo_alloc_test.cpp
    haptics_physics_test.cpp sample_driver_test.cpp)
set(unit_libs imp_sim_inputs imp_sim_camera imp_tracking imp_pipeline imp_bench imp_calibration_tools imp_vision
    imp_interaction imp_color_calibration imp_ibr imp_vhmr imp_haptics imp_faults imp_driver_sample imp_core
    opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads ${CMAKE_DL_LIBS})
foreach(driver falcon evdev hidapi)
  if(TARGET imp_driver_${driver})
    list(APPEND unit_sources ${driver}_driver_test.cpp)
    list(APPEND unit_libs imp_driver_${driver})
  endif()
endforeach()
if(TARGET imp_driver_falcon)
  list(APPEND unit_sources falcon_reference_test.cpp)
endif()
if(TARGET imp_driver_v4l2 AND TARGET imp_driver_hidapi AND TARGET imp_driver_gpiod)
  list(APPEND unit_sources devices_probe_test.cpp)
  list(APPEND unit_libs imp_driver_v4l2 imp_driver_gpiod)
endif()
if(TARGET imp_driver_openhaptics)
  list(APPEND unit_sources openhaptics_driver_test.cpp)
  list(APPEND unit_libs imp_driver_openhaptics)
endif()
imp_test(unit_test SOURCES ${unit_sources} LIBS ${unit_libs})
if(TARGET imp_driver_openhaptics)
  # The fake libHD is loaded by path, as the real one would be, never linked.
  add_library(fake_hd SHARED fake_libhd/fake_hd.cpp)
  target_link_libraries(fake_hd PRIVATE Threads::Threads)
  target_compile_definitions(unit_test PRIVATE IMP_FAKE_LIBHD="$<TARGET_FILE:fake_hd>")
  set_property(TARGET unit_test APPEND PROPERTY IMP_TEST_RUNS fake_hd)
endif()

# The GLES parts on llvmpipe: the headless context, the displays (egl-kms against a fake
# KmsIo always; egl-window on Xvfb where the driver has X11 - skipped when Xvfb is not
# installed), the compositor, the IBR renderer, the compositor's VHMR passes against the
# sim's true view without the device.
if(TARGET imp_driver_egl)
  set(gl_sources egl_headless_test.cpp egl_kms_test.cpp compositor_test.cpp ibr_render_test.cpp
      vhmr_compositor_test.cpp)
  set(gl_libs imp_driver_egl imp_render imp_ibr imp_vhmr imp_sim_camera imp_core PkgConfig::IMP_GLES
      opencv_core opencv_imgproc opencv_imgcodecs)
  if(TARGET PkgConfig::IMP_X11)
    list(APPEND gl_sources egl_display_test.cpp x11_probe.cpp)
    list(APPEND gl_libs PkgConfig::IMP_X11)
  endif()
  imp_test(gl_test SOURCES ${gl_sources} LIBS ${gl_libs})
endif()

# The frame loop with the app's composition: its threads (label threads); VHMR in the loop
# (the device erased on tracked frames, plain video when it would overrun) and the AR
# guidance of `imp calibrate haptic` (the red ring on the asked-for corner).
imp_test(frame_loop_test SOURCES frame_loop_test.cpp LIBS imp_app imp_pipeline imp_sim imp_behavior imp_core LABELS threads
         RUNS faulty_fmu)
imp_test(app_loop_test SOURCES vhmr_frame_loop_test.cpp calibration_guide_test.cpp
         LIBS imp_app imp_pipeline imp_sim imp_ibr imp_sim_camera imp_core opencv_imgproc)

# The command lines, each run as a user would run `imp`: the CLI, `imp export-ros`, `imp fmu`
# on bad archives and the FMI 2.0 host's conformance, the benchmarks on small inputs, issue
# 17's bad inputs (exit 2 naming the key, or the right result), `imp capture-scene` live and
# from a recording, `imp recover-video`, a full disk, `imp haptics`, the daemon's raw sessions
# replayed by `imp replay`.
set(cli_sources cli_test.cpp ros_camera_info_test.cpp fmu_cli_test.cpp fmu_errors_test.cpp
    fmi_conformance_test.cpp bench_cli_test.cpp hostile_input_test.cpp capture_scene_cli_test.cpp
    vhmr_bench_cli_test.cpp full_disk_test.cpp haptics_cli_test.cpp daemon_replay_test.cpp)
set(cli_libs imp_calibration_tools imp_behavior imp_ibr imp_sim_camera imp_haptics imp_core PkgConfig::LIBZIP
    opencv_core opencv_imgproc)
if(TARGET imp_driver_file)
  list(APPEND cli_sources avi_recovery_test.cpp)
  list(APPEND cli_libs imp_driver_file opencv_videoio)
endif()
imp_test(cli_test SOURCES ${cli_sources} LIBS ${cli_libs}
         RUNS imp imp_fmus conformance_fmu conformance_fixed_fmu conformance_nostatus_fmu)
# The daemon and `imp ctl` against a real daemon (label threads).
imp_test(daemon_test SOURCES daemon_test.cpp daemon_sessions_test.cpp ctl_test.cpp LIBS imp_control imp_hal imp_core LABELS threads RUNS imp)

# The study (issue 16), its tests named study.*: the study file, success conditions, the knob's
# detents binding, the scripted participant and the oven on the sim rig; the statistics against
# Tables 5.1-5.4 and tabulated studentized range values, the timeline reader, the report of a
# synthetic study; end to end on the sim rig (`imp study simulate`, `imp replay`, a killed
# session) and `imp study` from the command line. The session's threads are a binary of their own.
imp_test(study_test PREFIX "study."
         SOURCES study_condition_test.cpp study_file_test.cpp detent_binding_test.cpp participant_script_test.cpp
                 study_sim_test.cpp study_statistics_test.cpp study_report_test.cpp study_run_test.cpp study_cli_test.cpp
         LIBS imp_study_plan imp_study_report imp_app imp_pipeline imp_sim imp_behavior imp_media imp_core
              opencv_core opencv_imgcodecs Boost::headers
         RUNS imp imp_fmus)
imp_test(study_session_test PREFIX "study." SOURCES study_session_test.cpp LIBS imp_study imp_study_report imp_core opencv_videoio
         LABELS threads)

add_test(NAME systemd_units COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_units_check.sh ${PROJECT_SOURCE_DIR}
         $<TARGET_FILE:imp>)
# The DeviceAllow check can fail: a planted unit with the directory form is refused.
add_test(NAME systemd_units_device_allow_planted
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_units_check.sh --device-allow
                 ${CMAKE_CURRENT_SOURCE_DIR}/systemd_planted/dri-directory.service)
set_tests_properties(systemd_units_device_allow_planted PROPERTIES
                     PASS_REGULAR_EXPRESSION "DeviceAllow=/dev/dri is neither a char-/block- class nor a device node")

# The layering of DESIGN.md, read off the #include lines; and the check itself, which
# must fail on a planted violation and name its file and line.
add_test(NAME include_rules COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rules/check.cmake)
add_test(NAME include_rules_catches_a_planted_violation
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/include_rules/planted
         -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rules/check.cmake)
set_tests_properties(include_rules_catches_a_planted_violation PROPERTIES PASS_REGULAR_EXPRESSION
  "drivers/bad/bad_driver.cpp:3: #include \"runtime/pipeline/frame_loop.hpp\": drivers/bad/ includes hal/, runtime/core/ and its own folder only")

# docs/architecture.md names every folder, and its may-include cells are the include rules
# (check.cmake reads the stage rows; the others must say what check.cmake enforces). The
# planted page leaves out drivers/sample/ and lets hal/ include runtime/core/.
add_test(NAME architecture_doc COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture_doc/check.cmake)
add_test(NAME architecture_doc_catches_a_missing_row
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DDOC=${CMAKE_CURRENT_SOURCE_DIR}/architecture_doc/planted.md
         -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture_doc/check.cmake)
set_tests_properties(architecture_doc_catches_a_missing_row PROPERTIES PASS_REGULAR_EXPRESSION
  "drivers/sample/ is on disk but has no row in [^\n]*planted.md")
add_test(NAME architecture_doc_catches_a_wrong_rule
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DDOC=${CMAKE_CURRENT_SOURCE_DIR}/architecture_doc/planted.md
         -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture_doc/check.cmake)
set_tests_properties(architecture_doc_catches_a_wrong_rule PROPERTIES PASS_REGULAR_EXPRESSION
  "hal/: may include 'itself, runtime/core/' in [^\n]*planted.md, but check.cmake's rule is 'itself'")

# FMI 2.0 host conformance: one test model (tests/fmus/conformance.c), three builds of it —
# variable communication step; fixed step only; and without the status functions.
foreach(variant conformance conformance_fixed conformance_nostatus)
  set(FMU_ID ${variant})
  set(FMU_GUID "{${variant}-test-only}")
  set(VARIABLE_STEP true)
  if(variant STREQUAL "conformance_fixed")
    set(VARIABLE_STEP false)
  endif()
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/fmus/conformance.xml.in ${CMAKE_CURRENT_BINARY_DIR}/fmus/${variant}.xml
                 @ONLY)
  imp_fmu(${variant} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fmus/conformance.c
          DESCRIPTION ${CMAKE_CURRENT_BINARY_DIR}/fmus/${variant}.xml
          RESOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fmus/conformance_resources/greeting.txt TEST_ONLY)
  target_compile_definitions(${variant} PRIVATE CONFORMANCE_GUID="${FMU_GUID}")
endforeach()
target_compile_definitions(conformance_fixed PRIVATE CONFORMANCE_FIXED_STEP)
target_link_options(conformance_nostatus PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/fmus/nostatus.map)
set_property(TARGET conformance_nostatus APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fmus/nostatus.map)

# The benchmark command lines on their full runs (the long tier: `ctest --preset long`, about
# 5 minutes on a 2-core machine; cli_test runs them on small inputs).
imp_test(long_tier_test SOURCES long_tier_test.cpp LIBS imp_core LABELS long RUNS imp imp_fmus)
# They run only with IMP_LONG_TIER set (the long preset): a plain `ctest` reports them skipped.
set(long_skip_file ${CMAKE_CURRENT_BINARY_DIR}/long_tier_test_skip.cmake)
file(WRITE ${long_skip_file} "if(long_tier_test_TESTS)\n  set_tests_properties(\${long_tier_test_TESTS} PROPERTIES SKIP_REGULAR_EXPRESSION \"\\\\[  SKIPPED \\\\]\")\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${long_skip_file})

add_subdirectory(fuzz)

# The web console (issue 28): its HTTP surface, and the operator's and an observer's pages in
# headless chromium (chromium-driver, python3-selenium); the screenshot is left in the build dir.
# Debian's python3 (python3-selenium is installed for it), not one a version manager put first.
find_program(IMP_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(IMP_PYTHON3)
  add_test(NAME console_http COMMAND ${IMP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/console/http_test.py
           --imp $<TARGET_FILE:imp> --config-dir ${PROJECT_SOURCE_DIR}/config --web-root ${PROJECT_SOURCE_DIR}/console)
  add_test(NAME console_browser COMMAND ${IMP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/console/browser_test.py
           --imp $<TARGET_FILE:imp> --config-dir ${PROJECT_SOURCE_DIR}/config --artefacts ${PROJECT_BINARY_DIR}/artefacts)
  # `imp run --preview`'s keys pressed under Xvfb with xdotool (skipped without them or highgui).
  add_test(NAME preview_keys COMMAND ${IMP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/console/preview_keys_test.py
           --imp $<TARGET_FILE:imp> --config-dir ${PROJECT_SOURCE_DIR}/config)
  set_tests_properties(console_http console_browser preview_keys PROPERTIES TIMEOUT 180)
  set_tests_properties(preview_keys PROPERTIES SKIP_RETURN_CODE 77)
endif()

# imp_tier(NAME PROPERTY): a target that builds the test binaries listed in the global PROPERTY
# and what their tests run (imp_test's RUNS).
function(imp_tier name property)
  get_property(targets GLOBAL PROPERTY ${property})
  add_custom_target(${name})
  add_dependencies(${name} ${targets})
  foreach(t ${targets})
    get_property(runs TARGET ${t} PROPERTY IMP_TEST_RUNS)
    if(runs)
      add_dependencies(${name} ${runs})
    endif()
  endforeach()
endfunction()

imp_tier(sanitized_tier IMP_SANITIZED_TARGETS)
# The TSan tier (`ctest --preset tsan`, label threads) needs only the threaded parts' tests
# (and what they start, the imp binary): tsan_tier builds exactly them, a third of the tree.
imp_tier(tsan_tier IMP_THREADS_TARGETS)
