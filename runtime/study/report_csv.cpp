// The report's figures as CSV, one file per table kind, for a spreadsheet or R: numbers
// in full precision (format::exact), undefined figures as empty fields.
#include <algorithm>
#include <string>

#include "runtime/core/file_write.hpp"
#include "runtime/study/report_format.hpp"
#include "runtime/study/study_report.hpp"

namespace imp::study {
namespace {

using format::csvField;
using format::exact;

std::string joined(std::initializer_list<std::string> fields) {
  std::string row;
  for (const std::string& f : fields) row += (row.empty() ? "" : ",") + f;
  return row + "\n";
}

// The measures of a task, as the CSVs name them.
struct NamedMeasure {
  const TaskAnalysis& task;
  const char* name;
  const MeasureAnalysis& m;
};

std::vector<NamedMeasure> measures(const StudyReport& r) {
  std::vector<NamedMeasure> out;
  for (const TaskAnalysis& t : r.tasks) {
    out.push_back({t, "time_s", t.time});
    // Named by their count, so that a spreadsheet cannot take one for the other.
    out.push_back({t, r.errorCount == ErrorCount::Erring ? "errors_erring" : "errors", shownErrors(r, t)});
  }
  return out;
}

std::string descriptivesRow(const std::string& task, const char* measure, const std::string& group,
                            const Descriptives& d) {
  return joined({csvField(task), measure, csvField(group), std::to_string(d.n), exact(d.mean), exact(d.sd), exact(d.se),
                 exact(d.ciLower), exact(d.ciUpper), exact(d.min), exact(d.max)});
}

std::string descriptivesCsv(const StudyReport& r) {
  std::string out = "task,measure,group,n,mean,sd,se,ci95_lower,ci95_upper,min,max\n";
  for (const NamedMeasure& nm : measures(r)) {
    for (std::size_t g = 0; g < r.groups.size(); ++g)
      out += descriptivesRow(nm.task.task.id, nm.name, r.groups[g].id, nm.m.groups[g]);
    out += descriptivesRow(nm.task.task.id, nm.name, "Total", nm.m.total);
  }
  return out;
}

std::string anovaCsv(const StudyReport& r) {
  std::string out =
      "task,measure,ss_between,df_between,ms_between,ss_within,df_within,ms_within,ss_total,df_total,"
      "f,p,note\n";
  for (const NamedMeasure& nm : measures(r)) {
    const Anova& a = nm.m.anova;
    out += joined({csvField(nm.task.task.id), nm.name, exact(a.ssBetween), std::to_string(a.dfBetween),
                   exact(a.msBetween), exact(a.ssWithin), std::to_string(a.dfWithin), exact(a.msWithin),
                   exact(a.ssTotal), std::to_string(a.dfTotal), exact(a.f), exact(a.p), csvField(a.note)});
  }
  return out;
}

std::string tukeyCsv(const StudyReport& r) {
  std::string out = "task,measure,group_a,group_b,mean_diff,se,q,p,ci_lower,ci_upper,significant,alpha\n";
  for (const NamedMeasure& nm : measures(r))
    for (const TukeyPair& p : nm.m.tukey.pairs)
      out += joined({csvField(nm.task.task.id), nm.name, csvField(r.groups[p.a].id), csvField(r.groups[p.b].id),
                     exact(p.meanDiff), exact(p.se), exact(p.q), exact(p.p), exact(p.ciLower), exact(p.ciUpper),
                     p.significant ? "yes" : "no", exact(r.alpha)});
  return out;
}

// Tables 5.2/5.3: per item and comparison one row per group and one for the total, F
// and Sig. on each row of the comparison.
std::string questionnairesCsv(const StudyReport& r) {
  std::string out = "questionnaire,item,comparison,group,n,mean,sd,f,p\n";
  auto row = [&](const ItemAnalysis& i, const std::string& comparison, const std::string& group, const Descriptives& d,
                 const Anova& a) {
    out += joined({csvField(i.item.questionnaire), csvField(i.item.item), csvField(comparison), csvField(group),
                   std::to_string(d.n), exact(d.mean), exact(d.sd), exact(a.f), exact(a.p)});
  };
  for (const ItemAnalysis& i : r.items) {
    for (std::size_t g = 0; g < r.groups.size(); ++g)
      row(i, "all", r.groups[g].id, i.answers.groups[g], i.answers.anova);
    row(i, "all", "Total", i.answers.total, i.answers.anova);
    for (const GroupComparison& c : i.againstFirst) {
      const std::string name = r.groups[0].id + " vs " + r.groups[c.other].id;
      row(i, name, r.groups[0].id, c.first, c.anova);
      row(i, name, r.groups[c.other].id, c.second, c.anova);
      row(i, name, "Total", c.total, c.anova);
    }
  }
  return out;
}

// One row per session and task of the report, also those without a result.
std::string sessionsCsv(const StudyReport& r) {
  std::string out = "session,participant,group,task,outcome,time_s,errors\n";
  for (const SessionResult& s : r.sessions)
    for (const TaskAnalysis& t : r.tasks) {
      const TaskResult* result = s.find(t.task.id);
      const bool started = std::find(s.notEnded.begin(), s.notEnded.end(), t.task.id) != s.notEnded.end();
      out += joined({csvField(s.id), csvField(s.participant), csvField(s.group), csvField(t.task.id),
                     result    ? toString(result->outcome)
                     : started ? "not_ended"
                               : "not_started",
                     result ? exact(result->timeS) : "", result ? std::to_string(result->errors) : ""});
    }
  return out;
}

}  // namespace

Status writeReportCsvs(const StudyReport& r, const std::string& outDir) {
  const std::pair<const char*, std::string> files[] = {{"descriptives.csv", descriptivesCsv(r)},
                                                       {"anova.csv", anovaCsv(r)},
                                                       {"tukey.csv", tukeyCsv(r)},
                                                       {"questionnaires.csv", questionnairesCsv(r)},
                                                       {"sessions.csv", sessionsCsv(r)},
                                                       {"marks.csv", marksCsv(r)}};
  for (const auto& [name, text] : files)
    if (auto s = files::writeAtomically(outDir + "/" + name, text); !s) return s;
  return {};
}

}  // namespace imp::study
