# Usability studies (issue 16; dissertation ch. 5): the study file and its success conditions,
# the scripted participant of the simulated rig, sessions and their timeline, the statistics
# report. On hal/, runtime/core/, behavior/ and interaction/ (tests/include_rules).

# The study file with its success conditions, and the scripted participant of the
# simulated rig (issue 16 parts 1-2): on the product model of runtime/core.
add_library(imp_study_plan STATIC study_file.cpp condition.cpp participant_script.cpp marker_types.cpp)
target_link_libraries(imp_study_plan PUBLIC imp_hal imp_core)

# Sessions: the task runner and its timeline (runs on the frame loop's thread), the
# session's start from the run config's `session:` (or the daemon's start-session).
add_library(imp_study STATIC timeline.cpp session.cpp session_video.cpp mjpeg_video.cpp session_runner.cpp
            session_config.cpp session_setup_load.cpp session_start.cpp simulation_plan.cpp)
target_link_libraries(imp_study PUBLIC imp_hal imp_core imp_behavior imp_interaction imp_study_plan imp_media opencv_core
                      PRIVATE opencv_imgproc opencv_videoio)

# `imp study report` (issue 16 part 6): the timelines' results, the statistics of
# dissertation 5.3.4 and the report's files. Boost.Math (header-only) for the F, t,
# normal and chi-squared distributions; OpenCV to draw the box plots. The study file's
# questionnaires (imp_study_plan): the timelines' answers are checked on their scales.
add_library(imp_study_report STATIC statistics.cpp studentized_range.cpp session_results.cpp study_report.cpp
            report_text.cpp report_csv.cpp report_marks.cpp report_html.cpp report_format.cpp box_plot.cpp timeline_compare.cpp
            session_replay.cpp timeline_fields.cpp)
target_link_libraries(imp_study_report PUBLIC imp_hal imp_core imp_study_plan PRIVATE Boost::headers opencv_core opencv_imgproc
                      opencv_imgcodecs)
