#include "runtime/pipeline/run_config_stages.hpp"

#include "runtime/behavior/create_behavior.hpp"
#include "runtime/core/log.hpp"
#include "runtime/pipeline/run_section.hpp"
#include "runtime/vhmr/vhmr_settings.hpp"

namespace imp::pipeline {
namespace {

Status configureBudget(const ParamNode& config, RunLimits& limits) {
  auto run = parseRunSection(config);
  if (!run) return std::unexpected(run.error());
  if (run->budgetHz) limits.budgetMs = 1000.0 / *run->budgetHz;
  return {};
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
  if (auto run = parseRunSection(config); !run) return std::unexpected(run.error());
  return {};
}

Result<std::shared_ptr<const product::ProductModel>> loadProduct(const ParamNode& config) {
  auto product = product::ProductModel::parse(config);
  if (!product) return std::unexpected(product.error());
  return std::make_shared<const product::ProductModel>(std::move(*product));
}

Status validateRunConfig(const ParamNode& config) {
  if (auto s = checkRunConfig(config); !s) return s;
  auto product = loadProduct(config);
  if (!product) return std::unexpected(product.error());
  LoopOptions probe;
  return configureStages(config, *product, probe);
}

Status configureStages(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                       LoopOptions& options) {
  options.product = std::move(product);
  StageSettings& stages = options.stages;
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

Status configureVhmr(const ParamNode& config, const Rig& rig, LoopOptions& options) {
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

Result<std::shared_ptr<behavior::Behavior>> startBehavior(const product::ProductModel& product) {
  if (!product.prototype || !product.prototype->behavior) return std::shared_ptr<behavior::Behavior>();
  auto b = behavior::createBehavior(*product.prototype->behavior);
  if (!b) return std::unexpected(b.error());
  if (auto s = (*b)->start(); !s) return std::unexpected(s.error());
  return std::shared_ptr<behavior::Behavior>(std::move(*b));
}

}  // namespace imp::pipeline
