#include "runtime/study/study_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "runtime/core/file_write.hpp"
#include "runtime/core/out_path.hpp"
#include "runtime/study/box_plot.hpp"

namespace imp::study {
namespace {

// The labelled ids in the labels' order, then the others in `seen`'s order.
std::vector<Label> ordered(const std::vector<Label>& labels, const std::vector<std::string>& seen) {
  std::vector<Label> out = labels;
  for (const std::string& id : seen)
    if (std::none_of(out.begin(), out.end(), [&](const Label& l) { return l.id == id; })) out.push_back({id, id});
  return out;
}

std::size_t groupIndex(const std::vector<Label>& groups, const std::string& id) {
  for (std::size_t i = 0; i < groups.size(); ++i)
    if (groups[i].id == id) return i;
  return groups.size();  // not reached: every session's group is in the list
}

std::vector<std::string> seenGroups(const StudyResults& r) {
  std::set<std::string> ids;
  for (const SessionResult& s : r.sessions) ids.insert(s.group);
  return {ids.begin(), ids.end()};
}

// Tasks by the index of their task_start, then by id.
std::vector<std::string> seenTasks(const StudyResults& r) {
  std::map<std::string, int> index;
  for (const SessionResult& s : r.sessions)
    for (const TaskResult& t : s.tasks)
      if (!index.count(t.task) || (t.index > 0 && t.index < index[t.task])) index[t.task] = t.index;
  std::vector<std::pair<int, std::string>> byIndex;
  for (const auto& [task, i] : index) byIndex.push_back({i, task});
  std::sort(byIndex.begin(), byIndex.end());
  std::vector<std::string> out;
  for (const auto& [i, task] : byIndex) out.push_back(task);
  return out;
}

std::vector<ItemLabel> orderedItems(const StudyResults& r, const std::vector<ItemLabel>& labels) {
  std::vector<ItemLabel> out = labels;
  std::set<std::pair<std::string, std::string>> seen;
  for (const SessionResult& s : r.sessions)
    for (const Answer& a : s.answers) seen.insert({a.questionnaire, a.item});
  for (const auto& [q, item] : seen)
    if (std::none_of(out.begin(), out.end(),
                     [&](const ItemLabel& l) { return l.questionnaire == q && l.item == item; }))
      out.push_back({q, item, item});
  return out;
}

std::vector<double> concatenated(const std::vector<std::vector<double>>& samples) {
  std::vector<double> all;
  for (const auto& s : samples) all.insert(all.end(), s.begin(), s.end());
  return all;
}

MeasureAnalysis analyze(std::vector<std::vector<double>> samples, double alpha) {
  MeasureAnalysis m;
  std::vector<GroupSummary> summaries;
  for (const auto& s : samples) {
    m.groups.push_back(describe(s));
    summaries.push_back(summaryOf(m.groups.back()));
  }
  m.total = describe(concatenated(samples));
  m.anova = oneWayAnova(summaries);
  m.tukey = tukeyHsd(summaries, alpha);
  m.samples = std::move(samples);
  return m;
}

TaskAnalysis analyzeTask(const Label& task, const StudyReport& report, double alpha) {
  const std::size_t n = report.groups.size();
  TaskAnalysis t{task, {}, {}, {}, std::vector<int>(n), std::vector<int>(n), std::vector<int>(n)};
  std::vector<std::vector<double>> times(n), errors(n), erring(n);
  for (const SessionResult& s : report.sessions) {
    const std::size_t g = groupIndex(report.groups, s.group);
    const TaskResult* r = s.find(task.id);
    if (!r) {
      ++t.noResult[g];
      continue;
    }
    errors[g].push_back(r->errors);
    if (r->errors > 0) erring[g].push_back(r->errors);
    if (r->outcome == TaskOutcome::Success) times[g].push_back(r->timeS);
    if (r->outcome == TaskOutcome::Timeout) ++t.timeouts[g];
    if (r->outcome == TaskOutcome::Aborted) ++t.aborts[g];
  }
  t.time = analyze(std::move(times), alpha);
  t.errors = analyze(std::move(errors), alpha);
  t.erringErrors = analyze(std::move(erring), alpha);
  return t;
}

ItemAnalysis analyzeItem(const ItemLabel& item, const StudyReport& report, double alpha) {
  std::vector<std::vector<double>> answers(report.groups.size());
  for (const SessionResult& s : report.sessions)
    for (const Answer& a : s.answers)
      if (a.questionnaire == item.questionnaire && a.item == item.item)
        answers[groupIndex(report.groups, s.group)].push_back(a.value);
  ItemAnalysis result{item, analyze(answers, alpha), {}};
  for (std::size_t other = 1; other < answers.size(); ++other) {
    GroupComparison c{other, result.answers.groups[0], result.answers.groups[other], {}, {}};
    c.total = describe(concatenated({answers[0], answers[other]}));
    const GroupSummary two[] = {summaryOf(c.first), summaryOf(c.second)};
    c.anova = oneWayAnova(two);
    result.againstFirst.push_back(c);
  }
  return result;
}

// Why session `s` is not the study's, or "": its group is not one of the study's, its
// participant is not listed for the group, or the participant already had a session.
std::string strangerReason(const SessionResult& s, const ReportLabels& labels, std::set<std::string>& seen) {
  auto ids = [](const auto& list, auto idOf) {
    std::string out;
    for (const auto& x : list) out += (out.empty() ? "" : ", ") + idOf(x);
    return out;
  };
  if (!labels.groups.empty() &&
      std::none_of(labels.groups.begin(), labels.groups.end(), [&](const Label& l) { return l.id == s.group; }))
    return "group '" + s.group + "' is not one of the study's (" +
           ids(labels.groups, [](const Label& l) { return l.id; }) + ")";
  if (const auto listed = labels.participants.find(s.group); listed != labels.participants.end() &&
      std::find(listed->second.begin(), listed->second.end(), s.participant) == listed->second.end())
    return "participant '" + s.participant + "' is not listed for group " + s.group + " (" +
           ids(listed->second, [](const std::string& id) { return id; }) + ")";
  if (!seen.insert(s.participant).second) return "participant '" + s.participant + "' already has a session";
  return "";
}

// The statistics of the sessions that are the study's.
StudyReport analyzeKnown(const StudyResults& results, const ReportLabels& labels, double alpha, ErrorCount errorCount) {
  StudyReport report;
  report.studyDir = results.studyDir;
  report.alpha = alpha;
  report.errorCount = errorCount;
  report.groups = ordered(labels.groups, seenGroups(results));
  report.sessions = results.sessions;
  report.warnings = results.warnings;
  for (const Label& task : ordered(labels.tasks, seenTasks(results)))
    report.tasks.push_back(analyzeTask(task, report, alpha));
  for (const ItemLabel& item : orderedItems(results, labels.items))
    report.items.push_back(analyzeItem(item, report, alpha));
  return report;
}

}  // namespace

const char* toString(ErrorCount count) { return count == ErrorCount::Erring ? "erring" : "all"; }

const char* describe(ErrorCount count) {
  return count == ErrorCount::Erring ? "the participants who made errors (Table 5.1's count)" : "every ended task";
}

const MeasureAnalysis& shownErrors(const StudyReport& report, const TaskAnalysis& task) {
  return report.errorCount == ErrorCount::Erring ? task.erringErrors : task.errors;
}

StudyReport analyzeStudy(const StudyResults& all, const ReportLabels& labels, double alpha, ErrorCount errorCount) {
  StudyResults results = all;
  results.sessions.clear();
  std::set<std::string> seen;
  for (const SessionResult& s : all.sessions) {
    const std::string why = strangerReason(s, labels, seen);
    if (why.empty()) results.sessions.push_back(s);
    else results.warnings.push_back("session " + s.id + ": " + why + ": excluded from the statistics");
  }
  return analyzeKnown(results, labels, alpha, errorCount);
}

std::string fileSafe(const std::string& id) {
  std::string out;
  for (char c : id) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ? c : '_';
  if (out.empty() || out.find_first_not_of('.') == std::string::npos) out = "_" + out;
  return out;
}

Status writeReportPlots(const StudyReport& report, const std::string& outDir) {
  for (const TaskAnalysis& t : report.tasks) {
    BoxPlotSpec spec{"Task " + t.task.text + ": completion time, successful tasks", "group", "completion time (s)", {}};
    for (std::size_t g = 0; g < report.groups.size(); ++g)
      spec.groups.push_back({report.groups[g].text, t.time.samples[g]});
    auto png = renderBoxPlot(spec);
    if (!png) return std::unexpected(png.error());
    if (auto s = files::writeAtomically(outDir + "/plots/task_" + fileSafe(t.task.id) + "_time.png", *png); !s)
      return s;
  }
  return {};
}

Status writeReport(const StudyReport& report, const std::string& studyDir, const std::string& outDir) {
  namespace fs = std::filesystem;
  // plots/ is made without following a link planted there: the PNGs would land wherever it led
  // (issue 30, hostile pass 4, case 18).
  if (auto s = files::createFoldersNoFollow(outDir.empty() ? "." : outDir, "plots"); !s) return s;
  std::error_code ec;
  // The page links the videos and timelines where they are, relative when it can, so
  // that the study folder can be moved or served as a whole.
  const fs::path sessions = fs::weakly_canonical(fs::path(studyDir) / "sessions", ec);
  fs::path href = ec ? fs::absolute(fs::path(studyDir) / "sessions")
                     : sessions.lexically_relative(fs::weakly_canonical(outDir, ec));
  if (href.empty()) href = sessions;
  if (auto s = writeReportCsvs(report, outDir); !s) return s;
  if (auto s = writeReportPlots(report, outDir); !s) return s;
  return writeReportHtml(report, outDir, href.generic_string());
}

}  // namespace imp::study
