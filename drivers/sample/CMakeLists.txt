# The backend to copy (see sample_switch.hpp): one static library, its sources, and
# PRIVATE links to its own library (this one needs only POSIX). Depend on imp_hal and
# imp_core, nothing else.
add_library(imp_driver_sample STATIC sample_switch.cpp)
target_include_directories(imp_driver_sample PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imp_driver_sample PUBLIC imp_hal imp_core)
