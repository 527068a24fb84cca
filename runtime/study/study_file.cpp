#include "runtime/study/study_file.hpp"

#include "runtime/core/config_files.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "runtime/core/yaml_loader.hpp"

namespace fs = std::filesystem;

namespace imp::study {
namespace {

template <class T>
Status errorOf(const Result<T>& r) {
  if (r) return {};
  return std::unexpected(r.error());
}

// A list of names at `key` (absent: empty).
Result<std::vector<std::string>> names(const ParamNode& node, std::string_view key) {
  std::vector<std::string> out;
  const ParamNode* list = node.find(key);
  if (list == nullptr || list->isNull()) return out;
  if (!list->isList()) return list->error("expected a list of names");
  for (const ParamNode& item : list->items()) {
    auto name = item.as<std::string>();
    if (!name) return std::unexpected(name.error());
    if (name->empty()) return item.error("empty name");
    out.push_back(*name);
  }
  return out;
}

Result<std::string> requiredText(const ParamNode& node, std::string_view key) {
  auto text = node.get<std::string>(key);
  if (!text) return text;
  if (text->empty()) return (*node.at(key))->error("must not be empty");
  return text;
}

// [mean, sd] at `key`, sd >= 0; absent: the fallback.
Result<Spread> spread(const ParamNode& node, std::string_view key, Spread fallback) {
  const ParamNode* n = node.find(key);
  if (n == nullptr) return fallback;
  auto v = n->asNumbers(2);
  if (!v) return std::unexpected(v.error());
  if (!std::isfinite((*v)[0]) || !((*v)[1] >= 0) || !std::isfinite((*v)[1])) return n->error("expected [mean, sd] with sd >= 0");
  return Spread{(*v)[0], (*v)[1]};
}

// Ids must be unique where they name things (groups, tasks, items, participants).
Status unique(std::set<std::string>& seen, const std::string& id, const ParamNode& at, const char* what) {
  if (!seen.insert(id).second) return at.error("duplicate " + std::string(what) + " id '" + id + "'");
  return {};
}

Status parseGroups(const ParamNode& root, Study& study) {
  auto list = root.at("groups");
  if (!list) return std::unexpected(list.error());
  if (!(*list)->isList() || (*list)->size() == 0) return (*list)->error("expected a non-empty list of {id, name}");
  std::set<std::string> seen;
  for (const ParamNode& g : (*list)->items()) {
    if (auto s = g.checkKeys({"id", "name"}); !s) return s;
    auto id = requiredText(g, "id");
    if (!id) return std::unexpected(id.error());
    auto name = g.getOr<std::string>("name", *id);
    if (!name) return std::unexpected(name.error());
    if (auto s = unique(seen, *id, g, "group"); !s) return s;
    study.groups.push_back({*id, *name});
  }
  return {};
}

Status parseParticipants(const ParamNode& root, Study& study) {
  const ParamNode* node = root.find("participants");
  if (node == nullptr || node->isNull()) return {};
  if (!node->isMap()) return node->error("expected a map of group id -> [participant ids]");
  std::set<std::string> seen;
  for (const auto& [group, list] : node->members()) {
    if (study.group(group) == nullptr) return list.error("no group '" + group + "' in groups");
    auto ids = names(*node, group);
    if (!ids) return std::unexpected(ids.error());
    for (std::size_t i = 0; i < ids->size(); ++i)
      if (auto s = unique(seen, (*ids)[i], list.items()[i], "participant"); !s) return s;
    study.participants[group] = std::move(*ids);
  }
  return {};
}

Status parseStateLabels(const ParamNode& root, Study& study) {
  const ParamNode* node = root.find("state_labels");
  if (node == nullptr || node->isNull()) return {};
  if (!node->isMap()) return node->error("expected a map of state -> {value: label}");
  for (const auto& [state, labels] : node->members()) {
    if (!labels.isMap() || labels.size() == 0) return labels.error("expected a map of integer value -> label");
    auto& out = study.stateLabels[state];
    std::set<std::string> seen;
    for (const auto& [key, label] : labels.members()) {
      std::int64_t value = 0;
      const auto [ptr, ec] = std::from_chars(key.data(), key.data() + key.size(), value);
      if (ec != std::errc() || ptr != key.data() + key.size())
        return label.error("'" + key + "' is not an integer value (labels name integer states)");
      auto text = label.as<std::string>();
      if (!text) return std::unexpected(text.error());
      if (text->empty() || text->find('"') != std::string::npos) return label.error("a label is a non-empty name without '\"'");
      if (auto s = unique(seen, *text, label, "label"); !s) return s;
      out[value] = *text;
    }
  }
  return {};
}

Status parseErrorRule(const ParamNode& task, ErrorRule& out) {
  const ParamNode* node = task.find("errors");
  if (node == nullptr) return {};
  if (auto s = node->checkKeys({"any_except", "only"}); !s) return s;
  if (node->has("any_except") == node->has("only")) return node->error("expected one of any_except or only");
  out.kind = node->has("only") ? ErrorRule::Kind::Only : ErrorRule::Kind::AnyExcept;
  auto controls = names(*node, out.kind == ErrorRule::Kind::Only ? "only" : "any_except");
  if (!controls) return std::unexpected(controls.error());
  out.controls = std::move(*controls);
  return {};
}

Result<ScriptStep> parseStep(const ParamNode& n) {
  if (!n.isMap()) return n.error("expected {press: button} or {turn: knob, detents: N}");
  if (n.has("press") == n.has("turn")) return n.error("expected one of press or turn");
  ScriptStep step;
  if (n.has("press")) {
    if (auto s = n.checkKeys({"press"}); !s) return std::unexpected(s.error());
    auto id = requiredText(n, "press");
    if (!id) return std::unexpected(id.error());
    step.control = *id;
    return step;
  }
  if (auto s = n.checkKeys({"turn", "detents"}); !s) return std::unexpected(s.error());
  auto id = requiredText(n, "turn");
  auto detents = n.get<int>("detents");
  if (!id) return std::unexpected(id.error());
  if (!detents) return std::unexpected(detents.error());
  if (*detents == 0 || std::abs(*detents) > 10000) return (*n.at("detents"))->error("must be a non-zero detent count within +-10000");
  step.kind = ScriptStep::Kind::Turn;
  step.control = *id;
  step.detents = *detents;
  return step;
}

Status parseScript(const ParamNode& task, Task& out) {
  const ParamNode* script = task.find("script");
  if (script == nullptr || script->isNull()) return {};
  if (!script->isList()) return script->error("expected a list of steps");
  for (const ParamNode& item : script->items()) {
    auto step = parseStep(item);
    if (!step) return std::unexpected(step.error());
    out.script.push_back(std::move(*step));
  }
  return {};
}

Result<Task> parseTask(const ParamNode& n, const StateLabels& labels) {
  if (auto s = n.checkKeys({"id", "title", "instruction", "reset", "success", "time_limit_s", "errors", "script", "slips"}); !s)
    return std::unexpected(s.error());
  Task t;
  t.where = n.where();
  auto id = requiredText(n, "id");
  auto title = n.getOr<std::string>("title", "");
  auto instruction = requiredText(n, "instruction");
  auto success = requiredText(n, "success");
  auto limit = n.get<double>("time_limit_s");
  auto reset = names(n, "reset");
  auto slips = names(n, "slips");
  for (const Status& s : {errorOf(id), errorOf(title), errorOf(instruction), errorOf(success), errorOf(limit), errorOf(reset),
                          errorOf(slips)})
    if (!s) return std::unexpected(s.error());
  if (!(*limit > 0 && *limit <= 86400)) return (*n.at("time_limit_s"))->error("must be within (0, 86400] s");
  auto condition = Condition::parse(*success, labels);
  if (!condition) return (*n.at("success"))->error(condition.error().message);
  t.id = *id;
  t.title = title->empty() ? *id : *title;
  t.instruction = *instruction;
  t.success = std::move(*condition);
  t.timeLimitS = *limit;
  t.reset = std::move(*reset);
  t.slips = std::move(*slips);
  if (auto s = parseErrorRule(n, t.errors); !s) return std::unexpected(s.error());
  if (auto s = parseScript(n, t); !s) return std::unexpected(s.error());
  return t;
}

Status parseTasks(const ParamNode& root, Study& study) {
  auto list = root.at("tasks");
  if (!list) return std::unexpected(list.error());
  if (!(*list)->isList() || (*list)->size() == 0) return (*list)->error("expected a non-empty list of tasks");
  std::set<std::string> seen;
  for (const ParamNode& item : (*list)->items()) {
    if (!item.isMap()) return item.error("expected a task map");
    auto task = parseTask(item, study.stateLabels);
    if (!task) return std::unexpected(task.error());
    if (auto s = unique(seen, task->id, item, "task"); !s) return s;
    study.tasks.push_back(std::move(*task));
  }
  return {};
}

// Labels of points on the scale (the console shows them beside the choices): numbers
// within [min, max].
Status parseScaleLabels(const ParamNode& scale, Questionnaire& q) {
  const ParamNode* labels = scale.find("labels");
  if (labels == nullptr || labels->isNull()) return {};
  if (!labels->isMap()) return labels->error("expected a map of scale value -> label");
  for (const auto& [key, label] : labels->members()) {
    double value = 0;
    const auto [ptr, ec] = std::from_chars(key.data(), key.data() + key.size(), value);
    if (ec != std::errc() || ptr != key.data() + key.size() || !(value >= q.scaleMin && value <= q.scaleMax))
      return label.error("'" + key + "' is not a value on the scale");
    auto text = label.as<std::string>();
    if (!text) return std::unexpected(text.error());
    if (text->empty() || text->size() > 64) return label.error("a label is 1 to 64 bytes");
    q.scaleLabels[value] = *text;
  }
  return {};
}

Result<Questionnaire> parseQuestionnaire(const ParamNode& n, std::set<std::string>& itemIds) {
  if (auto s = n.checkKeys({"id", "when", "scale", "items"}); !s) return std::unexpected(s.error());
  Questionnaire q;
  auto id = requiredText(n, "id");
  auto when = n.getOr<std::string>("when", "after");
  if (!id) return std::unexpected(id.error());
  if (!when) return std::unexpected(when.error());
  if (*when != "before" && *when != "after") return (*n.at("when"))->error("expected before or after (the tasks)");
  q.id = *id;
  q.when = *when == "before" ? Questionnaire::When::Before : Questionnaire::When::After;
  if (const ParamNode* scale = n.find("scale")) {
    if (auto s = scale->checkKeys({"min", "max", "labels"}); !s) return std::unexpected(s.error());
    auto lo = scale->get<double>("min");
    auto hi = scale->get<double>("max");
    if (!lo) return std::unexpected(lo.error());
    if (!hi) return std::unexpected(hi.error());
    if (!(*lo < *hi)) return scale->error("expected min < max");
    // As far as the report reads answers (session_results.cpp): beyond, its squares overflow.
    if (!(std::fabs(*lo) <= 1e6 && std::fabs(*hi) <= 1e6)) return scale->error("expected min and max within [-1e6, 1e6]");
    q.scaleMin = *lo;
    q.scaleMax = *hi;
    if (auto s = parseScaleLabels(*scale, q); !s) return std::unexpected(s.error());
  }
  auto items = n.at("items");
  if (!items) return std::unexpected(items.error());
  if (!(*items)->isList() || (*items)->size() == 0) return (*items)->error("expected a non-empty list of {id, text}");
  for (const ParamNode& item : (*items)->items()) {
    if (auto s = item.checkKeys({"id", "text"}); !s) return std::unexpected(s.error());
    auto itemId = requiredText(item, "id");
    auto text = item.getOr<std::string>("text", "");
    if (!itemId) return std::unexpected(itemId.error());
    if (!text) return std::unexpected(text.error());
    if (auto s = unique(itemIds, *itemId, item, "questionnaire item"); !s) return std::unexpected(s.error());
    q.items.push_back({*itemId, *text});
  }
  return q;
}

Status parseQuestionnaires(const ParamNode& root, Study& study) {
  const ParamNode* list = root.find("questionnaires");
  if (list == nullptr || list->isNull()) return {};
  if (!list->isList()) return list->error("expected a list of questionnaires");
  std::set<std::string> ids, itemIds;
  for (const ParamNode& item : list->items()) {
    auto q = parseQuestionnaire(item, itemIds);
    if (!q) return std::unexpected(q.error());
    if (auto s = unique(ids, q->id, item, "questionnaire"); !s) return s;
    study.questionnaires.push_back(std::move(*q));
  }
  return {};
}

bool knownItem(const Study& study, std::string_view item) {
  for (const Questionnaire& q : study.questionnaires)
    for (const QuestionItem& i : q.items)
      if (i.id == item) return true;
  return false;
}

Result<Skill> parseSkill(const ParamNode& n, const Study& study) {
  if (auto s = n.checkKeys({"read_s", "step_s", "slip_p", "knob_overshoot_detents", "knob_detents_per_s", "answers"}); !s)
    return std::unexpected(s.error());
  Skill k;
  auto read = spread(n, "read_s", k.readS);
  auto step = spread(n, "step_s", k.stepS);
  auto overshoot = spread(n, "knob_overshoot_detents", k.knobOvershootDetents);
  auto slip = n.getOr<double>("slip_p", 0.0);
  auto rate = n.getOr<double>("knob_detents_per_s", k.knobDetentsPerS);
  for (const Status& s : {errorOf(read), errorOf(step), errorOf(overshoot), errorOf(slip), errorOf(rate)})
    if (!s) return std::unexpected(s.error());
  if (!(*slip >= 0 && *slip <= 1)) return (*n.at("slip_p"))->error("a probability: within [0, 1]");
  if (!(*rate > 0 && *rate <= 100)) return (*n.at("knob_detents_per_s"))->error("must be within (0, 100]");
  k.readS = *read;
  k.stepS = *step;
  k.knobOvershootDetents = *overshoot;
  k.slipP = *slip;
  k.knobDetentsPerS = *rate;
  if (const ParamNode* answers = n.find("answers")) {
    if (!answers->isMap()) return answers->error("expected a map of item id -> [mean, sd]");
    for (const auto& [item, value] : answers->members()) {
      if (!knownItem(study, item)) return value.error("no questionnaire item '" + item + "'");
      auto a = spread(*answers, item, {});
      if (!a) return std::unexpected(a.error());
      k.answers[item] = *a;
    }
  }
  return k;
}

Status parseSimulation(const ParamNode& root, Study& study) {
  const ParamNode* node = root.find("simulate");
  if (node == nullptr || node->isNull()) return {};
  if (auto s = node->checkKeys({"participants_per_group", "seed", "run_config", "skills"}); !s) return s;
  Simulation sim;
  auto runConfig = node->getOr<std::string>("run_config", "");
  if (!runConfig) return std::unexpected(runConfig.error());
  if (!runConfig->empty()) sim.runConfig = config::resolveRelative(node->file(), *runConfig);
  auto count = node->getOr<int>("participants_per_group", sim.participantsPerGroup);
  auto seed = node->getOr<std::int64_t>("seed", 1);
  if (!count) return std::unexpected(count.error());
  if (!seed) return std::unexpected(seed.error());
  if (*count < 1 || *count > 1000) return (*node->at("participants_per_group"))->error("must be within [1, 1000]");
  sim.participantsPerGroup = *count;
  sim.seed = static_cast<std::uint64_t>(*seed);
  auto skills = node->at("skills");
  if (!skills) return std::unexpected(skills.error());
  if (!(*skills)->isMap()) return (*skills)->error("expected a map of group id -> skill");
  for (const auto& [group, skillNode] : (*skills)->members()) {
    if (study.group(group) == nullptr) return skillNode.error("no group '" + group + "' in groups");
    if (!skillNode.isMap()) return skillNode.error("expected a skill map");
    auto skill = parseSkill(skillNode, study);
    if (!skill) return std::unexpected(skill.error());
    sim.skills[group] = std::move(*skill);
  }
  study.simulate = std::move(sim);
  return {};
}

Status loadPrototype(const ParamNode& root, Study& study) {
  auto path = requiredText(root, "prototype");
  if (!path) return std::unexpected(path.error());
  const ParamNode& at = **root.at("prototype");
  fs::path file(*path);
  if (file.is_relative() && !root.file().empty()) file = fs::path(root.file()).parent_path() / file;
  auto node = config::loadYaml(file.string());
  if (!node) return at.error(node.error().message, node.error().code);
  auto prototype = product::Prototype::parse(*node);
  if (!prototype) return at.error(prototype.error().message, prototype.error().code);
  if (!prototype->behavior) return at.error(file.string() + " has no behavior: a study needs the product's model");
  study.prototypeFile = file.string();
  study.prototype = std::move(*prototype);
  return {};
}

bool hasEvent(const product::Prototype& p, std::string_view name) {
  const auto& events = p.behavior->events;
  return std::any_of(events.begin(), events.end(), [&](const auto& e) { return e.event == name; });
}

// Without `behavior.states` the model publishes every output: only the model knows them,
// and the session checks the conditions' variables against it at start.
bool knownState(const product::Prototype& p, std::string_view name) {
  const auto& states = p.behavior->states;
  return states.empty() || std::any_of(states.begin(), states.end(), [&](const auto& s) { return s.state == name; });
}

// `id` as a control of `kind` (Button or Knob; nullopt: either) of the prototype.
Status checkControl(const product::Prototype& p, const std::string& id, std::optional<product::Control::Kind> kind,
                    const ParamNode& at) {
  const product::Control* c = p.find(id);
  if (c == nullptr) return at.error("no control '" + id + "' in prototype '" + p.name + "'");
  if (kind && c->kind != *kind)
    return at.error("'" + id + "' is a " + (c->kind == product::Control::Kind::Knob ? "knob" : "button") + ", expected a " +
                    (*kind == product::Control::Kind::Knob ? "knob" : "button"));
  return {};
}

Status checkTask(const Task& t, const ParamNode& n, const product::Prototype& p) {
  using Kind = product::Control::Kind;
  for (std::size_t i = 0; i < t.reset.size(); ++i)
    if (!hasEvent(p, t.reset[i]))
      return n.find("reset")->items()[i].error("'" + t.reset[i] + "' is not an event of the prototype's model");
  for (std::size_t i = 0; i < t.script.size(); ++i) {
    const ScriptStep& step = t.script[i];
    const ParamNode& at = n.find("script")->items()[i];
    if (auto s = checkControl(p, step.control, step.kind == ScriptStep::Kind::Turn ? Kind::Knob : Kind::Button, at); !s)
      return s;
  }
  for (std::size_t i = 0; i < t.slips.size(); ++i)
    if (auto s = checkControl(p, t.slips[i], Kind::Button, n.find("slips")->items()[i]); !s) return s;
  if (const ParamNode* errors = n.find("errors"))
    for (std::size_t i = 0; i < t.errors.controls.size(); ++i)
      if (auto s = checkControl(p, t.errors.controls[i], std::nullopt, errors->members().front().second.items()[i]); !s)
        return s;
  for (const std::string& v : t.success.variables())
    if (!knownState(p, v)) return (*n.at("success"))->error("'" + v + "' is not a state of the prototype's model");
  return {};
}

Status checkAgainstPrototype(const ParamNode& root, Study& study) {
  if (auto s = loadPrototype(root, study); !s) return s;
  if (const ParamNode* labels = root.find("state_labels"))
    for (const auto& [state, node] : labels->members())
      if (!knownState(study.prototype, state)) return node.error("'" + state + "' is not a state of the prototype's model");
  const ParamNode& tasks = **root.at("tasks");
  for (std::size_t i = 0; i < study.tasks.size(); ++i)
    if (auto s = checkTask(study.tasks[i], tasks.items()[i], study.prototype); !s) return s;
  return {};
}

}  // namespace

bool ErrorRule::isError(std::string_view control) const {
  const bool listed = std::find(controls.begin(), controls.end(), control) != controls.end();
  return kind == Kind::Only ? listed : !listed;
}

const Task* Study::task(std::string_view id) const {
  for (const Task& t : tasks)
    if (t.id == id) return &t;
  return nullptr;
}

const Group* Study::group(std::string_view id) const {
  for (const Group& g : groups)
    if (g.id == id) return &g;
  return nullptr;
}

std::optional<std::string> Study::label(std::string_view state, double value) const {
  const auto labels = stateLabels.find(state);
  if (labels == stateLabels.end() || !std::isfinite(value) || value != std::round(value)) return std::nullopt;
  const auto it = labels->second.find(static_cast<std::int64_t>(value));
  if (it == labels->second.end()) return std::nullopt;
  return it->second;
}

Result<Study> parseStudy(const ParamNode& root) {
  if (!root.isMap()) return root.error("expected a study map (study, prototype, groups, tasks, ...)");
  if (auto s = root.checkKeys({"study", "prototype", "groups", "participants", "state_labels", "tasks", "questionnaires",
                               "markers", "simulate"});
      !s)
    return std::unexpected(s.error());
  Study study;
  study.file = root.file();
  auto name = requiredText(root, "study");
  if (!name) return std::unexpected(name.error());
  study.name = *name;
  for (auto* step : {&parseGroups, &parseParticipants, &parseStateLabels, &parseTasks, &parseQuestionnaires, &parseSimulation})
    if (auto s = (*step)(root, study); !s) return std::unexpected(s.error());
  auto markers = parseMarkerTypes(root);
  if (!markers) return std::unexpected(markers.error());
  study.markers = std::move(*markers);
  if (auto s = checkAgainstPrototype(root, study); !s) return std::unexpected(s.error());
  return study;
}

Result<const Questionnaire*> answeredQuestionnaire(const std::vector<Questionnaire>& questionnaires,
                                                   const std::string& questionnaire, const std::string& item) {
  std::string ids;
  for (const Questionnaire& q : questionnaires) {
    ids += (ids.empty() ? "" : ", ") + q.id;
    if (q.id != questionnaire) continue;
    if (std::none_of(q.items.begin(), q.items.end(), [&](const QuestionItem& i) { return i.id == item; }))
      return fail(ErrorCode::NotFound, "answer: questionnaire '" + q.id + "' has no item '" + item + "'");
    return &q;
  }
  return fail(ErrorCode::NotFound, "answer: no questionnaire '" + questionnaire + "' in the study (" + ids + ")");
}

Status checkOnScale(const Questionnaire& q, const std::string& item, double value) {
  if (value >= q.scaleMin && value <= q.scaleMax) return {};
  char text[160];
  std::snprintf(text, sizeof text, "answer: value %g is outside the scale %g..%g of ", value, q.scaleMin, q.scaleMax);
  return fail(ErrorCode::InvalidArgument, text + q.id + "." + item);
}

Status checkAnswer(const std::vector<Questionnaire>& questionnaires, const std::string& questionnaire,
                   const std::string& item, double value) {
  auto q = answeredQuestionnaire(questionnaires, questionnaire, item);
  if (!q) return fail(ErrorCode::InvalidArgument, q.error().message);
  return checkOnScale(**q, item, value);
}

Result<std::vector<Questionnaire>> parseQuestionnaireSection(const ParamNode& root) {
  Study study;
  if (auto s = parseQuestionnaires(root, study); !s) return std::unexpected(s.error());
  return std::move(study.questionnaires);
}

Result<Study> loadStudy(const std::string& path) {
  auto root = config::loadYaml(path);
  if (!root) return std::unexpected(root.error());
  return parseStudy(*root);
}

}  // namespace imp::study
