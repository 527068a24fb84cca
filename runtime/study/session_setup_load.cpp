#include "runtime/study/session_setup_load.hpp"

#include <algorithm>

#include "runtime/study/study_file.hpp"

namespace imp::study {
namespace {

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// What the running model lacks of a task: a state its condition reads, an event its reset sends.
Status checkAgainstModel(const Task& task, const behavior::Behavior& model) {
  for (const std::string& v : task.success.variables())
    if (!contains(model.stateNames(), v))
      return fail(ErrorCode::InvalidArgument, task.where + ".success: the model has no state '" + v + "' (it has " +
                                                  joined(model.stateNames()) + ")");
  for (const std::string& e : task.reset)
    if (!contains(model.eventNames(), e))
      return fail(ErrorCode::InvalidArgument, task.where + ".reset: the model takes no event '" + e + "'");
  return {};
}

SessionTask sessionTask(const Task& task) {
  SessionTask t;
  t.id = task.id;
  t.instruction = task.instruction;
  t.resetEvents = task.reset;
  if (!task.success.empty()) {
    const Condition condition = task.success;
    t.success = [condition](const StateLookup& lookup) { return condition.evaluate(lookup); };
    t.watchedStates = condition.variables();
    t.successText = condition.text();
  }
  t.timeLimitS = task.timeLimitS;
  const ErrorRule rule = task.errors;
  t.isError = [rule](std::string_view control) { return rule.isError(control); };
  return t;
}

}  // namespace

Result<SessionSetup> loadSessionSetup(const std::string& studyFile, const std::string& participant,
                                             const std::string& group, const behavior::Behavior* model) {
  auto st = loadStudy(studyFile);
  if (!st) return std::unexpected(st.error());
  if (st->group(group) == nullptr) {
    std::vector<std::string> ids;
    for (const Group& g : st->groups) ids.push_back(g.id);
    return fail(ErrorCode::InvalidArgument, studyFile + ": group '" + group + "' is not one of the study's (" + joined(ids) + ")");
  }
  SessionSetup s;
  s.study = st->name;
  s.studyFile = studyFile;
  s.participant = participant;
  s.group = group;
  s.prototype = st->prototypeFile;
  s.model = model ? "running (" + std::to_string(model->stateNames().size()) + " states)" : "none";
  s.labels = st->stateLabels;
  s.questionnaires = st->questionnaires;
  s.markers = st->markers;
  for (const Task& task : st->tasks) {
    if (model)
      if (auto c = checkAgainstModel(task, *model); !c) return std::unexpected(c.error());
    s.tasks.push_back(sessionTask(task));
  }
  return s;
}

}  // namespace imp::study
