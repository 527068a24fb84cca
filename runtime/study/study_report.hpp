#pragma once
// `imp study report`: the timelines of a study turned into the tables of dissertation
// 5.3.4 - per task the completion time (Table 5.4) and the errors (Table 5.1) per group
// with a one-way ANOVA and Tukey's HSD after it, per questionnaire item the answers
// across all groups and the first group against each other (Tables 5.2, 5.3) - as a
// human table, JSON, CSVs, box plots and one HTML page.
#include <map>
#include <string>
#include <vector>

#include "hal/result.hpp"
#include "runtime/study/session_results.hpp"
#include "runtime/study/statistics.hpp"

namespace imp::study {

// What the study file names: group names, task titles, questionnaire item texts. The
// caller fills it (from study.yaml); ids without a label are shown as they are. The order
// given is the order of the report: the first group is the reference of the two-group
// comparisons. Ids the timelines have and the labels do not follow, sorted.
struct Label {
  std::string id, text;
};
struct ItemLabel {
  std::string questionnaire, item, text;
};
struct ReportLabels {
  std::vector<Label> groups, tasks;
  std::vector<ItemLabel> items;
  // The study's participants per group, where it lists them. With groups or participants
  // given, a session of another group, or of a participant not listed for its group, or a
  // participant's second session, is excluded from the statistics with a warning naming it.
  std::map<std::string, std::vector<std::string>> participants;
  // The tasks and questionnaires the timelines are read against (readStudyResults).
  StudyScope scope;
};

// One measure (completion time, errors, an item's answers) over the groups.
struct MeasureAnalysis {
  std::vector<Descriptives> groups;  // in StudyReport::groups' order
  std::vector<std::vector<double>> samples;
  Descriptives total;
  Anova anova;
  TukeyHsd tukey;
};

// Which errors a report's tables count (`imp study report --errors`): every ended task
// (a participant without an error counts 0), or only the participants who made errors -
// Table 5.1's count, its N per group below the group's size and every Min at least 1.
enum class ErrorCount { All, Erring };
// "all" / "erring"; the words the report prints for each.
const char* toString(ErrorCount count);
const char* describe(ErrorCount count);

struct TaskAnalysis {
  Label task;
  MeasureAnalysis time;                         // successful ends only
  MeasureAnalysis errors;                       // every end: success, timeout, aborted
  MeasureAnalysis erringErrors;                 // the ends with at least one error
  std::vector<int> timeouts, aborts, noResult;  // per group
};

// Tables 5.2/5.3: the first group against one other, an ANOVA of the two.
struct GroupComparison {
  std::size_t other = 0;  // index into StudyReport::groups
  Descriptives first, second, total;
  Anova anova;
};

struct ItemAnalysis {
  ItemLabel item;
  MeasureAnalysis answers;
  std::vector<GroupComparison> againstFirst;
};

struct StudyReport {
  std::string studyDir;
  double alpha = 0.1;
  ErrorCount errorCount = ErrorCount::All;  // what the tables, CSVs and page show; the JSON has both
  std::vector<Label> groups;
  std::vector<TaskAnalysis> tasks;
  std::vector<ItemAnalysis> items;
  std::vector<SessionResult> sessions;
  std::vector<std::string> warnings;
};

StudyReport analyzeStudy(const StudyResults& results, const ReportLabels& labels, double alpha,
                         ErrorCount errorCount = ErrorCount::All);
// The errors the report shows for a task: its errorCount's.
const MeasureAnalysis& shownErrors(const StudyReport& report, const TaskAnalysis& task);

// Typed marks counted per group, task, type and severity (report_marks.cpp).
struct MarkCount {
  std::string group, task, type;
  int severity = 0;
  int count = 0;
};
std::vector<MarkCount> markCounts(const StudyReport& report);
std::string marksTable(const StudyReport& report);
json::Json marksJson(const StudyReport& report);
std::string marksCsv(const StudyReport& report);

std::string reportTable(const StudyReport& report);
std::string reportJson(const StudyReport& report);

// descriptives.csv, anova.csv, tukey.csv, questionnaires.csv, sessions.csv (report_csv.cpp).
Status writeReportCsvs(const StudyReport& report, const std::string& outDir);
// index.html (report_html.cpp); `sessionsHref` is the sessions/ folder as seen from outDir.
Status writeReportHtml(const StudyReport& report, const std::string& outDir, const std::string& sessionsHref);
// plots/task_<id>_time.png per task (box_plot.cpp draws them).
Status writeReportPlots(const StudyReport& report, const std::string& outDir);
// All of the above into outDir (created); the HTML links to studyDir's sessions.
Status writeReport(const StudyReport& report, const std::string& studyDir, const std::string& outDir);

// The file name part of an id: ids come from timelines, so what a path must not hold
// (/, .., control characters) is replaced.
std::string fileSafe(const std::string& id);

}  // namespace imp::study
