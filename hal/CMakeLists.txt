# Interfaces only: the standard library and Eigen. The build keeps it that way:
# this target links nothing else.
add_library(imp_hal STATIC hal.cpp param_tree.cpp)
target_include_directories(imp_hal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_hal PUBLIC Eigen3::Eigen)
