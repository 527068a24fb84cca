# Usability studies (issue 16; dissertation ch. 5): the study file and its success conditions,
# the scripted participant of the simulated rig, sessions and their timeline, the statistics
# report. On hal/, runtime/core/, behavior/ and interaction/ (tests/include_rules).

# The study file with its success conditions, and the scripted participant of the
# simulated rig (issue 16 parts 1-2): on the product model of runtime/core.
add_library(imp_study_plan STATIC study_file.cpp condition.cpp participant_script.cpp)
target_link_libraries(imp_study_plan PUBLIC imp_hal imp_core)

# Sessions: the task runner and its timeline (runs on the frame loop's thread).
add_library(imp_study STATIC timeline.cpp timeline_compare.cpp session.cpp session_video.cpp)
target_link_libraries(imp_study PUBLIC imp_hal imp_core imp_behavior imp_interaction imp_study_plan opencv_core
                      PRIVATE opencv_imgproc opencv_videoio)
