#include "runtime/app/study_simulate.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "hal/clock.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/out_path.hpp"
#include "runtime/app/study_labels.hpp"
#include "runtime/study/simulation_plan.hpp"

namespace imp::app {
namespace {

namespace fs = std::filesystem;

struct SimulateArgs {
  std::string study;
  std::string out;
  int perGroup = 0;  // 0: the study's participants_per_group
  int jobs = 2;
  bool raw = false, noVideo = false, json = false;
  double alpha = 0.1;
};

// `imp run` of one participant, its output in <id>.log: the same command runs the
// session again by hand (the log's first line says it).
pid_t launch(const study::SimulatedParticipant& p) {
  const std::string frames = std::to_string(p.frames);
  std::vector<std::string> args{"imp", "run", "--config", p.baseConfig, "--scenario", p.scenario, "--session", p.session,
                                "--pace", "fast", "--frames", frames, "--out", p.outDir};
  auto log = files::NewFile::create(p.outDir + ".log");  // a new file of our own, never through a link
  if (!log) return -1;
  const pid_t pid = fork();
  if (pid != 0) return pid;
  if (::dup2(log->fd(), STDERR_FILENO) < 0 || ::dup2(log->fd(), STDOUT_FILENO) < 0) _exit(126);
  std::string line = "#";
  for (const std::string& a : args) line += " " + a;
  std::fprintf(stderr, "%s\n", line.c_str());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv("/proc/self/exe", argv.data());
  _exit(127);
}

// Every participant's session, `jobs` at a time; a failed one is reported and the rest go on.
std::vector<std::string> runAll(const std::vector<study::SimulatedParticipant>& all, int jobs) {
  std::map<pid_t, const study::SimulatedParticipant*> running;
  std::vector<std::string> failures;
  std::size_t next = 0, done = 0;
  const TimestampNs t0 = monotonicNowNs();
  while (done < all.size()) {
    while (next < all.size() && static_cast<int>(running.size()) < jobs) {
      const pid_t pid = launch(all[next]);
      if (pid < 0) failures.push_back(all[next].id + ": cannot start a process");
      else running[pid] = &all[next];
      if (pid < 0) ++done;
      ++next;
    }
    int status = 0;
    const pid_t pid = wait(&status);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const study::SimulatedParticipant& p = *it->second;
    running.erase(it);
    ++done;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) failures.push_back(p.id + ": its run failed (see " + p.outDir + ".log)");
    std::fprintf(stderr, "imp study simulate: [%zu/%zu] %s (group %s, %.0f s simulated) %s, %.0f s elapsed\n", done,
                 all.size(), p.id.c_str(), p.group.c_str(), p.simulatedS, ok ? "done" : "FAILED",
                 nsToSeconds(monotonicNowNs() - t0));
  }
  return failures;
}

int simulate(const SimulateArgs& args) {
  auto st = study::loadStudy(args.study);
  if (!st) return reportError(st.error(), kExitUsage);
  if (!st->simulate)
    return reportError({ErrorCode::InvalidArgument, args.study + ": no simulate: section (the scripted participants)"}, kExitUsage);
  if (st->simulate->runConfig.empty())
    return reportError({ErrorCode::InvalidArgument, args.study + ": simulate.run_config: the run config the participants run in"},
                       kExitUsage);
  const std::string studyDir = fs::absolute(args.out.empty() ? "studies/" + st->name : args.out).lexically_normal().string();
  if (fs::exists(studyDir + "/sessions"))
    return reportError({ErrorCode::InvalidArgument, studyDir + " already holds sessions: give --out another folder"}, kExitUsage);
  // Not through a link planted as sim/ (issue 30, hostile pass 4, the same gap as case 18).
  if (auto s = files::createFoldersNoFollow(studyDir, "sim"); !s) return reportError(s.error(), kExitFailure);
  auto all = study::planSimulation(*st, {.perGroup = args.perGroup, .raw = args.raw, .video = !args.noVideo}, studyDir);
  if (!all) return reportError(all.error(), exitCodeFor(all.error()));
  double simulated = 0;
  for (const study::SimulatedParticipant& p : *all) simulated += p.simulatedS;
  std::fprintf(stderr, "imp study simulate: %zu participants, %.0f s of sessions, %d at a time, into %s\n", all->size(),
               simulated, args.jobs, studyDir.c_str());
  const std::vector<std::string> failures = runAll(*all, std::max(1, args.jobs));
  for (const std::string& f : failures) std::fprintf(stderr, "imp study simulate: %s\n", f.c_str());
  const int reported = reportStudy(studyDir, studyDir + "/report", args.alpha, args.json);
  if (reported != kExitOk) return reported;
  return failures.empty() ? kExitOk : kExitFailure;
}

CLI::App* simulateOptions(CLI::App& group, SimulateArgs& a) {
  CLI::App* cmd = group.add_subcommand("simulate", "Run a whole study on the simulated rig: sessions, videos, timelines, report");
  cmd->add_option("STUDY_FILE", a.study, "The study file (with a simulate: section)")->required();
  cmd->add_option("--out", a.out, "STUDY_DIR (default: studies/<study>)");
  cmd->add_option("--participants", a.perGroup, "Participants per group (default: the study's)")->check(CLI::Range(1, 999));
  cmd->add_option("--jobs", a.jobs, "Sessions run at a time")->capture_default_str()->check(CLI::Range(1, 64));
  cmd->add_option("--alpha", a.alpha, "Significance level of the report")->capture_default_str()->check(finiteWithin(1e-6, 0.5));
  cmd->add_flag("--raw", a.raw, "Also record each session's raw frames and inputs (for imp replay)");
  cmd->add_flag("--no-video", a.noVideo, "No session video (left.mp4/right.mp4) per session");
  cmd->add_flag("--json", a.json, "The report as JSON on stdout");
  return cmd;
}

}  // namespace

Command addStudySimulateCommand(CLI::App& studyGroup) {
  return addCommand<SimulateArgs>(studyGroup, simulateOptions, simulate);
}

}  // namespace imp::app
