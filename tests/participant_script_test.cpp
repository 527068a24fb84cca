// The scripted participant's plan on its own: times in order, the operator's actions in
// the study's order, slips drawn from the task's list, answers on the scale, the scenario
// the sim rig reads, and the same plan for the same seed.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "runtime/core/yaml_loader.hpp"
#include "runtime/study/participant_script.hpp"

namespace imp::study {
namespace {

Study oven() {
  auto study = loadStudy(std::string(IMP_TEST_CONFIG_DIR) + "/studies/oven-usability.yaml");
  EXPECT_TRUE(study) << study.error().message;
  return study ? std::move(*study) : Study{};
}

ParticipantPlan plan(const Study& study, const Skill& skill, std::uint64_t seed) {
  auto p = planParticipant(study, study.prototype, skill, seed);
  EXPECT_TRUE(p) << p.error().message;
  return p ? std::move(*p) : ParticipantPlan{};
}

TEST(StudyPlan, OperatorActionsFollowTheStudyInTimeOrder) {
  const Study study = oven();
  ASSERT_EQ(study.tasks.size(), 4u);
  const ParticipantPlan p = plan(study, study.simulate->skills.at("C"), 11);
  std::vector<std::string> cmds, tasks;
  for (std::size_t i = 0; i < p.operatorActions.size(); ++i) {
    const OperatorAction& a = p.operatorActions[i];
    if (i > 0) EXPECT_GE(a.atS, p.operatorActions[i - 1].atS) << i;
    if (a.cmd != "mark") cmds.push_back(a.cmd);
    if (a.cmd == "next-task") tasks.push_back(a.task);
  }
  EXPECT_EQ(tasks, (std::vector<std::string>{"t1", "t2", "t3", "t4"}));
  // Profile (3 items) before the tasks, satisfaction (4) after, then the stop.
  const std::vector<std::string> expected{"answer", "answer", "answer", "next-task", "next-task", "next-task", "next-task",
                                          "answer", "answer", "answer", "answer", "stop-session"};
  EXPECT_EQ(cmds, expected);
  EXPECT_GT(p.durationS, p.operatorActions.back().atS);
  std::printf("one simulated participant (group C, seed 11): %.1f s\n", p.durationS);
  for (std::size_t i = 1; i < p.inputs.size(); ++i) EXPECT_GT(p.inputs[i].atS, p.inputs[i - 1].atS) << i;
  // Every input of a task falls between its next-task and the next one.
  for (const PlannedInput& in : p.inputs) {
    double start = -1, end = p.durationS;
    for (const OperatorAction& a : p.operatorActions)
      if (a.cmd == "next-task" && a.task == in.task) start = a.atS;
      else if (a.cmd == "next-task" && start >= 0 && end == p.durationS) end = a.atS;
    EXPECT_GT(in.atS, start) << in.control;
    EXPECT_LT(in.atS, end) << in.control;
  }
}

TEST(StudyPlan, SlipsComeFromTheTasksListAndAreMarked) {
  const Study study = oven();
  Skill clumsy = study.simulate->skills.at("A");
  clumsy.slipP = 1.0;
  const ParticipantPlan p = plan(study, clumsy, 5);
  std::size_t slips = 0, steps = 0, marks = 0;
  for (const Task& t : study.tasks) steps += t.script.size();
  for (const PlannedInput& in : p.inputs) {
    if (!in.slip) continue;
    ++slips;
    const auto& list = study.task(in.task)->slips;
    EXPECT_NE(std::find(list.begin(), list.end(), in.control), list.end()) << in.task << ": " << in.control;
  }
  for (const OperatorAction& a : p.operatorActions) marks += a.cmd == "mark";
  EXPECT_EQ(slips, steps) << "slip_p 1: a slip before every step";
  EXPECT_EQ(marks, slips) << "the observer marks each one";
  Skill careful = clumsy;
  careful.slipP = 0;
  for (const PlannedInput& in : plan(study, careful, 5).inputs) EXPECT_FALSE(in.slip);
}

TEST(StudyPlan, AnswersAreWholeNumbersOnTheScaleForEveryItem) {
  const Study study = oven();
  Skill extreme = study.simulate->skills.at("B");
  extreme.answers["easiness"] = {9, 3};  // beyond the scale: clamped
  const ParticipantPlan p = plan(study, extreme, 2);
  std::set<std::string> answered;
  for (const OperatorAction& a : p.operatorActions) {
    if (a.cmd != "answer") continue;
    EXPECT_TRUE(answered.insert(a.item).second) << a.item << " answered twice";
    EXPECT_EQ(a.value, std::round(a.value)) << a.item;
    EXPECT_GE(a.value, 0) << a.item;
    EXPECT_LE(a.value, 5) << a.item;
    if (a.item == "easiness") EXPECT_EQ(a.value, 5);
  }
  EXPECT_EQ(answered.size(), 7u);
}

TEST(StudyPlan, TheScenarioIsWhatTheSimRigReadsWithOnePressPerPlannedPress) {
  const Study study = oven();
  const ParticipantPlan p = plan(study, study.simulate->skills.at("A"), 3);
  auto scenario = config::parseYaml(p.scenarioYaml, "plan:scenario");
  ASSERT_TRUE(scenario) << scenario.error().message << "\n" << p.scenarioYaml;
  for (const char* key : {"pace", "seed", "head", "hand", "switch", "encoder"}) EXPECT_TRUE(scenario->has(key)) << key;
  std::size_t presses = 0;
  int detents = 0;
  for (const PlannedInput& in : p.inputs) presses += in.detents == 0, detents += in.detents;
  EXPECT_EQ((*scenario->atPath({"switch", "presses"}))->size(), presses);
  int counts = 0;
  for (const ParamNode& turn : (*scenario->atPath({"encoder", "turns"}))->items()) counts += *turn.get<int>("counts");
  EXPECT_EQ(counts, detents * 4) << "overshoots come back; 4 counts a detent";
  EXPECT_EQ(detents, 33 + 90);
  // The fingertip touches the panel (2 mm) when each switch closes.
  const ParamNode& tips = **scenario->atPath({"hand", "fingertip"});
  double previous = -1;
  for (const ParamNode& k : tips.items()) {
    EXPECT_GT(*k.get<double>("t"), previous);
    previous = *k.get<double>("t");
  }
  EXPECT_GE(previous, p.operatorActions.back().atS) << "the hand's path covers the session";
}

TEST(StudyPlan, TheSameSeedGivesTheSamePlanAndAnotherADifferentOne) {
  const Study study = oven();
  const Skill& skill = study.simulate->skills.at("B");
  const ParticipantPlan a = plan(study, skill, 42), b = plan(study, skill, 42), c = plan(study, skill, 43);
  EXPECT_EQ(a.scenarioYaml, b.scenarioYaml);
  ASSERT_EQ(a.operatorActions.size(), b.operatorActions.size());
  for (std::size_t i = 0; i < a.operatorActions.size(); ++i) {
    EXPECT_EQ(a.operatorActions[i].atS, b.operatorActions[i].atS);
    EXPECT_EQ(a.operatorActions[i].value, b.operatorActions[i].value);
  }
  EXPECT_NE(a.scenarioYaml, c.scenarioYaml);
  EXPECT_NE(a.durationS, c.durationS);
}

}  // namespace
}  // namespace imp::study
