# Usability studies (issue 16; dissertation ch. 5): the study file and its success conditions,
# the scripted participant of the simulated rig, sessions and their timeline, the statistics
# report. On hal/, runtime/core/, behavior/ and interaction/ (tests/include_rules).

# The study file with its success conditions, and the scripted participant of the
# simulated rig (issue 16 parts 1-2): on the product model of runtime/core.
add_library(imp_study_plan STATIC study_file.cpp condition.cpp participant_script.cpp)
target_link_libraries(imp_study_plan PUBLIC imp_hal imp_core)
