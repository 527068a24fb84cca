#include "runtime/app/run_setup.hpp"

#include "runtime/app/rig_builder.hpp"
#include "runtime/core/log.hpp"
#include "runtime/pipeline/haptic_setup.hpp"
#include "runtime/pipeline/rig_open.hpp"
#include "runtime/pipeline/run_config_stages.hpp"
#include "runtime/pipeline/session_feed.hpp"

namespace imp::app {
PreparedRun::~PreparedRun() {
  if (options.behavior) options.behavior->stop();
}

Result<std::unique_ptr<PreparedRun>> prepareRun(const ParamNode& config, const std::string& outputDir) {
  if (auto s = pipeline::checkRunConfig(config); !s) return std::unexpected(s.error());
  auto product = pipeline::loadProduct(config);
  if (!product) return std::unexpected(product.error());
  DeviceRegistry registry;
  registerBackends(registry);
  auto rig = buildRig(config, *product, registry, outputDir);
  if (!rig) return std::unexpected(rig.error());
  auto run = std::make_unique<PreparedRun>();
  run->rig = std::move(*rig);
  if (auto s = pipeline::configureStages(config, *product, run->options); !s) return std::unexpected(s.error());
  // The haptic loop (`haptics:`) on the rig's haptic device; it starts with the frames.
  auto haptics = pipeline::makeHapticLoop(config, run->rig);
  if (!haptics) return std::unexpected(haptics.error());
  run->options.haptics = std::move(*haptics);
  if (auto s = pipeline::configureVhmr(config, run->rig, run->options); !s) return std::unexpected(s.error());
  pipeline::prepareGpu(run->options, run->rig, createHeadlessGpu);
  auto video = study::sessionVideoSetup(config, run->rig.camera.get());
  if (!video) return std::unexpected(video.error());
  run->video = *video;
  run->options.stages.presentedFrameScale = video->settings.scale;
  // The product's behaviour runs beside the loop (FMU thread or TCP link). The prototype
  // asks for it, so a model that does not start ends the run before it begins: a run
  // without it would count presses nobody receives.
  auto behavior = pipeline::startBehavior(**product);
  if (!behavior) return withContext(behavior.error(), "behaviour failed: ");
  run->options.behavior = std::move(*behavior);
  return run;
}

Result<pipeline::RunStats> runPrepared(PreparedRun& run) {
  pipeline::FrameLoop loop(run.rig, run.options);
  auto stats = loop.run();
  if (run.options.behavior) run.options.behavior->stop();
  return stats;
}

Result<study::StartedSession> attachSession(const study::SessionConfig& c, const std::string& runConfigPath,
                                            const std::string& outDir, PreparedRun& run) {
  auto started = study::startSession(c, runConfigPath, outDir, run.options.behavior.get(), run.video);
  if (!started) return started;
  pipeline::chainSessionHooks(run.options.hooks, std::make_shared<pipeline::SessionFeed>(started->runner, started->rawDir),
                              run.options.behavior);
  return started;
}

}  // namespace imp::app
