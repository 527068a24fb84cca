# The pipeline's stages. They depend on hal/ and libraries, never on drivers/ or
# sim_devices/; runtime/app/ (added from the top level) is the composition root.

add_library(imp_log STATIC common/log.cpp)
target_include_directories(imp_log PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_log PUBLIC spdlog::spdlog)

file(GLOB_RECURSE IMP_CONFIG_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/*.yaml)
set(IMP_EMBEDDED_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cpp)
add_custom_command(
  OUTPUT ${IMP_EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DCONFIG_DIR=${PROJECT_SOURCE_DIR}/config -DOUTPUT=${IMP_EMBEDDED_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/config/embed_config.cmake
  DEPENDS ${IMP_CONFIG_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/config/embed_config.cmake
  COMMENT "Embedding config/ into the imp binary")

add_library(imp_config STATIC config/config_files.cpp config/yaml_loader.cpp ${IMP_EMBEDDED_CPP})
target_include_directories(imp_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_config PUBLIC imp_hal PRIVATE yaml-cpp)
target_compile_definitions(imp_config PUBLIC IMP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

add_library(imp_calibration STATIC calibration/calibration_io.cpp)
target_link_libraries(imp_calibration PUBLIC imp_hal PRIVATE imp_config opencv_core)

add_library(imp_tracking STATIC tracking/apriltag_detector.cpp)
target_link_libraries(imp_tracking PUBLIC imp_hal PRIVATE apriltag::apriltag)

add_library(imp_pipeline STATIC pipeline/frame_loop.cpp pipeline/overlay.cpp pipeline/recorder.cpp
            pipeline/run_stats.cpp)
target_link_libraries(imp_pipeline PUBLIC imp_hal imp_tracking imp_log
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)

add_subdirectory(behavior)
