// index.html: the whole report on one self-contained page (inline style, no script), the
// box plots beside their tables and per session the links to its videos and timeline.
#include <filesystem>

#include "runtime/core/file_write.hpp"
#include "runtime/study/report_format.hpp"
#include "runtime/study/study_report.hpp"

namespace imp::study {
namespace {

using format::fixed;
using format::html;

constexpr const char* kStyle =
    "body{font-family:sans-serif;margin:2em;color:#222}table{border-collapse:collapse;margin:0.6em 0 1.2em}"
    "th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}th:first-child,td:first-child{text-align:left}"
    "th{background:#eee}.note{color:#666;font-style:italic}.warn{color:#a40}"
    "img{max-width:100%;border:1px solid #ddd}";

std::string cells(std::initializer_list<std::string> values, const char* tag = "td") {
  std::string row = "<tr>";
  for (const std::string& v : values) row += std::string("<") + tag + ">" + v + "</" + tag + ">";
  return row + "</tr>\n";
}

std::string descriptivesRow(const std::string& name, const Descriptives& d) {
  return cells({html(name), std::to_string(d.n), fixed(d.mean, 2), fixed(d.sd, 3), fixed(d.se, 3), fixed(d.ciLower, 2),
                fixed(d.ciUpper, 2), fixed(d.min, 2), fixed(d.max, 2)});
}

std::string anovaTable(const Anova& a, double alpha) {
  std::string out = "<table>" + cells({"", "Sum of squares", "df", "Mean square", "F", "Sig."}, "th");
  out += cells({"Between groups", fixed(a.ssBetween, 3), std::to_string(a.dfBetween), fixed(a.msBetween, 3),
                fixed(a.f, 3), format::pValue(a.p) + (a.p < alpha ? " *" : "")});
  out += cells({"Within groups", fixed(a.ssWithin, 3), std::to_string(a.dfWithin), fixed(a.msWithin, 3), "", ""});
  out += cells({"Total", fixed(a.ssTotal, 3), std::to_string(a.dfTotal), "", "", ""}) + "</table>\n";
  if (!a.note.empty()) out += "<p class=\"note\">" + html(a.note) + "</p>\n";
  return out;
}

std::string tukeyTable(const StudyReport& r, const TukeyHsd& t) {
  if (t.pairs.empty()) return "<p class=\"note\">Tukey HSD: " + html(t.note) + "</p>\n";
  std::string out = "<p>Tukey HSD, alpha " + format::exact(r.alpha) + " (q critical " + fixed(t.qCritical, 3) +
                    "; * = significant):</p><table>" +
                    cells({"Pair", "Mean difference", "Std. error", "q", "Sig.", "Lower bound", "Upper bound"}, "th");
  for (const TukeyPair& p : t.pairs)
    out += cells({html(r.groups[p.a].text + " - " + r.groups[p.b].text),
                  fixed(p.meanDiff, 2) + (p.significant ? " *" : ""), fixed(p.se, 3), fixed(p.q, 3),
                  format::pValue(p.p), fixed(p.ciLower, 2), fixed(p.ciUpper, 2)});
  return out + "</table>\n";
}

std::string measureSection(const StudyReport& r, const MeasureAnalysis& m, const TaskAnalysis* counts) {
  std::string out = "<table>";
  std::initializer_list<std::string> head = {
      "", "N", "Mean", "Std. Dev.", "Std. Err.", "Lower Bound (95 %)", "Upper Bound (95 %)", "Min", "Max"};
  out += cells(head, "th");
  for (std::size_t g = 0; g < r.groups.size(); ++g) out += descriptivesRow(r.groups[g].text, m.groups[g]);
  out += descriptivesRow("Total", m.total) + "</table>\n";
  if (counts) {
    out += "<table>" + cells({"", "timeouts", "aborted", "no result"}, "th");
    for (std::size_t g = 0; g < r.groups.size(); ++g)
      out += cells({html(r.groups[g].text), std::to_string(counts->timeouts[g]), std::to_string(counts->aborts[g]),
                    std::to_string(counts->noResult[g])});
    out += "</table>\n";
  }
  return out + anovaTable(m.anova, r.alpha) + tukeyTable(r, m.tukey);
}

std::string taskSection(const StudyReport& r, const TaskAnalysis& t) {
  const std::string plot = "plots/task_" + format::urlSegment(fileSafe(t.task.id)) + "_time.png";
  std::string out = "<h2>Task " + html(t.task.text) + "</h2>\n<h3>Completion time (s), successful tasks only</h3>\n";
  out += "<img src=\"" + plot + "\" alt=\"box plot of the completion time of task " + html(t.task.text) + "\">\n";
  out += measureSection(r, t.time, &t);
  out += "<h3>Errors (" + std::string(describe(r.errorCount)) + ")</h3>\n" + measureSection(r, shownErrors(r, t), nullptr);
  return out;
}

// Tables 5.2/5.3: mean, SD per group and the total, F and Sig. of the two.
std::string comparisonTable(const StudyReport& r, const GroupComparison& c) {
  std::string out = "<table>" + cells({"", "N", "Mean", "Std. Dev.", "F", "Sig."}, "th");
  out += cells({html(r.groups[0].text), std::to_string(c.first.n), fixed(c.first.mean, 2), fixed(c.first.sd, 3),
                fixed(c.anova.f, 3), format::pValue(c.anova.p)});
  out += cells({html(r.groups[c.other].text), std::to_string(c.second.n), fixed(c.second.mean, 2),
                fixed(c.second.sd, 3), "", ""});
  out += cells({"Total", std::to_string(c.total.n), fixed(c.total.mean, 2), fixed(c.total.sd, 3), "", ""});
  out += "</table>\n";
  if (!c.anova.note.empty()) out += "<p class=\"note\">" + html(c.anova.note) + "</p>\n";
  return out;
}

std::string itemSection(const StudyReport& r, const ItemAnalysis& i) {
  std::string out = "<h3>" + html(i.item.questionnaire) + " / " + html(i.item.item) +
                    (i.item.text != i.item.item ? ": " + html(i.item.text) : "") + "</h3>\n<p>All groups:</p>\n";
  out += measureSection(r, i.answers, nullptr);
  for (const GroupComparison& c : i.againstFirst)
    out += "<p>" + html(r.groups[0].text) + " and " + html(r.groups[c.other].text) + ":</p>\n" + comparisonTable(r, c);
  return out;
}

std::string sessionsTable(const StudyReport& r, const std::string& sessionsHref) {
  std::string out =
      "<h2>Sessions</h2>\n<table>" +
      cells({"Session", "Participant", "Group", "Status", "Tasks (outcome, time s, errors)", "Files"}, "th");
  for (const SessionResult& s : r.sessions) {
    std::string tasks;
    for (const TaskResult& t : s.tasks)
      tasks += html(t.task) + ": " + toString(t.outcome) + ", " + fixed(t.timeS, 1) + ", " + std::to_string(t.errors) +
               "<br>";
    for (const std::string& t : s.notEnded) tasks += html(t) + ": not ended<br>";
    const std::string base = html(format::urlPath(sessionsHref)) + "/" + format::urlSegment(s.id) + "/";
    std::string links;
    // The session's video as it was recorded: WebM (browsers play it), MP4, or the AVIs of before.
    const std::filesystem::path dir = std::filesystem::path(r.studyDir) / "sessions" / s.id;
    for (const char* file : {"left.webm", "right.webm", "left.mp4", "right.mp4", "left.avi", "right.avi", "timeline.jsonl"})
      if (std::string_view(file) == "timeline.jsonl" || std::filesystem::exists(dir / file))
        links += "<a href=\"" + base + file + "\">" + file + "</a> ";
    out += cells({html(s.id), html(s.participant), html(s.group),
                  html(s.endStatus.value_or("no session_end (killed?)")), tasks, links});
  }
  return out + "</table>\n";
}

std::string page(const StudyReport& r, const std::string& sessionsHref) {
  const std::string name = std::filesystem::path(r.studyDir).lexically_normal().filename().string();
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Study report: " + html(name) +
      "</title><style>" + kStyle + "</style></head><body>\n";
  out += "<h1>Study report: " + html(name) + "</h1>\n<p>" + std::to_string(r.sessions.size()) + " sessions in " +
         std::to_string(r.groups.size()) + " groups; one-way ANOVA and Tukey HSD at alpha " + format::exact(r.alpha) +
         " (* = Sig. below alpha). Completion time counts successful tasks only (timeouts and aborted tasks are "
         "counted per group); errors count " +
         std::string(describe(r.errorCount)) + ".</p>\n";
  if (!r.warnings.empty()) {
    out += "<h2>Warnings</h2><ul class=\"warn\">\n";
    for (const std::string& w : r.warnings) out += "<li>" + html(w) + "</li>\n";
    out += "</ul>\n";
  }
  for (const TaskAnalysis& t : r.tasks) out += taskSection(r, t);
  if (!r.items.empty()) out += "<h2>Questionnaires</h2>\n";
  for (const ItemAnalysis& i : r.items) out += itemSection(r, i);
  return out + sessionsTable(r, sessionsHref) + "</body></html>\n";
}

}  // namespace

Status writeReportHtml(const StudyReport& r, const std::string& outDir, const std::string& sessionsHref) {
  return files::writeAtomically(outDir + "/index.html", page(r, sessionsHref));
}

}  // namespace imp::study
