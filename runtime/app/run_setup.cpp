#include "runtime/app/run_setup.hpp"

#include "runtime/core/yaml_loader.hpp"
#include "runtime/app/haptics_setup.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/behavior/create_behavior.hpp"
#include "runtime/core/log.hpp"
#include "runtime/pipeline/session_feed.hpp"
#include "runtime/pipeline/run_section.hpp"
#include "runtime/vhmr/vhmr_settings.hpp"

namespace imp::app {
namespace {

Status configureBudget(const ParamNode& config, pipeline::RunLimits& limits) {
  auto run = pipeline::parseRunSection(config);
  if (!run) return std::unexpected(run.error());
  if (run->budgetHz) limits.budgetMs = 1000.0 / *run->budgetHz;
  return {};
}

}  // namespace

void prepareGpu(const pipeline::LoopOptions& options, pipeline::Rig& rig) {
  const render::RenderConfig& render = options.stages.render;
  if (!render.enabled || !options.product || (!options.product->prototype && !options.stages.vhmr)) return;
  if (rig.display && rig.display->gpuSurface() != nullptr) return;
  auto gpu = createHeadlessGpu(render.headlessPlatform, render.headlessDevice);
  if (!gpu) {
    log::get("render")->warn("no GL context ({}); frames get the CPU overlay instead of the compositor",
                             gpu.error().message);
    return;
  }
  rig.headlessGpu = std::move(*gpu);
}

namespace {

Result<std::shared_ptr<behavior::Behavior>> startBehavior(const product::ProductModel& product) {
  if (!product.prototype || !product.prototype->behavior) return std::shared_ptr<behavior::Behavior>();
  auto b = behavior::createBehavior(*product.prototype->behavior);
  if (!b) return std::unexpected(b.error());
  if (auto s = (*b)->start(); !s) return std::unexpected(s.error());
  return std::shared_ptr<behavior::Behavior>(std::move(*b));
}

}  // namespace

Status checkRunConfig(const ParamNode& config) {
  if (!config.isMap()) return config.error("a run config is a map (rig, board, prototype, scenario, ...)");
  // haptics: the haptic loop (issue 13); ibr and vhmr: the visuo-haptic desk's image-based
  // background and masks (issue 14); session: a study session (issue 16); daemon: the
  // folders the control socket may name (issue 30, runtime/core/allowed_roots.hpp).
  if (auto s = config.checkKeys({"rig", "board", "prototype", "scenario", "vision", "run", "render", "tracking", "haptics",
                                 "ibr", "vhmr", "session", "daemon", "video"});
      !s)
    return s;
  for (const char* section : {"rig", "board", "prototype", "scenario", "vision", "run", "render", "tracking", "haptics",
                              "ibr", "vhmr", "session", "daemon", "video"})
    if (const ParamNode* node = config.find(section); node != nullptr && !node->isMap())
      return node->error(std::string("`") + section + ":` must be a map");
  // Here, so that every command that runs the loop refuses what `imp run` refuses.
  if (auto run = pipeline::parseRunSection(config); !run) return std::unexpected(run.error());
  return {};
}

Result<std::shared_ptr<const product::ProductModel>> loadProduct(const ParamNode& config) {
  auto product = product::ProductModel::parse(config);
  if (!product) return std::unexpected(product.error());
  return std::make_shared<const product::ProductModel>(std::move(*product));
}

Status configureStages(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                       pipeline::LoopOptions& options) {
  options.product = std::move(product);
  pipeline::StageSettings& stages = options.stages;
  if (const ParamNode* node = config.find("tracking")) {
    auto tracking = tracking::parseTrackingConfig(*node);
    if (!tracking) return std::unexpected(tracking.error());
    stages.tracking = *tracking;
    // The detector must look for the board's tags, not another family's.
    if (options.product->board && node->has("family") && tracking->detector.family != options.product->board->family())
      return node->at("family").value()->error("'" + tracking->detector.family + "' differs from the board's family '" +
                                               options.product->board->family() + "'");
  }
  // Hand interaction runs when the config says how to see the glove (`vision`); it
  // needs a prototype to point at. On a visuo-haptic desk without one, `vision` says only
  // how the camouflage finds the hand holding the stylus.
  if (const ParamNode* vision = config.find("vision")) {
    auto settings = interaction::HandSettings::parse(*vision);
    if (!settings) return std::unexpected(settings.error());
    stages.handKey = settings->segmentation;
    if (!options.product->prototype && !config.has("vhmr")) return std::unexpected(config.at("prototype").error());
    if (options.product->prototype) stages.hand = std::move(*settings);
  }
  if (const ParamNode* node = config.find("render")) {
    auto parsed = render::RenderConfig::parse(*node);
    if (!parsed) return std::unexpected(parsed.error());
    stages.render = *parsed;
  }
  return configureBudget(config, options.limits);
}

Status configureVhmr(const ParamNode& config, const pipeline::Rig& rig, pipeline::LoopOptions& options) {
  const ParamNode* node = config.find("vhmr");
  if (node == nullptr) return {};
  if (!rig.haptic) return node->error("the device to erase is the rig's haptic device: rig.devices.haptic is missing");
  auto settings = vhmr::parseVhmrSettings(*node, rig.haptic->kinematics());
  if (!settings) return std::unexpected(settings.error());
  if (settings->dataset.empty()) {
    log::get("vhmr")->warn("vhmr.dataset is not set (an `imp capture-scene` folder): the device stays in view");
    return {};
  }
  options.stages.vhmr = std::move(*settings);
  return {};
}

PreparedRun::~PreparedRun() {
  if (options.behavior) options.behavior->stop();
}

Result<std::unique_ptr<PreparedRun>> prepareRun(const ParamNode& config, const std::string& outputDir) {
  if (auto s = checkRunConfig(config); !s) return std::unexpected(s.error());
  auto product = loadProduct(config);
  if (!product) return std::unexpected(product.error());
  DeviceRegistry registry;
  registerBackends(registry);
  auto rig = buildRig(config, *product, registry, outputDir);
  if (!rig) return std::unexpected(rig.error());
  auto run = std::make_unique<PreparedRun>();
  run->rig = std::move(*rig);
  if (auto s = configureStages(config, *product, run->options); !s) return std::unexpected(s.error());
  // The haptic loop (`haptics:`) on the rig's haptic device; it starts with the frames.
  auto haptics = makeHapticLoop(config, run->rig);
  if (!haptics) return std::unexpected(haptics.error());
  run->options.haptics = std::move(*haptics);
  if (auto s = configureVhmr(config, run->rig, run->options); !s) return std::unexpected(s.error());
  prepareGpu(run->options, run->rig);
  auto video = study::sessionVideoSetup(config, run->rig.camera.get());
  if (!video) return std::unexpected(video.error());
  run->video = *video;
  run->options.stages.presentedFrameScale = video->settings.scale;
  // The product's behaviour runs beside the loop (FMU thread or TCP link). The prototype
  // asks for it, so a model that does not start ends the run before it begins: a run
  // without it would count presses nobody receives.
  auto behavior = startBehavior(**product);
  if (!behavior) return withContext(behavior.error(), "behaviour failed: ");
  run->options.behavior = std::move(*behavior);
  return run;
}

Status useNullDisplay(ParamNode& config) {
  auto rigNode = config.at("rig");
  if (!rigNode) return std::unexpected(rigNode.error());
  ParamNode rig = **rigNode;
  auto devicesNode = rig.at("devices");
  if (!devicesNode) return std::unexpected(devicesNode.error());
  ParamNode devices = **devicesNode;
  auto display = config::parseYaml("backend: null", "bench:devices.display");
  if (!display) return std::unexpected(display.error());
  devices.set("display", *display);
  rig.set("devices", devices);
  config.set("rig", rig);
  return {};
}

Result<behavior::BehaviorConfig> loadPrototypeBehavior(const std::string& configPath) {
  auto config = config::loadYaml(configPath);
  if (!config) return std::unexpected(config.error());
  auto section = config->atPath({"prototype", "behavior"});
  if (!section) return std::unexpected(section.error());
  return behavior::parseBehaviorConfig(**section);
}

std::string behaviorSummary(const behavior::Behavior& b) {
  const auto h = b.health();
  const auto st = b.stats();
  std::string line = std::string("behaviour: ") + behavior::toString(h.state);
  if (!h.reason.empty()) line += " (" + h.reason + ")";
  line += ", " + std::to_string(st.steps) + " steps, " + std::to_string(st.eventsSent) + " events sent, " +
          std::to_string(st.eventsLost) + " lost";
  return line;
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
