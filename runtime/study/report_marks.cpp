// The report's count of typed marks (issue 28): per group, task, marker type and severity,
// so that what observers marked compares across groups as the errors do.
#include <cstdio>
#include <map>
#include <tuple>

#include "runtime/study/report_format.hpp"
#include "runtime/study/study_report.hpp"

namespace imp::study {

std::vector<MarkCount> markCounts(const StudyReport& r) {
  std::map<std::tuple<std::string, std::string, std::string, int>, int> counts;
  for (const SessionResult& s : r.sessions)
    for (const MarkResult& m : s.marks) ++counts[{s.group, m.task, m.type, m.severity}];
  std::vector<MarkCount> out;
  for (const auto& [key, n] : counts) out.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), std::get<3>(key), n});
  return out;
}

std::string marksTable(const StudyReport& r) {
  const std::vector<MarkCount> counts = markCounts(r);
  if (counts.empty()) return "";
  std::string out = "\nMarks per group, task, type and severity\n";
  char row[256];
  std::snprintf(row, sizeof row, "  %-8s %-14s %-14s %8s %6s\n", "group", "task", "type", "severity", "marks");
  out += row;
  for (const MarkCount& c : counts) {
    std::snprintf(row, sizeof row, "  %-8s %-14s %-14s %8d %6d\n", c.group.c_str(), c.task.empty() ? "-" : c.task.c_str(),
                  c.type.c_str(), c.severity, c.count);
    out += row;
  }
  return out;
}

json::Json marksJson(const StudyReport& r) {
  json::Json out = json::Json::array();
  for (const MarkCount& c : markCounts(r))
    out.push_back({{"group", c.group}, {"task", c.task.empty() ? json::Json(nullptr) : json::Json(c.task)}, {"type", c.type},
                   {"severity", c.severity}, {"count", c.count}});
  return out;
}

std::string marksCsv(const StudyReport& r) {
  std::string out = "group,task,type,severity,count\n";
  for (const MarkCount& c : markCounts(r))
    out += format::csvField(c.group) + "," + format::csvField(c.task) + "," + format::csvField(c.type) + "," + std::to_string(c.severity) + "," +
           std::to_string(c.count) + "\n";
  return out;
}

}  // namespace imp::study
