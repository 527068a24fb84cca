// The study file: the example oven study loads, and bad files are refused with file:line
// and the key - unknown keys, duplicate ids, controls and events the prototype lacks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "runtime/study/study_file.hpp"

namespace imp::study {
namespace {

namespace fs = std::filesystem;

const std::string kStudy = std::string(IMP_TEST_CONFIG_DIR) + "/studies/oven-usability.yaml";

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The example study with `from` replaced by `to`, written next to nothing: its prototype
// path made absolute. Returns the load's error message ("" when it loads).
std::string loadEdited(const std::string& from, const std::string& to) {
  std::string text = readAll(kStudy);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return "";
  text.replace(at, from.size(), to);
  const std::string proto = "prototype: ../prototypes/oven.yaml";
  if (const auto p = text.find(proto); p != std::string::npos)
    text.replace(p, proto.size(), "prototype: " + std::string(IMP_TEST_CONFIG_DIR) + "/prototypes/oven.yaml");
  const fs::path file = fs::path(::testing::TempDir()) / ("edited-study-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << text;
  auto study = loadStudy(file.string());
  if (study) return "";
  EXPECT_NE(study.error().message.find(file.filename().string() + ":"), std::string::npos) << study.error().message;
  return study.error().message;
}

TEST(StudyFile, TheOvenStudyLoadsWithItsFourTasksAgainstThePrototype) {
  auto study = loadStudy(kStudy);
  ASSERT_TRUE(study) << study.error().message;
  EXPECT_EQ(study->name, "oven-usability");
  EXPECT_EQ(study->prototype.name, "oven");
  ASSERT_EQ(study->groups.size(), 3u);
  EXPECT_EQ(study->groups[2].name, "mixed reality");
  ASSERT_EQ(study->tasks.size(), 4u);
  // 5.3.4: tasks 1 and 3 with the buttons only, 2 and 4 with the knob.
  for (std::size_t k = 0; k < 4; ++k) {
    bool knob = false;
    for (const ScriptStep& s : study->tasks[k].script) knob = knob || s.kind == ScriptStep::Kind::Turn;
    EXPECT_EQ(knob, k == 1 || k == 3) << study->tasks[k].id;
    EXPECT_EQ(study->tasks[k].reset, (std::vector<std::string>{"stop", "stop"}));
  }
  const Task& grill = *study->task("t2");
  EXPECT_EQ(grill.script[1].detents, 33);
  EXPECT_EQ(grill.success.variables(), (std::vector<std::string>{"mode", "function", "timer"}));
  EXPECT_TRUE(grill.errors.isError("microwave"));
  EXPECT_FALSE(grill.errors.isError("timer_knob"));
  EXPECT_EQ(study->label("mode", 2), "cooking");
  EXPECT_EQ(study->label("function", 6), "defrost");
  EXPECT_FALSE(study->label("timer", 2));
  ASSERT_EQ(study->questionnaires.size(), 2u);
  EXPECT_EQ(study->questionnaires[0].when, Questionnaire::When::Before);
  EXPECT_EQ(study->questionnaires[1].items.size(), 4u);
  ASSERT_TRUE(study->simulate);
  EXPECT_EQ(study->simulate->participantsPerGroup, 10);
  EXPECT_DOUBLE_EQ(study->simulate->skills.at("B").answers.at("clarity").mean, 4.0);
  EXPECT_DOUBLE_EQ(study->simulate->skills.at("A").knobOvershootDetents.mean, 2);
}

TEST(StudyFile, BadKeysAndIdsAreNamedWithFileLineAndKey) {
  const std::string typo = loadEdited("time_limit_s: 120", "time_limit: 120");
  EXPECT_NE(typo.find("tasks[0].time_limit: unknown key 'time_limit'"), std::string::npos) << typo;
  EXPECT_NE(loadEdited("- id: t2", "- id: t1").find("duplicate task id 't1'"), std::string::npos);
  EXPECT_NE(loadEdited("{id: B, name: virtual reality}", "{id: A, name: virtual reality}").find("duplicate group id 'A'"),
            std::string::npos);
  EXPECT_NE(loadEdited("{id: oven_use,", "{id: easiness,").find("duplicate questionnaire item id 'easiness'"),
            std::string::npos);
  EXPECT_NE(loadEdited("{0: idle,", "{zero: idle,").find("state_labels.mode.zero: 'zero' is not an integer value"),
            std::string::npos);
  EXPECT_NE(loadEdited("time_limit_s: 120", "time_limit_s: -1").find("tasks[0].time_limit_s: must be within"),
            std::string::npos);
  EXPECT_NE(loadEdited("slip_p: 0.10,", "slip_p: 1.5,").find("simulate.skills.A.slip_p: a probability"), std::string::npos);
  EXPECT_NE(loadEdited("    A: {read_s", "    D: {read_s").find("simulate.skills.D: no group 'D'"), std::string::npos);
  EXPECT_NE(loadEdited("answers: {easiness: [4.0", "answers: {easy: [4.0").find("no questionnaire item 'easy'"),
            std::string::npos);
  EXPECT_NE(loadEdited("when: before", "when: during").find("questionnaires[0].when: expected before or after"),
            std::string::npos);
}

TEST(StudyFile, TaskControlsEventsAndStatesMustBeThePrototypes) {
  EXPECT_NE(loadEdited("- {press: grill}", "- {press: broil}").find("tasks[1].script[0]: no control 'broil' in prototype 'oven'"),
            std::string::npos);
  EXPECT_NE(loadEdited("- {press: grill}", "- {press: timer_knob}").find("'timer_knob' is a knob, expected a button"),
            std::string::npos);
  EXPECT_NE(loadEdited("{turn: timer_knob, detents: 33}", "{turn: start, detents: 33}").find("'start' is a button, expected a knob"),
            std::string::npos);
  EXPECT_NE(loadEdited("slips: [light, clock]", "slips: [light, lamp]").find("tasks[0].slips[1]: no control 'lamp'"),
            std::string::npos);
  EXPECT_NE(loadEdited("errors: {any_except: [start]}", "errors: {any_except: [go]}").find("tasks[0].errors.any_except[0]"),
            std::string::npos);
  EXPECT_NE(loadEdited("reset: [stop, stop]          #", "reset: [stop, door]          #")
                .find("tasks[0].reset[1]: 'door' is not an event of the prototype's model"),
            std::string::npos);
  EXPECT_NE(loadEdited("timer >= 320", "timr >= 320").find("tasks[1].success: 'timr' is not a state"), std::string::npos);
  const std::string label = loadEdited("function == \"grill\"", "function == \"broil\"");
  EXPECT_NE(label.find("tasks[1].success: column 35: unknown label \"broil\" of 'function'"), std::string::npos) << label;
  EXPECT_NE(loadEdited("prototype: ../prototypes/oven.yaml", "prototype: nowhere.yaml").find("prototype: "), std::string::npos);
}

// Issue 28: the marker types and the scale labels.
TEST(StudyMarkers, TheOvenStudyHasItsMarkerTypesAndScaleLabels) {
  auto study = loadStudy(kStudy);
  ASSERT_TRUE(study) << study.error().message;
  ASSERT_EQ(study->markers.size(), 4u);
  const MarkerType* slip = findMarkerType(study->markers, "slip");
  ASSERT_NE(slip, nullptr);
  EXPECT_EQ(slip->label, "Slip");
  EXPECT_EQ(slip->colour, "#e0a030");
  EXPECT_EQ(slip->severity, 2);
  EXPECT_EQ(findMarkerType(study->markers, "nosuch"), nullptr);
  const Questionnaire& satisfaction = study->questionnaires[1];
  ASSERT_EQ(satisfaction.scaleLabels.size(), 2u);
  EXPECT_EQ(satisfaction.scaleLabels.at(0), "low");
  EXPECT_EQ(satisfaction.scaleLabels.at(5), "high");
}

TEST(StudyMarkers, EachBadMarkerOrLabelIsNamedWithFileLineAndKey) {
  const std::string slip = R"({id: slip, label: "Slip", colour: "#e0a030", severity: 2})";
  struct Case {
    std::string to, expected;
  };
  for (const Case& c : std::vector<Case>{
           {R"({id: slip, label: "Slip", colour: "#e0a030", severity: 5})", "markers[0].severity"},
           {R"({id: slip, label: "Slip", colour: "#e0a030", severity: 0})", "1 (minor) to 4 (critical)"},
           {R"({id: slip, label: "Slip", colour: "orange", severity: 2})", "markers[0].colour"},
           {R"({id: slip, label: "Slip", colour: "#e0a03g", severity: 2})", "six hex digits"},
           {R"({id: "a b", label: "Slip", colour: "#e0a030", severity: 2})", "markers[0].id"},
           {R"({id: slip, label: "Slip", colour: "#e0a030"})", "severity"},
           {R"({id: slip, label: "Slip", colour: "#e0a030", severity: 2, shape: star})", "shape"},
           {R"({id: help, label: "Slip", colour: "#e0a030", severity: 2})", "duplicate marker type id 'help'"},
       })
    EXPECT_NE(loadEdited(slip, c.to).find(c.expected), std::string::npos) << c.to << ": " << loadEdited(slip, c.to);
  const std::string labels = "labels: {0: low, 5: high}";
  EXPECT_NE(loadEdited(labels, "labels: {0: low, 6: high}").find("'6' is not a value on the scale"), std::string::npos);
  EXPECT_NE(loadEdited(labels, "labels: {0: low, x: high}").find("labels.x"), std::string::npos)
      << loadEdited(labels, "labels: {0: low, x: high}");
  EXPECT_NE(loadEdited(labels, "labels: [low, high]").find("scale value -> label"), std::string::npos);
}

}  // namespace
}  // namespace imp::study
