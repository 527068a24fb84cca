// `imp run`: opens the rig and runs the frame loop; writes frames and stats.json.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "runtime/app/command.hpp"
#include "runtime/pipeline/contact_sheet.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/app/session_preview.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/run_section.hpp"
#include "runtime/behavior/create_behavior.hpp"

namespace imp::app {
namespace {

struct RunArgs {
  std::string config = config::kDefaultConfig;
  std::uint64_t frames = 0;
  std::string out;
  std::string record;
  std::string pace;  // overrides scenario.pace when set
  bool noDegrade = false;
  // A study session (overrides the config's `session:`); --study needs the other two.
  std::string study, participant, group, studyDir;
  std::string scenarioFile, sessionFile;  // replace the config's scenario: / session: sections
  bool preview = false;                   // the operator's window with the session's keys
};

// --scenario FILE / --session FILE: a section from a file of its own over the config's (a
// simulated study runs one base config with each participant's scenario and session).
Status replaceSections(ParamNode& config, const RunArgs& args) {
  for (auto [key, file] : {std::pair{"scenario", &args.scenarioFile}, std::pair{"session", &args.sessionFile}}) {
    if (file->empty()) continue;
    auto section = config::loadYaml(*file);
    if (!section) return std::unexpected(section.error());
    if (!section->isMap()) return section->error(std::string("a ") + key + ": section is a map");
    config.set(key, *section);
  }
  return {};
}

// The session of this run: the config's `session:`, with the command line's choices over it.
Result<std::optional<study::SessionConfig>> sessionOf(const ParamNode& config, const RunArgs& args) {
  auto session = study::readSessionConfig(config);
  if (!session) return session;
  if (args.study.empty() && args.participant.empty() && args.group.empty() && args.studyDir.empty()) return session;
  study::SessionConfig c = session->value_or(study::SessionConfig{});
  if (!args.study.empty()) c.studyFile = args.study;
  if (!args.participant.empty()) c.participant = args.participant;
  if (!args.group.empty()) c.group = args.group;
  if (!args.studyDir.empty()) c.studyDir = args.studyDir;
  if (c.where.empty()) c.where = "imp run --study";
  if (c.studyFile.empty() || c.participant.empty() || c.group.empty())
    return fail(ErrorCode::InvalidArgument, "imp run: a session needs --study, --participant and --group (or a session: section)");
  if (!study::validParticipantId(c.participant))
    return fail(ErrorCode::InvalidArgument, "--participant: 1 to 64 bytes, no '/', no control characters, not starting with '.'");
  return std::optional<study::SessionConfig>(std::move(c));
}

// Ctrl-C or SIGTERM: the run ends as if it reached its last frame - stats.json written,
// the video finalized, the model stopped and its unpack folder removed.
std::atomic<bool> gStopRequested{false};
extern "C" void onStopSignal(int) { gStopRequested = true; }

void stopOnSignals() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

Result<std::optional<study::StartedSession>> attachRunSession(const ParamNode& config, const RunArgs& args, const std::string& out,
                                                        PreparedRun& setup) {
  auto sessionConfig = sessionOf(config, args);
  if (!sessionConfig) return std::unexpected(sessionConfig.error());
  if (!*sessionConfig) return std::optional<study::StartedSession>{};
  (*sessionConfig)->model = study::modelOf(config);
  auto attached = attachSession(**sessionConfig, args.config, out, setup);
  if (!attached) return std::unexpected(attached.error());
  std::cerr << "imp run: session of participant " << (*sessionConfig)->participant << " into " << attached->sessionDir << "\n";
  return std::optional<study::StartedSession>(std::move(*attached));
}

// --preview: the operator's window, fed each shown frame after the session has had it.
Result<std::unique_ptr<SessionPreview>> openPreview(const RunArgs& args, const std::optional<study::StartedSession>& session,
                                                    pipeline::LoopHooks& hooks) {
  if (!args.preview) return std::unique_ptr<SessionPreview>{};
  if (!session) return fail(ErrorCode::InvalidArgument, "--preview is the operator's window of a session: give --study too");
  auto preview = SessionPreview::open(session->runner);
  if (!preview) return preview;
  SessionPreview* window = preview->get();
  auto onPresented = hooks.onPresented;
  hooks.onPresented = [window, onPresented](const CompositedFrame& f, std::uint64_t i, double t) {
    if (onPresented) onPresented(f, i, t);
    window->show(f, t);
  };
  return preview;
}

void printProgress(std::uint64_t done, std::uint64_t total) {
  if (total == 0 || (done % std::max<std::uint64_t>(1, total / 10) != 0 && done != total)) return;
  std::fprintf(stderr, "\rimp run: %llu/%llu frames (%3.0f%%)%s", static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total), 100.0 * done / total, done == total ? "\n" : "");
}

// The run's frame count, output folder (made) and loop settings from the command line over
// the config's `run:`.
Result<std::unique_ptr<PreparedRun>> prepareFromArgs(const ParamNode& config, const RunArgs& args,
                                                     const pipeline::RunSection& run, std::string& out) {
  out = !args.out.empty() ? args.out : run.out.empty() ? std::string("out") : run.out;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return fail(ErrorCode::Io, out + ": cannot create the output directory: " + ec.message());
  auto prepared = prepareRun(config, out);
  if (!prepared) return prepared;
  pipeline::LoopOptions& options = (*prepared)->options;
  options.limits.frames = args.frames != 0 ? args.frames : run.frames;
  if (args.noDegrade) options.limits.degrade = false;
  options.stages.recordDir = args.record;
  options.hooks.progress = printProgress;
  stopOnSignals();
  options.hooks.keepGoing = [] { return !gStopRequested.load(); };
  if (options.limits.frames == 0) std::cerr << "imp run: running until the camera ends or Ctrl-C\n";
  return prepared;
}

// What the run leaves in OUT: stats.json, the contact sheet; and its summary lines.
int finishRun(const pipeline::RunStats& stats, const pipeline::ContactSheet& sheet, const std::string& out) {
  if (gStopRequested) std::cerr << "\nimp run: stopped by a signal after " << stats.frames << " frames\n";
  const std::string statsPath = out + "/stats.json";
  if (auto s = pipeline::writeTextFile(statsPath, stats.toJson()); !s) return reportError(s.error(), kExitFailure);
  std::cout << "imp run: " << stats.summaryLine() << "; stats in " << statsPath << "\n";
  if (stats.haptics) std::cout << "imp run: " << haptics::summaryLine(*stats.haptics) << "\n";
  if (sheet.size() > 0) {
    const std::string sheetPath = out + "/contact_sheet.png";
    if (auto s = sheet.write(sheetPath); !s) return reportError(s.error(), kExitFailure);
    std::cout << "imp run: " << sheet.size() << " composited frames in " << sheetPath << "\n";
  }
  return kExitOk;
}

int runPipeline(const RunArgs& args) {
  auto config = loadConfig(args.config);
  if (!config) return reportError(config.error(), kExitUsage);
  if (auto s = replaceSections(*config, args); !s) return reportError(s.error(), kExitUsage);
  if (!args.pace.empty()) setPace(*config, args.pace);
  auto run = pipeline::parseRunSection(*config);
  if (!run) return reportError(run.error(), kExitUsage);
  std::string out;
  auto prepared = prepareFromArgs(*config, args, *run, out);
  if (!prepared) return reportError(prepared.error(), exitCodeFor(prepared.error()));
  PreparedRun& setup = **prepared;
  pipeline::ContactSheet sheet;
  setup.options.hooks.onPresented = [&sheet](const CompositedFrame& f, std::uint64_t i, double t) { sheet.offer(f, i, t); };
  auto session = attachRunSession(*config, args, out, setup);  // after the hooks: it chains onto them
  if (!session) return reportError(session.error(), exitCodeFor(session.error()));
  auto preview = openPreview(args, *session, setup.options.hooks);
  if (!preview) return reportError(preview.error(), kExitUsage);
  auto stats = runPrepared(setup);
  if (*session) {
    (*session)->runner->finish("stopped");
    std::cout << "imp run: " << study::sessionSummaryLine(**session) << "\n";
  }
  if (setup.options.behavior) std::cout << "imp run: " << behavior::behaviorSummary(*setup.options.behavior) << "\n";
  if (!stats) return reportError(stats.error(), kExitFailure);
  return finishRun(*stats, sheet, out);
}

CLI::App* runOptions(CLI::App& app, RunArgs& a) {
  CLI::App* run = app.add_subcommand("run", "Run the pipeline on a rig config (default: the embedded sim rig)");
  run->add_option("--config", a.config, "Run config YAML (rig, board, prototype, scenario)")->capture_default_str();
  run->add_option("--frames", a.frames, "Stop after N frames (default: the config's run.frames)")
      ->check(CLI::Range(std::uint64_t{1}, kMaxFrames));
  run->add_option("--out", a.out, "Output directory for frames and stats.json (default: out)");
  run->add_option("--record", a.record, "Record the camera frames into DIR for the replay backend");
  run->add_option("--pace", a.pace, "Simulated rig: realtime (camera rate) or fast (as quick as the machine)")
      ->check(CLI::IsMember({"fast", "realtime"}));
  run->add_option("--scenario", a.scenarioFile, "The simulated rig's scenario from FILE instead of the config's");
  run->add_option("--session", a.sessionFile, "The session: section from FILE instead of the config's");
  run->add_flag("--preview", a.preview, "A window for the operator of the session: n next task, a abort, m mark, q stop");
  run->add_option("--study", a.study, "Run a study session: the study file (with --participant, --group)");
  run->add_option("--participant", a.participant, "The session's participant id (its folder's name)");
  run->add_option("--group", a.group, "The participant's group, one of the study's");
  run->add_option("--study-dir", a.studyDir, "STUDY_DIR the session goes into (default: OUT/studies/<study>)");
  run->add_flag("--no-degrade", a.noDegrade,
                "Run every stage on every frame, late or not (tests on a loaded machine; the degrade policy "
                "otherwise skips stages that would overrun the budget)");
  return run;
}

}  // namespace

Command addRunCommand(CLI::App& app) { return addCommand<RunArgs>(app, runOptions, runPipeline); }

}  // namespace imp::app
