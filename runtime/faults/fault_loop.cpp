#include "runtime/faults/fault_loop.hpp"

#include <unistd.h>

#include <filesystem>

#include "runtime/core/run_config.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/pipeline/frame_loop.hpp"

namespace imp::faults {
namespace {

void setAt(ParamNode& node, const std::vector<std::string>& path, std::size_t at, const ParamNode& value) {
  if (at + 1 == path.size()) {
    node.set(path[at], value);
    return;
  }
  ParamNode child = node.has(path[at]) ? *node.find(path[at]) : ParamNode::map("bench faults", 0, path[at]);
  setAt(child, path, at + 1, value);
  node.set(path[at], child);
}

bool sameMatrix(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { return a.matrix() == b.matrix(); }

}  // namespace

Status setYaml(ParamNode& root, const std::vector<std::string>& path, const std::string& yaml) {
  std::string where = "bench faults:";
  for (const auto& key : path) where += (where.back() == ':' ? "" : ".") + key;
  auto value = config::parseYaml(yaml, where);
  if (!value) return std::unexpected(value.error());
  setAt(root, path, 0, *value);
  return {};
}

// Every interaction event is sent, refused (counted) or a release the model does not take
// (StateStage); what can vanish is what the model side drops, which it counts.
std::uint64_t LoopOutcome::eventsLost() const { return hasBehavior ? behavior.eventsLost : 0; }

namespace {

// The loop as `imp run` prepares it, with the plan's frames and recording, no pictures,
// no degrading; every frame's camera time and tracking mode kept.
Status runPrepared(const LoopPlan& plan, pipeline::Rig& rig, pipeline::LoopOptions& options, LoopOutcome& o) {
  options.stages.drawFrames = false;
  options.stages.recordDir = plan.recordDir;
  options.limits.frames = plan.frames;
  options.limits.degrade = false;  // the faults, not the machine's load, decide what happens
  double timeS = 0;
  bool keepGoing = true;
  Eigen::Isometry3d lastTracked = Eigen::Isometry3d::Identity();
  options.hooks.keepGoing = [&] { return keepGoing; };
  options.hooks.onPresented = [&](const CompositedFrame&, std::uint64_t, double t) { timeS = t; };
  options.hooks.onFrame = [&](const pipeline::RunStats& stats, const tracking::TrackingResult* tracking) {
    FrameSeen seen{timeS, tracking ? tracking->mode : tracking::TrackingMode::Lost, false};
    if (tracking && !tracking->lost) lastTracked = tracking->T_camL_board;
    if (tracking && tracking->lost && tracking->everTracked) seen.held = sameMatrix(tracking->T_camL_board, lastTracked);
    o.frames.push_back(seen);
    if (plan.onFrame && !plan.onFrame(seen, stats, options.behavior.get())) keepGoing = false;
  };
  pipeline::FrameLoop loop(rig, options);
  auto stats = loop.run();
  if (!stats) o.error = stats.error().message;
  else o.stats = *stats;
  if (rig.glove) o.switchEdgesIgnored = rig.glove->ignoredEdges();
  if (options.behavior) {
    o.hasBehavior = true;
    o.health = options.behavior->health();
    o.behavior = options.behavior->stats();
  }
  return {};
}

}  // namespace

LoopOutcome runFaultLoop(const FaultParts& parts, ParamNode config, const LoopPlan& plan) {
  LoopOutcome o;
  const auto failed = [](const Error& e) {
    LoopOutcome f;
    f.error = e.message;
    return f;
  };
  config::setPace(config, plan.pace);
  if (auto s = config::useNullDisplay(config); !s) return failed(s.error());
  const std::string out = (std::filesystem::temp_directory_path() / ("imp-faults-" + std::to_string(getpid()))).string();
  auto prepared = parts.withRun(config, out, [&](pipeline::Rig& rig, pipeline::LoopOptions& options) {
    return runPrepared(plan, rig, options, o);
  });
  if (!prepared) return failed(prepared.error());
  std::error_code ec;
  std::filesystem::remove_all(out, ec);
  return o;
}

double firstTrackedAfter(const LoopOutcome& o, double fromS) {
  for (const FrameSeen& f : o.frames)
    if (f.timeS >= fromS && f.mode != tracking::TrackingMode::Lost) return f.timeS;
  return -1;
}

}  // namespace imp::faults
