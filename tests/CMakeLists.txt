find_package(GTest REQUIRED)
include(GoogleTest)

# imp_test(NAME SOURCES... LIBS ... LABELS ... [PREFIX P]): one gtest binary, its tests discovered by
# ctest (named P<Suite>.<Test>: a prefix lets `ctest -R` pick a binary's tests by one word).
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
  cmake_parse_arguments(T "" "PREFIX" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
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
  if("sanitized" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY IMP_SANITIZED_TARGETS ${name})
  endif()
  if("threads" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY IMP_THREADS_TARGETS ${name})
  endif()
endfunction()

imp_test(hal_test SOURCES hal_lifecycle_test.cpp hal_registry_test.cpp param_tree_test.cpp
         switch_debouncer_test.cpp LIBS imp_hal LABELS sanitized)
imp_test(sim_inputs_test SOURCES sim_switch_test.cpp sim_encoder_test.cpp sim_haptic_test.cpp
         null_devices_test.cpp LIBS imp_sim_inputs imp_core)
imp_test(config_test SOURCES yaml_loader_test.cpp file_write_test.cpp LIBS imp_core LABELS sanitized)
imp_test(json_test SOURCES json_test.cpp LIBS imp_core LABELS sanitized)
imp_test(sim_camera_test SOURCES sim_camera_test.cpp record_replay_test.cpp
         LIBS imp_sim_camera imp_sim_inputs imp_tracking imp_pipeline imp_core opencv_core opencv_imgproc)
imp_test(cli_test SOURCES cli_test.cpp)
add_dependencies(cli_test imp)
imp_test(tracking_test SOURCES tracking_test.cpp
         LIBS imp_tracking imp_sim_camera imp_core opencv_core opencv_imgproc)
imp_test(tracking_bench_test SOURCES tracking_bench_test.cpp LIBS imp_bench)
imp_test(calibration_test SOURCES calibration_test.cpp
         LIBS imp_calibration_tools imp_core imp_sim_camera imp_core opencv_core opencv_imgcodecs)
imp_test(ros_camera_info_test SOURCES ros_camera_info_test.cpp LIBS imp_calibration_tools imp_core)
add_dependencies(ros_camera_info_test imp)
imp_test(pose_filter_test SOURCES pose_filter_test.cpp LIBS imp_tracking imp_core)
imp_test(daemon_test SOURCES daemon_test.cpp LIBS imp_hal imp_core LABELS threads)
add_dependencies(daemon_test imp)
imp_test(vision_test SOURCES vision_test.cpp LIBS imp_vision)
imp_test(interaction_test SOURCES interaction_test.cpp LIBS imp_interaction imp_core Threads::Threads)
imp_test(hand_sim_test SOURCES hand_sim_test.cpp
         LIBS imp_interaction imp_color_calibration imp_sim_camera imp_sim_inputs imp_core)
add_test(NAME systemd_units COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_units_check.sh ${PROJECT_SOURCE_DIR}
         $<TARGET_FILE:imp>)
# The DeviceAllow check can fail: a planted unit with the directory form is refused.
add_test(NAME systemd_units_device_allow_planted
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_units_check.sh --device-allow
                 ${CMAKE_CURRENT_SOURCE_DIR}/systemd_planted/dri-directory.service)
set_tests_properties(systemd_units_device_allow_planted PROPERTIES
                     PASS_REGULAR_EXPRESSION "DeviceAllow=/dev/dri is neither a char-/block- class nor a device node")
if(TARGET imp_driver_gpiod)
  imp_test(gpiod_driver_test SOURCES gpiod_driver_test.cpp gpiod_merge_test.cpp LIBS imp_driver_gpiod imp_core LABELS threads)
endif()
if(TARGET imp_driver_falcon)
  imp_test(falcon_driver_test SOURCES falcon_driver_test.cpp falcon_reference_test.cpp LIBS imp_driver_falcon imp_core)
endif()
if(TARGET imp_driver_openhaptics)
  # The fake libHD is loaded by path, as the real one would be, never linked.
  add_library(fake_hd SHARED fake_libhd/fake_hd.cpp)
  target_link_libraries(fake_hd PRIVATE Threads::Threads)
  imp_test(openhaptics_driver_test SOURCES openhaptics_driver_test.cpp LIBS imp_driver_openhaptics imp_core ${CMAKE_DL_LIBS})
  target_compile_definitions(openhaptics_driver_test PRIVATE IMP_FAKE_LIBHD="$<TARGET_FILE:fake_hd>")
  add_dependencies(openhaptics_driver_test fake_hd)
endif()
if(TARGET imp_driver_evdev)
  imp_test(evdev_driver_test SOURCES evdev_driver_test.cpp LIBS imp_driver_evdev imp_core)
endif()
if(TARGET imp_driver_hidapi)
  imp_test(hidapi_driver_test SOURCES hidapi_driver_test.cpp LIBS imp_driver_hidapi imp_core)
endif()
imp_test(behavior_test SOURCES hot_mixer_fmu_test.cpp behavior_link_test.cpp
         tcp_link_test.cpp oven_fmu_test.cpp model_crash_test.cpp
         LIBS imp_behavior imp_core PkgConfig::LIBZIP LABELS threads sanitized)
imp_fmu(faulty SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fmus/faulty.c DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/fmus/faulty.xml
        TEST_ONLY)
add_dependencies(behavior_test faulty_fmu)
# The bad archives through the host and through `imp fmu` (which is why they are not in behavior_test:
# that one builds without the imp binary, for the sanitized tier).
imp_test(fmu_cli_test SOURCES fmu_cli_test.cpp fmu_errors_test.cpp LIBS imp_behavior imp_core PkgConfig::LIBZIP)
add_dependencies(fmu_cli_test imp imp_fmus)
if(TARGET imp_driver_v4l2 AND TARGET imp_driver_hidapi AND TARGET imp_driver_gpiod)
  imp_test(devices_probe_test SOURCES devices_probe_test.cpp LIBS imp_driver_v4l2 imp_driver_hidapi imp_driver_gpiod imp_core)
endif()
if(TARGET imp_driver_v4l2)
  imp_test(v4l2_driver_test SOURCES v4l2_driver_test.cpp fake_uvcvideo.cpp LIBS imp_driver_v4l2 imp_core opencv_core opencv_imgcodecs
           LABELS threads sanitized)
endif()
if(TARGET imp_driver_egl)
  imp_test(egl_driver_test SOURCES egl_headless_test.cpp LIBS imp_driver_egl PkgConfig::IMP_GLES)
  # The displays: egl-kms against a fake KmsIo always; egl-window on Xvfb where the
  # driver has X11 (the tests skip when Xvfb is not installed).
  set(egl_display_sources egl_kms_test.cpp)
  set(egl_display_libs imp_driver_egl imp_core)
  if(TARGET PkgConfig::IMP_X11)
    list(APPEND egl_display_sources egl_display_test.cpp x11_probe.cpp)
    list(APPEND egl_display_libs PkgConfig::IMP_X11 PkgConfig::IMP_GLES imp_render)
  endif()
  imp_test(egl_display_test SOURCES ${egl_display_sources} LIBS ${egl_display_libs})
endif()
if(TARGET imp_driver_egl)
  imp_test(compositor_test SOURCES compositor_test.cpp
           LIBS imp_render imp_driver_egl imp_core opencv_core opencv_imgproc opencv_imgcodecs)
endif()
imp_test(frame_loop_test SOURCES frame_loop_test.cpp LIBS imp_app imp_pipeline imp_sim imp_behavior imp_core LABELS threads)
# VHMR in the frame loop: the device erased on tracked frames, plain video when it would overrun.
imp_test(vhmr_frame_loop_test SOURCES vhmr_frame_loop_test.cpp LIBS imp_app imp_pipeline imp_sim imp_ibr imp_sim_camera imp_core)
# The AR guidance of `imp calibrate haptic`: the red ring on the asked-for corner.
imp_test(calibration_guide_test SOURCES calibration_guide_test.cpp LIBS imp_app imp_pipeline imp_sim imp_core opencv_imgproc)
add_dependencies(frame_loop_test faulty_fmu)
imp_test(render_parts_test SOURCES render_parts_test.cpp LIBS imp_render_parts LABELS sanitized)
imp_test(product_model_test SOURCES product_model_test.cpp LIBS imp_core LABELS sanitized)
imp_test(sample_driver_test SOURCES sample_driver_test.cpp LIBS imp_driver_sample imp_core)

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
imp_test(fmi_conformance_test SOURCES fmi_conformance_test.cpp LIBS imp_behavior imp_core PkgConfig::LIBZIP)
add_dependencies(fmi_conformance_test imp conformance_fmu conformance_fixed_fmu conformance_nostatus_fmu)

# The benchmark command lines on small inputs (the default tier) and on their full runs
# (the long tier: `ctest --preset long`, about 5 minutes on a 2-core machine).
imp_test(bench_cli_test SOURCES bench_cli_test.cpp LIBS imp_core)
add_dependencies(bench_cli_test imp)
imp_test(long_tier_test SOURCES long_tier_test.cpp LIBS imp_core LABELS long)
add_dependencies(long_tier_test imp imp_fmus)
# They run only with IMP_LONG_TIER set (the long preset): a plain `ctest` reports them skipped.
set(long_skip_file ${CMAKE_CURRENT_BINARY_DIR}/long_tier_test_skip.cmake)
file(WRITE ${long_skip_file} "if(long_tier_test_TESTS)\n  set_tests_properties(\${long_tier_test_TESTS} PROPERTIES SKIP_REGULAR_EXPRESSION \"\\\\[  SKIPPED \\\\]\")\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${long_skip_file})

# The run's contact sheet (runtime/pipeline).
imp_test(contact_sheet_test SOURCES contact_sheet_test.cpp LIBS imp_pipeline)
imp_test(session_desk_test SOURCES session_desk_test.cpp LIBS imp_pipeline)
# Issue 17's bad inputs, each once: exit 2 naming the key, or the right result.
imp_test(hostile_input_test SOURCES hostile_input_test.cpp)
add_dependencies(hostile_input_test imp imp_fmus)
imp_test(sample_series_test SOURCES sample_series_test.cpp LABELS sanitized)

# Issue 14: the simulated visuo-haptic desk (the arm drawn from the shared sim arm, the
# room, the device truth).
imp_test(sim_haptic_desk_test SOURCES sim_haptic_desk_test.cpp
         LIBS imp_sim_camera imp_sim_inputs imp_vhmr imp_vision imp_core opencv_core opencv_imgproc)

# The image-based background (proxy, blend field, IBR subset, dataset, GLES renderer).
imp_test(ibr_test SOURCES ibr_test.cpp scene_dataset_test.cpp
         LIBS imp_ibr imp_core opencv_core opencv_imgproc opencv_imgcodecs)
if(TARGET imp_driver_egl)
  imp_test(ibr_render_test SOURCES ibr_render_test.cpp
           LIBS imp_ibr imp_driver_egl imp_sim_camera imp_core opencv_core opencv_imgproc opencv_imgcodecs)
endif()

# The visuo-haptic masks (D, R, O, B, the hand's shift by S) on hand-made inputs.
imp_test(vhmr_test SOURCES vhmr_test.cpp LIBS imp_vhmr imp_core opencv_core opencv_imgproc)
imp_test(eye_pair_test SOURCES eye_pair_test.cpp LIBS imp_core Threads::Threads LABELS threads)
# The bench's hand-on-handle misalignment from masks.
imp_test(hand_alignment_test SOURCES hand_alignment_test.cpp LIBS imp_bench opencv_core opencv_imgproc)
# bench soak's in-loop samples and their slope.
imp_test(soak_samples_test SOURCES soak_samples_test.cpp LIBS imp_bench)
if(TARGET imp_driver_egl)
  # The compositor's VHMR passes on llvmpipe against the sim's true view without the device.
  imp_test(vhmr_compositor_test SOURCES vhmr_compositor_test.cpp
           LIBS imp_render imp_ibr imp_vhmr imp_driver_egl imp_sim_camera imp_core opencv_core opencv_imgproc
                opencv_imgcodecs)
endif()

# `imp capture-scene`, live and headless from a recording.
imp_test(capture_scene_cli_test SOURCES capture_scene_cli_test.cpp LIBS imp_ibr imp_sim_camera imp_core)
add_dependencies(capture_scene_cli_test imp)
imp_test(vhmr_bench_cli_test SOURCES vhmr_bench_cli_test.cpp LIBS imp_core)
add_dependencies(vhmr_bench_cli_test imp)
if(TARGET imp_driver_file)
  imp_test(avi_recovery_test SOURCES avi_recovery_test.cpp LIBS imp_driver_file opencv_videoio opencv_imgproc)
  add_dependencies(avi_recovery_test imp)
endif()
imp_test(full_disk_test SOURCES full_disk_test.cpp LIBS imp_ibr imp_core opencv_core)
add_dependencies(full_disk_test imp)

# The haptic loop (issue 13): the coupling against hand-computed cases, the clamp over
# random commands, the ramp, the watchdog on a stalled tick, the allocation-free servo
# tick, the scene/calibration/`haptics:` files naming their keys; the loop closed on the
# simulated arm in lockstep (contact at the force limit, the HapticFrame and S); the
# demo run and the bench from the command line.
imp_test(haptics_test SOURCES haptics_coupling_test.cpp haptics_watchdog_test.cpp haptics_config_test.cpp
         haptics_calibration_test.cpp haptics_force_gain_test.cpp
         LIBS imp_haptics imp_core LABELS threads)
# Issue 29: the force audit - what the sim arm was told on every path, against its rating.
imp_test(haptics_force_audit_test SOURCES haptics_force_audit_test.cpp LIBS imp_haptics imp_sim_inputs imp_core)
imp_test(haptics_servo_alloc_test SOURCES haptics_servo_alloc_test.cpp LIBS imp_haptics imp_core)
imp_test(haptics_physics_test SOURCES haptics_physics_test.cpp LIBS imp_haptics imp_core)
imp_test(haptics_timer_probe_test SOURCES haptics_timer_probe_test.cpp LIBS imp_haptics imp_core LABELS threads)
imp_test(haptics_sim_test SOURCES haptics_sim_test.cpp LIBS imp_pipeline imp_haptics imp_sim_inputs imp_core
         LABELS threads)
imp_test(haptics_cli_test SOURCES haptics_cli_test.cpp LIBS imp_haptics imp_core)
add_dependencies(haptics_cli_test imp)
add_subdirectory(fuzz)
imp_test(fuzz_findings_test SOURCES fuzz_findings_test.cpp LIBS imp_core imp_behavior imp_render_parts LABELS sanitized)
imp_test(study_session_test PREFIX "study." SOURCES study_session_test.cpp LIBS imp_study imp_study_report imp_core opencv_videoio
         LABELS threads)
# Issue 16 end to end on the sim rig: imp study simulate, imp replay, a killed session.
imp_test(study_run_test PREFIX "study." SOURCES study_run_test.cpp LIBS imp_core imp_media)
add_dependencies(study_run_test imp imp_fmus)

# Issue 16 parts 1-2: the study file, success conditions, the knob's detents binding, the
# scripted participant; and the oven on the sim rig (the demo run, one planned task).
imp_test(study_plan_test SOURCES study_condition_test.cpp study_file_test.cpp detent_binding_test.cpp
         participant_script_test.cpp study_sim_test.cpp
         LIBS imp_study_plan imp_app imp_pipeline imp_sim imp_behavior imp_core PREFIX study.)
add_dependencies(study_plan_test imp_fmus)

# The study report (issue 16 part 6): the statistics against Tables 5.1-5.4 and tabulated
# studentized range values, the timeline reader, the report of a synthetic study, and
# `imp study report` from the command line.
imp_test(study_report_test PREFIX "study." SOURCES study_statistics_test.cpp study_report_test.cpp
         LIBS imp_study_report imp_core opencv_core opencv_imgcodecs)
target_link_libraries(study_report_test PRIVATE Boost::headers)
imp_test(study_cli_test PREFIX "study." SOURCES study_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(study_cli_test imp)

get_property(sanitized_targets GLOBAL PROPERTY IMP_SANITIZED_TARGETS)
add_custom_target(sanitized_tier)
add_dependencies(sanitized_tier ${sanitized_targets})

# Session video (issue 27): the FFmpeg encoder, its thread, the reader, the presented-frame slot.
imp_test(media_test SOURCES media_test.cpp LIBS imp_media imp_core opencv_imgproc LABELS threads)

# `imp ctl` (issue 28): the request table and the client alone, then against a real daemon.
imp_test(ctl_test SOURCES ctl_test.cpp LIBS imp_control imp_core LABELS threads)
add_dependencies(ctl_test imp)
# Raw recording in daemon sessions (issue 27): a session with --raw replayed by `imp replay`.
imp_test(daemon_replay_test SOURCES daemon_replay_test.cpp LIBS imp_core)
add_dependencies(daemon_replay_test imp)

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
imp_test(console_test SOURCES console_test.cpp LIBS imp_console imp_core opencv_core opencv_imgcodecs LABELS threads)

# The TSan tier (`ctest --preset tsan`, label threads) needs only the threaded parts' tests
# (and what they start, the imp binary): tsan_tier builds exactly them, a third of the tree.
get_property(threads_targets GLOBAL PROPERTY IMP_THREADS_TARGETS)
add_custom_target(tsan_tier)
add_dependencies(tsan_tier ${threads_targets})
