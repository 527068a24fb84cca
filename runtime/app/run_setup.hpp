#pragma once
// What `imp run`, `imp daemon` and `imp bench pipeline` share between a run config and
// a frame loop: the product model parsed once, the rig's devices opened with it, the
// stages configured (`tracking`, `vision`, `render`, `run.budget_hz`), the haptic loop
// built (`haptics`), a headless GL context where the display has none, and the
// product's behaviour model started.
#include <memory>
#include <optional>
#include <string>

#include "hal/param_tree.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/media/video_settings.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/rig.hpp"
#include "runtime/study/session_start.hpp"
#include "runtime/study/session_video.hpp"

namespace imp::app {

// The sections a run config may have (rig, board, prototype, scenario, vision, run,
// render, tracking, haptics), each a map: a typo at the top of a run config is an error naming
// it, not a section silently left out.
Status checkRunConfig(const ParamNode& config);

// A run config's product model (board + prototype), parsed once and shared by the
// stages and - through the rig's context - the simulated devices.
Result<std::shared_ptr<const product::ProductModel>> loadProduct(const ParamNode& config);

// The stages' settings of a run config: `tracking`, `vision` (hand interaction, needs a
// prototype), `render` and `run.budget_hz`. `options.product` is set to `product`.
Status configureStages(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                       pipeline::LoopOptions& options);

// `vhmr:` (issue 14) with a `dataset`: the device erased, modelled on the rig's haptic
// device's kinematic chain (a rig without one is an error). Without a dataset the
// section is only the bench's: a warning, and the run shows plain video.
Status configureVhmr(const ParamNode& config, const pipeline::Rig& rig, pipeline::LoopOptions& options);

// (A behaviour model that does not start - a bad mapping, a missing, truncated or broken
// FMU, a port in use - fails the whole preparation, with the reason.)

// A headless GL context into `rig.headlessGpu` when the compositor will run and the
// display has no GPU surface of its own; without one (no EGL) a warning, and frames
// get the CPU overlay.
void prepareGpu(const pipeline::LoopOptions& options, pipeline::Rig& rig);

struct PreparedRun {
  pipeline::Rig rig;
  pipeline::LoopOptions options;
  study::SessionVideoSetup video;  // `video:`, at the camera's rate and eye size
  ~PreparedRun();  // stops the behaviour model
};

Result<std::unique_ptr<PreparedRun>> prepareRun(const ParamNode& config, const std::string& outputDir);

// The one run path of `imp run`, `imp replay` and each run of the daemon: the prepared
// run's frame loop on the calling thread until it ends (its hooks say when), then its
// behaviour model stopped - its summary (behaviorSummary) is final from here.
Result<pipeline::RunStats> runPrepared(PreparedRun& run);

// A study session started for this run (runtime/study/session_start.hpp) and fed by its
// loop: the feed's hooks chained after those already set; the run ends when the session does.
Result<study::StartedSession> attachSession(const study::SessionConfig& session, const std::string& runConfigPath,
                                            const std::string& outDir, PreparedRun& run);

// For the benchmarks: the run config's display replaced by the null one (frames are
// made and dropped).
Status useNullDisplay(ParamNode& config);

// The `prototype.behavior` section of the run config at `configPath` (disk or
// embedded:), for the commands that run the model alone (bench behavior, sim-peer).
Result<behavior::BehaviorConfig> loadPrototypeBehavior(const std::string& configPath);

// "behaviour: running, 512 steps, 3 events sent, 0 lost" (or failed/stopped + reason).
std::string behaviorSummary(const behavior::Behavior& b);

}  // namespace imp::app
