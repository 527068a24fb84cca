// The report on stdout: a human table in the layout of Tables 5.1-5.4, or JSON.
#include <cstdio>

#include "runtime/core/json.hpp"
#include "runtime/study/report_format.hpp"
#include "runtime/study/study_report.hpp"

namespace imp::study {
namespace {

using format::fixed;
using json::Json;

std::string line(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string descriptivesRow(const std::string& name, const Descriptives& d, int places) {
  return line("  %-16s %4zu %9s %9s %9s %9s %9s %8s %8s", name.c_str(), d.n, fixed(d.mean, places).c_str(),
              fixed(d.sd, 3).c_str(), fixed(d.se, 3).c_str(), fixed(d.ciLower, places).c_str(),
              fixed(d.ciUpper, places).c_str(), fixed(d.min, 2).c_str(), fixed(d.max, 2).c_str());
}

void anovaRows(std::string& out, const Anova& a, double alpha) {
  out += line("  %-16s %12s %4s %12s %9s %7s\n", "", "Sum of sq.", "df", "Mean sq.", "F", "Sig.");
  out += line("  %-16s %12s %4d %12s %9s %7s%s\n", "Between groups", fixed(a.ssBetween, 3).c_str(), a.dfBetween,
              fixed(a.msBetween, 3).c_str(), fixed(a.f, 3).c_str(), format::pValue(a.p).c_str(),
              a.p < alpha ? "  * (Sig. < alpha)" : "");
  out += line("  %-16s %12s %4d %12s\n", "Within groups", fixed(a.ssWithin, 3).c_str(), a.dfWithin,
              fixed(a.msWithin, 3).c_str());
  out += line("  %-16s %12s %4d\n", "Total", fixed(a.ssTotal, 3).c_str(), a.dfTotal);
  if (!a.note.empty()) out += "  (" + a.note + ")\n";
}

void tukeyRows(std::string& out, const StudyReport& r, const TukeyHsd& t, int places) {
  if (t.pairs.empty()) {
    out += "  Tukey HSD: " + t.note + "\n";
    return;
  }
  out += line("  Tukey HSD (alpha %g, q critical %s; * significant)\n", r.alpha, fixed(t.qCritical, 3).c_str());
  out += line("    %-40s %9s %9s %7s %7s %21s\n", "pair", "mean diff", "SE", "q", "p", "interval");
  for (const TukeyPair& p : t.pairs) {
    const std::string pair = r.groups[p.a].text + " - " + r.groups[p.b].text;
    const std::string interval = line("[%s, %s]", fixed(p.ciLower, places).c_str(), fixed(p.ciUpper, places).c_str());
    out += line("    %-40s %9s %9s %7s %7s %21s%s\n", pair.c_str(), fixed(p.meanDiff, places).c_str(),
                fixed(p.se, 3).c_str(), fixed(p.q, 3).c_str(), format::pValue(p.p).c_str(), interval.c_str(),
                p.significant ? "  *" : "");
  }
}

void measureBlock(std::string& out, const StudyReport& r, const MeasureAnalysis& m, const TaskAnalysis* task,
                  int places) {
  out += line("  %-16s %4s %9s %9s %9s %9s %9s %8s %8s%s\n", "group", "N", "mean", "SD", "SE", "95% lower", "95% upper",
              "min", "max", task ? "  timeouts aborted no-result" : "");
  for (std::size_t g = 0; g < r.groups.size(); ++g) {
    out += descriptivesRow(r.groups[g].text, m.groups[g], places);
    if (task) out += line("  %8d %7d %9d", task->timeouts[g], task->aborts[g], task->noResult[g]);
    out += "\n";
  }
  out += descriptivesRow("Total", m.total, places) + "\n";
  anovaRows(out, m.anova, r.alpha);
  tukeyRows(out, r, m.tukey, places);
}

void itemBlock(std::string& out, const StudyReport& r, const ItemAnalysis& item) {
  out += "\nQuestionnaire " + item.item.questionnaire + ", item " + item.item.item +
         (item.item.text != item.item.item ? ": " + item.item.text : "") + "\n";
  measureBlock(out, r, item.answers, nullptr, 2);
  for (const GroupComparison& c : item.againstFirst) {
    out += line("  %s vs %s: mean %s / %s, SD %s / %s, total %s (SD %s), F %s, Sig. %s\n", r.groups[0].text.c_str(),
                r.groups[c.other].text.c_str(), fixed(c.first.mean, 2).c_str(), fixed(c.second.mean, 2).c_str(),
                fixed(c.first.sd, 3).c_str(), fixed(c.second.sd, 3).c_str(), fixed(c.total.mean, 2).c_str(),
                fixed(c.total.sd, 3).c_str(), fixed(c.anova.f, 3).c_str(), format::pValue(c.anova.p).c_str());
    if (!c.anova.note.empty()) out += "    (" + c.anova.note + ")\n";
  }
}

// An object of figures in the order given; NaN and infinity written as null.
Json figures(std::initializer_list<std::pair<const char*, double>> members) {
  Json j = Json::object();
  for (const auto& [key, value] : members) j[key] = json::number(value);
  return j;
}

Json descriptivesJson(const Descriptives& d) {
  return figures({{"n", static_cast<double>(d.n)},
                  {"mean", d.mean},
                  {"sd", d.sd},
                  {"se", d.se},
                  {"ci_lower", d.ciLower},
                  {"ci_upper", d.ciUpper},
                  {"min", d.min},
                  {"max", d.max}});
}

Json anovaJson(const Anova& a, double alpha) {
  // f is null where it is undefined or infinite: the note says which.
  Json j = figures({{"ss_between", a.ssBetween},
                    {"df_between", static_cast<double>(a.dfBetween)},
                    {"ms_between", a.msBetween},
                    {"ss_within", a.ssWithin},
                    {"df_within", static_cast<double>(a.dfWithin)},
                    {"ms_within", a.msWithin},
                    {"ss_total", a.ssTotal},
                    {"df_total", static_cast<double>(a.dfTotal)},
                    {"f", a.f},
                    {"p", a.p}});
  j["significant"] = a.p < alpha;  // false where p is undefined (NaN)
  if (!a.note.empty()) j["note"] = a.note;
  return j;
}

Json measureJson(const StudyReport& r, const MeasureAnalysis& m) {
  Json groups = Json::array(), pairs = Json::array();
  for (std::size_t g = 0; g < r.groups.size(); ++g) {
    Json d = {{"group", r.groups[g].id}};
    d.update(descriptivesJson(m.groups[g]));
    groups.push_back(d);
  }
  for (const TukeyPair& p : m.tukey.pairs) {
    Json pair = {{"a", r.groups[p.a].id}, {"b", r.groups[p.b].id}};
    pair.update(figures({{"mean_diff", p.meanDiff},
                         {"se", p.se},
                         {"q", p.q},
                         {"p", p.p},
                         {"ci_lower", p.ciLower},
                         {"ci_upper", p.ciUpper}}));
    pair["significant"] = p.significant;
    pairs.push_back(pair);
  }
  Json tukey = {{"q_critical", json::number(m.tukey.qCritical)}, {"pairs", pairs}};
  if (!m.tukey.note.empty()) tukey["note"] = m.tukey.note;
  return {{"groups", groups},
          {"total", descriptivesJson(m.total)},
          {"anova", anovaJson(m.anova, r.alpha)},
          {"tukey", tukey}};
}

Json perGroup(const StudyReport& r, const std::vector<int>& counts) {
  Json j = Json::object();
  for (std::size_t g = 0; g < r.groups.size(); ++g) j[r.groups[g].id] = counts[g];
  return j;
}

Json itemJson(const StudyReport& r, const ItemAnalysis& item) {
  Json comparisons = Json::array();
  for (const GroupComparison& c : item.againstFirst)
    comparisons.push_back({{"first", r.groups[0].id},
                           {"other", r.groups[c.other].id},
                           {"first_descriptives", descriptivesJson(c.first)},
                           {"other_descriptives", descriptivesJson(c.second)},
                           {"total", descriptivesJson(c.total)},
                           {"anova", anovaJson(c.anova, r.alpha)}});
  return {{"questionnaire", item.item.questionnaire},
          {"item", item.item.item},
          {"text", item.item.text},
          {"all_groups", measureJson(r, item.answers)},
          {"against_first", comparisons}};
}

Json sessionJson(const SessionResult& s) {
  Json tasks = Json::array();
  for (const TaskResult& t : s.tasks)
    tasks.push_back(
        {{"task", t.task}, {"outcome", toString(t.outcome)}, {"time_s", json::number(t.timeS)}, {"errors", t.errors}});
  return {{"id", s.id},       {"participant", s.participant},
          {"group", s.group}, {"status", s.endStatus ? Json(*s.endStatus) : Json(nullptr)},
          {"tasks", tasks},   {"not_ended", s.notEnded}};
}

}  // namespace

std::string reportTable(const StudyReport& r) {
  std::string out = line(
      "%zu sessions, %zu groups, alpha %g. Completion time counts successful tasks only; errors count %s.\n",
      r.sessions.size(), r.groups.size(), r.alpha,
      r.errorCount == ErrorCount::Erring ? describe(r.errorCount) : "every ended task (success, timeout, aborted)");
  for (const TaskAnalysis& t : r.tasks) {
    const std::string name = t.task.text != t.task.id ? t.task.id + " (" + t.task.text + ")" : t.task.id;
    out += "\nTask " + name + ": completion time (s), successful tasks only\n";
    measureBlock(out, r, t.time, &t, 2);
    out += "Task " + name + ": errors, " + describe(r.errorCount) + "\n";
    measureBlock(out, r, shownErrors(r, t), nullptr, 2);
  }
  for (const ItemAnalysis& item : r.items) itemBlock(out, r, item);
  out += marksTable(r);
  for (const std::string& w : r.warnings) out += "warning: " + w + "\n";
  return out;
}

std::string reportJson(const StudyReport& r) {
  Json groups = Json::array(), tasks = Json::array(), items = Json::array(), sessions = Json::array();
  for (const Label& g : r.groups) groups.push_back({{"id", g.id}, {"name", g.text}});
  for (const TaskAnalysis& t : r.tasks)
    tasks.push_back({{"id", t.task.id},
                     {"title", t.task.text},
                     {"time", measureJson(r, t.time)},
                     {"errors", measureJson(r, shownErrors(r, t))},  // as errors_count says
                     {"errors_all", measureJson(r, t.errors)},
                     {"errors_erring", measureJson(r, t.erringErrors)},
                     {"timeouts", perGroup(r, t.timeouts)},
                     {"aborts", perGroup(r, t.aborts)},
                     {"no_result", perGroup(r, t.noResult)}});
  for (const ItemAnalysis& item : r.items) items.push_back(itemJson(r, item));
  for (const SessionResult& s : r.sessions) sessions.push_back(sessionJson(s));
  const Json j = {{"alpha", r.alpha},
                  {"time_counts", "successful tasks only"},
                  {"errors_count", toString(r.errorCount)},
                  {"errors_count_means", describe(r.errorCount)},
                  {"groups", groups},
                  {"tasks", tasks},
                  {"questionnaires", items},
                  {"sessions", sessions},
                  {"marks", marksJson(r)},
                  {"warnings", r.warnings}};
  return json::formatJson(j, json::Layout::Block) + "\n";
}

}  // namespace imp::study
