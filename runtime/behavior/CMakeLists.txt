# The behaviour link: FMI 2.0 co-simulation host (libzip + tinyxml2 + dlopen) and the models.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET GLOBAL libzip)
find_package(tinyxml2 REQUIRED)

# Where the FMUs built from models/ land; the default prototype config finds them there.
set(IMP_FMU_OUTPUT_DIR ${PROJECT_BINARY_DIR}/fmus)
add_subdirectory(models)

add_library(imp_behavior STATIC behavior_base.cpp create_behavior.cpp fmu_archive.cpp fmu_behavior.cpp fmu_run.cpp
            fmu_values.cpp raw_codec.cpp tcp_behavior.cpp sim_peer.cpp
            behavior_bench.cpp json_lines.cpp wire_layout.cpp state_plausibility.cpp
            fmu_simulation.cpp model_call_guard.cpp model_description.cpp)
target_include_directories(imp_behavior PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_behavior PUBLIC imp_hal imp_core PRIVATE PkgConfig::LIBZIP tinyxml2::tinyxml2
                      ${CMAKE_DL_LIBS} Threads::Threads)
add_dependencies(imp_behavior imp_fmus)
