#pragma once
// What `imp run`, `imp daemon`, `imp replay` and the benchmarks share between a run config
// and a frame loop: the rig's devices opened with the product model, the stages configured
// (runtime/pipeline/run_config_stages.hpp), the haptic loop built (`haptics`), a headless GL
// context where the display has none, and the product's behaviour model started.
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

struct PreparedRun {
  pipeline::Rig rig;
  pipeline::LoopOptions options;
  study::SessionVideoSetup video;  // `video:`, at the camera's rate and eye size
  ~PreparedRun();  // stops the behaviour model
};

// (A behaviour model that does not start - a bad mapping, a missing, truncated or broken
// FMU, a port in use - fails the whole preparation, with the reason.)
Result<std::unique_ptr<PreparedRun>> prepareRun(const ParamNode& config, const std::string& outputDir);

// The one run path of `imp run`, `imp replay` and each run of the daemon: the prepared
// run's frame loop on the calling thread until it ends (its hooks say when), then its
// behaviour model stopped - its summary (behavior::behaviorSummary) is final from here.
Result<pipeline::RunStats> runPrepared(PreparedRun& run);

// A study session started for this run (runtime/study/session_start.hpp) and fed by its
// loop: the feed's hooks chained after those already set; the run ends when the session does.
Result<study::StartedSession> attachSession(const study::SessionConfig& session, const std::string& runConfigPath,
                                            const std::string& outDir, PreparedRun& run);

}  // namespace imp::app
