// The oven on the simulated rig, through the whole pipeline (camera, tracking, hand,
// ray cast, glove switch, encoder, FMU): the demo run of config/sim/oven.yaml, and one
// task of the example study done by a planned participant, which must meet its success
// condition on a state of the model on the way (the FMU's timer runs on wall time, so on a
// slow machine it may have counted below the condition's bound by the run's end).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "runtime/core/run_config.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/study/participant_script.hpp"
#include "tests/loop_fixture.hpp"

namespace imp::study {
namespace {

namespace fs = std::filesystem;

std::string configDir() { return IMP_TEST_CONFIG_DIR; }

// Fast pace (frames as quick as the machine makes them) on the null display.
ParamNode forTest(ParamNode config) {
  ParamNode scenario = **config.at("scenario");
  scenario.set("pace", ParamNode::scalar("fast", "test", 0, "scenario.pace"));
  config.set("scenario", scenario);
  EXPECT_TRUE(config::useNullDisplay(config));
  return config;
}

struct FinalState {
  std::vector<std::string> names;
  std::vector<double> values;
  behavior::BehaviorStats stats;
  std::optional<double> get(std::string_view name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return values[i];
    return std::nullopt;
  }
};

// Runs `frames` frames of `config` and returns the model's state once it has applied every
// event the frames sent (the FMU steps in real time beside the loop).
// `onFrame` (optional) sees each frame's model state, by name.
using StateSeen = std::function<void(const Condition::Lookup&)>;
std::optional<FinalState> runOnSimRig(const ParamNode& config, std::uint64_t frames, StateSeen onFrame = {}) {
  test::LoopFixture run(config);
  if (!run.rig || !run.startModel()) return std::nullopt;
  run.options.limits.frames = frames;
  const std::vector<std::string> names = run.options.behavior->stateNames();
  if (onFrame)
    run.options.hooks.onEvents = [&](const pipeline::FrameEvents& f) {
      if (f.state == nullptr) return;
      onFrame([&](std::string_view name) -> std::optional<double> {
        for (std::size_t i = 0; i < names.size() && i < f.state->values.size(); ++i)
          if (names[i] == name) return f.state->values[i];
        return std::nullopt;
      });
    };
  pipeline::FrameLoop loop(*run.rig, run.options);
  const auto t0 = std::chrono::steady_clock::now();
  auto stats = loop.run();
  EXPECT_TRUE(stats) << stats.error().message;
  if (!stats) return std::nullopt;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%llu frames in %.1f s: %.1f fps\n", static_cast<unsigned long long>(stats->frames), wall,
              static_cast<double>(stats->frames) / wall);
  auto& model = *run.options.behavior;
  FinalState out{model.stateNames(), {}, {}};
  behavior::StateSnapshot snap;
  for (int i = 0; i < 100; ++i) {  // up to 1 s for the last events' step
    out.stats = model.stats();
    if (model.latest(snap) && out.stats.eventsDelivered == out.stats.eventsSent && snap.step > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  out.values = snap.values;
  return out;
}

TEST(StudySim, TheOvenDemoGrillsForFiveAndAHalfMinutes) {
  auto config = config::loadYaml(configDir() + "/sim/oven.yaml");
  ASSERT_TRUE(config) << config.error().message;
  auto state = runOnSimRig(forTest(*config), 210);
  ASSERT_TRUE(state);
  EXPECT_EQ(state->stats.eventsSent, 35u) << "grill, 33 detents, start";
  EXPECT_EQ(state->get("mode"), 2) << "cooking";
  EXPECT_EQ(state->get("function"), 2) << "grill";
  EXPECT_LE(state->get("timer").value_or(0), 330);
  EXPECT_GE(state->get("timer").value_or(0), 300) << "5:30 set, counting down since start";
  EXPECT_EQ(state->get("icon_grill"), 1);
}

// A run config as `imp study` would write one: the rig, board, prototype and vision of the
// oven's sim config around the planned scenario.
fs::path writeRunConfig(const ParticipantPlan& plan) {
  std::ostringstream text;
  text << "rig: !include " << configDir() << "/sim/rig.yaml\n"
       << "board: !include " << configDir() << "/boards/hot-mixer-desk.yaml\n"
       << "prototype: !include " << configDir() << "/prototypes/oven.yaml\n"
       << "vision: !include " << configDir() << "/vision/green-glove.yaml\nscenario:\n";
  std::istringstream lines(plan.scenarioYaml);
  for (std::string line; std::getline(lines, line);) text << "  " << line << "\n";
  const fs::path file = fs::path(::testing::TempDir()) / ("planned-run-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << text.str();
  return file;
}

TEST(StudySim, APlannedParticipantMeetsTaskOnesConditionOnTheSimRig) {
  auto loaded = loadStudy(configDir() + "/studies/oven-usability.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message;
  Study one = *loaded;
  one.tasks = {*loaded->task("t1")};
  one.questionnaires.clear();
  Skill skill = loaded->simulate->skills.at("C");
  skill.slipP = 1.0;  // a slip before each press: harmless to the task, but it must reach the model too
  auto plan = planParticipant(one, one.prototype, skill, 7);
  ASSERT_TRUE(plan) << plan.error().message;
  auto config = config::loadYaml(writeRunConfig(*plan).string());
  ASSERT_TRUE(config) << config.error().message;
  const auto frames = static_cast<std::uint64_t>(std::ceil(plan->durationS * 30));
  bool held = false;
  std::string lastError;
  auto state = runOnSimRig(forTest(*config), frames, [&](const Condition::Lookup& lookup) {
    auto holds = one.tasks[0].success.evaluate(lookup);
    if (!holds) lastError = holds.error().message;
    held = held || (holds && *holds);
  });
  ASSERT_TRUE(state);
  std::printf("task t1: %.1f simulated s, %llu frames, %zu presses\n", plan->durationS,
              static_cast<unsigned long long>(frames), plan->inputs.size());
  EXPECT_EQ(state->stats.eventsSent, plan->inputs.size()) << "every planned press hit its button";
  EXPECT_TRUE(lastError.empty()) << lastError;
  EXPECT_TRUE(held) << one.tasks[0].success.text() << " never held; at the end: mode " << state->get("mode").value_or(-1)
                    << ", timer " << state->get("timer").value_or(-1) << ", power " << state->get("power_w").value_or(-1);
}

}  // namespace
}  // namespace imp::study
