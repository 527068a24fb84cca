# Usability studies (issue 16; dissertation ch. 5): the study file and its success conditions,
# the scripted participant of the simulated rig, sessions and their timeline, the statistics
# report. On hal/, runtime/core/, behavior/ and interaction/ (tests/include_rules).

# `imp study report` (issue 16 part 6): the statistics of dissertation 5.3.4. Boost.Math
# (header-only) for the F, t, normal and chi-squared distributions.
add_library(imp_study_report STATIC statistics.cpp studentized_range.cpp)
target_link_libraries(imp_study_report PUBLIC imp_hal imp_core PRIVATE Boost::headers)
