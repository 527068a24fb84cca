// `imp replay SESSION_DIR`: plays a study session back through the runtime - its
// recorded stereo frames (raw/), the glove's and the knob's events in the frames they
// came in, the same model, the operator's commands at the moments they were given -
// into SESSION_DIR/replay/, and says whether the replay reproduced the timeline.
#include <filesystem>
#include <iostream>

#include "runtime/app/command.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/study/session_replay.hpp"
#include "runtime/study/timeline_compare.hpp"

namespace imp::app {
namespace {

namespace fs = std::filesystem;

struct ReplayArgs {
  std::string session;
  bool fast = false;
  bool json = false;
};

int printComparison(const study::TimelineComparison& c, const std::string& replayed, bool asJson) {
  if (asJson) {
    std::cout << json::formatJson({{"reproduced", c.same},
                                   {"lines_compared", c.compared},
                                   {"first_difference", c.firstDifference},
                                   {"max_task_time_diff_s", json::fixed(c.maxTaskTimeDiffS, 3)},
                                   {"timeline", replayed}},
                                  json::Layout::Block)
              << "\n";
  } else if (c.same) {
    std::cout << "imp replay: the timeline is reproduced (" << c.compared << " task, event and error lines alike; task "
              << "times within " << c.maxTaskTimeDiffS << " s); replay in " << replayed << "\n";
  } else {
    std::cout << "imp replay: the replay differs after " << c.compared << " lines: " << c.firstDifference << "\n";
  }
  return c.same ? kExitOk : kExitFailure;
}

int replaySession(const ReplayArgs& args) {
  const std::string session = fs::path(args.session).lexically_normal().string();
  auto recorded = study::readRecordedSession(session);
  if (!recorded) return reportError(recorded.error(), kExitUsage);
  auto schedule = study::operatorSchedule(*recorded);
  if (!schedule) return reportError(schedule.error(), kExitUsage);
  const std::string& runConfig = recorded->runConfig;
  auto config = loadConfig(runConfig);
  if (!config) return reportError(withContext(config.error(), "the session's run config: ").error(), kExitUsage);
  if (auto s = config::useRecordedDevices(*config, fs::absolute(session + "/raw").string(), !args.fast); !s)
    return reportError(s.error(), kExitUsage);
  const std::string out = session + "/replay";
  fs::remove_all(out);
  auto prepared = prepareRun(*config, out);
  if (!prepared) return reportError(prepared.error(), exitCodeFor(prepared.error()));
  study::SessionConfig c;
  c.studyFile = fs::path(session).parent_path().parent_path().string() + "/study.yaml";
  c.participant = recorded->participant;
  c.group = recorded->group;
  c.studyDir = fs::absolute(out).string();
  c.video = false;
  c.schedule = std::move(*schedule);
  c.where = session + "/timeline.jsonl";
  c.model = study::modelOf(*config);
  auto attached = attachSession(c, runConfig, out, **prepared);
  if (!attached) return reportError(attached.error(), exitCodeFor(attached.error()));
  std::cerr << "imp replay: " << session << " (" << (args.fast ? "fast" : "at the recorded pace") << ")\n";
  auto stats = runPrepared(**prepared);
  attached->runner->finish("stopped");
  if (!stats) return reportError(stats.error(), kExitFailure);
  const std::string replayed = attached->sessionDir + "/timeline.jsonl";
  auto again = study::readTimelineLines(replayed);
  if (!again) return reportError(again.error(), kExitFailure);
  return printComparison(study::compareTimelines(recorded->lines, again->lines), replayed, args.json);
}

CLI::App* replayOptions(CLI::App& app, ReplayArgs& a) {
  CLI::App* cmd = app.add_subcommand("replay", "Play a recorded study session back through the runtime and check its timeline");
  cmd->add_option("SESSION_DIR", a.session, "A session folder (STUDY_DIR/sessions/<participant>) recorded with raw frames")
      ->required();
  cmd->add_flag("--fast", a.fast, "As fast as the machine (default: at the recorded pace, as the model ran)");
  cmd->add_flag("--json", a.json, "The comparison as JSON");
  return cmd;
}

}  // namespace

Command addReplayCommand(CLI::App& app) { return addCommand<ReplayArgs>(app, replayOptions, replaySession); }

}  // namespace imp::app
