#include "runtime/app/study_labels.hpp"

#include <filesystem>
#include <iostream>

#include "runtime/app/command.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp::app {
namespace {

std::string text(const ParamNode& node, const char* key) {
  auto v = node.getOr<std::string>(key, "");
  return v ? *v : "";
}

}  // namespace

study::ReportLabels reportLabels(const std::string& studyFile, std::string& warning) {
  study::ReportLabels labels;
  if (!std::filesystem::exists(studyFile)) return labels;
  auto root = config::loadYaml(studyFile);
  if (!root) {
    warning = root.error().message + " (ids are shown for names)";
    return labels;
  }
  if (const ParamNode* groups = root->find("groups"); groups && groups->isList())
    for (const ParamNode& g : groups->items()) labels.groups.push_back({text(g, "id"), text(g, "name")});
  if (const ParamNode* tasks = root->find("tasks"); tasks && tasks->isList()) {
    labels.scope.tasks.emplace();
    for (const ParamNode& t : tasks->items()) {
      labels.tasks.push_back({text(t, "id"), text(t, "title")});
      labels.scope.tasks->push_back(labels.tasks.back().id);
      if (auto limit = t.getOr<double>("time_limit_s", 0.0); limit && *limit > 0)
        labels.scope.timeLimits[labels.tasks.back().id] = *limit;
    }
  }
  if (auto questionnaires = study::parseQuestionnaireSection(*root))
    labels.scope.questionnaires = std::move(*questionnaires);
  else
    warning = questionnaires.error().message + " (answers are not checked against the study)";
  if (const ParamNode* ps = root->find("participants"); ps && ps->isMap())
    for (const auto& [group, list] : ps->members())
      if (list.isList())
        for (const ParamNode& id : list.items())
          if (auto v = id.as<std::string>()) labels.participants[group].push_back(*v);
  if (const ParamNode* qs = root->find("questionnaires"); qs && qs->isList())
    for (const ParamNode& q : qs->items())
      if (const ParamNode* items = q.find("items"); items && items->isList())
        for (const ParamNode& i : items->items()) labels.items.push_back({text(q, "id"), text(i, "id"), text(i, "text")});
  return labels;
}

int reportStudy(const std::string& studyDir, const std::string& outDir, double alpha, bool json, study::ErrorCount errors) {
  std::string warning;
  const study::ReportLabels labels = reportLabels(studyDir + "/study.yaml", warning);
  if (!warning.empty()) std::cerr << "imp study report: warning: " << warning << "\n";
  auto results = study::readStudyResults(studyDir, labels.scope);
  if (!results) return reportError(results.error(), exitCodeFor(results.error()));
  for (const std::string& w : results->warnings) std::cerr << "imp study report: warning: " << w << "\n";
  const study::StudyReport report = study::analyzeStudy(*results, labels, alpha, errors);
  const std::string out = outDir.empty() ? (std::filesystem::path(studyDir) / "report").string() : outDir;
  if (auto s = study::writeReport(report, studyDir, out); !s) return reportError(s.error(), kExitFailure);
  std::cout << (json ? study::reportJson(report) : study::reportTable(report));
  if (!json) std::cout << "report: " << out << "/index.html (CSVs and plots/ beside it)\n";
  return kExitOk;
}

}  // namespace imp::app
