# The ground floor: logging, config loading, calibration files + lens model, frame
# pool, queues and latest-value slots, JSON, the product model. It depends on hal/
# and libraries only; drivers/ and sim_devices/ build on it and on hal/ alone.
file(GLOB_RECURSE IMP_CONFIG_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/*.yaml)
set(IMP_EMBEDDED_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cpp)
add_custom_command(
  OUTPUT ${IMP_EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DCONFIG_DIR=${PROJECT_SOURCE_DIR}/config -DOUTPUT=${IMP_EMBEDDED_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_config.cmake
  DEPENDS ${IMP_CONFIG_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_config.cmake
  COMMENT "Embedding config/ into the imp binary")

add_library(imp_core STATIC
  log.cpp json.cpp file_write.cpp image_write.cpp file_watch.cpp
  config_files.cpp yaml_loader.cpp run_config.cpp geometry_params.cpp allowed_roots.cpp csv_file.cpp out_path.cpp ${IMP_EMBEDDED_CPP}
  calibration_io.cpp
  raw_format.cpp behavior_config.cpp
  product/board.cpp product/prototype.cpp product/control_hit.cpp product/product_model.cpp)
target_include_directories(imp_core PUBLIC ${PROJECT_SOURCE_DIR})
# OpenCV core PUBLIC: image_mat.hpp and frame_pool.hpp wrap cv::Mat; nlohmann-json
# PUBLIC: json.hpp hands out its values.
target_link_libraries(imp_core PUBLIC imp_hal spdlog::spdlog opencv_core nlohmann_json::nlohmann_json PRIVATE yaml-cpp Threads::Threads opencv_imgcodecs)
target_compile_definitions(imp_core PRIVATE IMP_BUILD_FMU_DIR="${PROJECT_BINARY_DIR}/fmus"
                                   IMP_INSTALL_FMU_DIR="${CMAKE_INSTALL_PREFIX}/share/imp/fmus")

# The precompiled headers of the runtime's libraries, sim_devices/ and the imp binary:
# the usage requirements of imp_core, which they all link (cmake/precompiled_headers.cmake).
imp_pch_target(imp_pch HEADERS ${IMP_PCH_COMMON_HEADERS}
               LIBS imp_hal spdlog::spdlog opencv_core opencv_imgproc nlohmann_json::nlohmann_json Eigen3::Eigen)

# GL programs and the lens model's GLSL and uniforms, for what draws with OpenGL ES (the
# compositor, the IBR, the egl displays): apart, so that only they link GLES.
add_library(imp_core_gl STATIC gl_program.cpp gl_lens.cpp)
target_link_libraries(imp_core_gl PUBLIC imp_hal PkgConfig::IMP_GLES)
