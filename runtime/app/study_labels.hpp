#pragma once
// What `imp study report` and `imp study simulate` share: the study's names for the report
// and the report itself, from a STUDY_DIR.
#include <string>

#include "runtime/study/study_report.hpp"

namespace imp::app {

// Group names, task titles and item texts of a study file, read leniently: STUDY_DIR/study.yaml
// is a copy whose relative paths (the prototype) need not resolve from where it lies. No file,
// or one that does not read: no labels (ids are shown), with the reason in `warning`.
study::ReportLabels reportLabels(const std::string& studyFile, std::string& warning);

// The report of STUDY_DIR into `out` (default STUDY_DIR/report), the table or JSON on stdout.
int reportStudy(const std::string& studyDir, const std::string& out, double alpha, bool json,
                study::ErrorCount errors = study::ErrorCount::All);

}  // namespace imp::app
