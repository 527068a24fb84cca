#include "runtime/app/loop_setup.hpp"

#include "runtime/app/rig_builder.hpp"
#include "runtime/common/log.hpp"
#include "runtime/tracking/tracking_config.hpp"

namespace imp::app {

namespace {

// The compositor needs the prototype (its model and outputs) and a GL context: the
// display's own, else a headless one. Without EGL the run goes on with the CPU overlay.
Status configureRender(const ParamNode& config, pipeline::Rig& rig, LoopResources& res, pipeline::LoopOptions& options) {
  res.render.emplace();
  if (const ParamNode* node = config.find("render")) {
    auto parsed = render::RenderConfig::parse(*node);
    if (!parsed) return std::unexpected(parsed.error());
    res.render = *parsed;
  }
  if (const ParamNode* run = config.find("run"); run != nullptr && run->has("budget_hz")) {
    auto hz = run->get<double>("budget_hz");
    if (!hz) return std::unexpected(hz.error());
    if (*hz <= 0) return run->at("budget_hz").value()->error("must be > 0");
    options.budgetMs = 1000.0 / *hz;
  }
  options.render = &*res.render;
  if (!res.render->enabled || !options.prototype) return {};
  if (rig.display && rig.display->gpuSurface() != nullptr) return {};
  auto gpu = createHeadlessGpu(res.render->headlessPlatform);
  if (!gpu) {
    log::get("render")->warn("no GL context ({}); frames get the CPU overlay instead of the compositor",
                             gpu.error().message);
    return {};
  }
  res.headlessGpu = std::move(*gpu);
  options.gpu = res.headlessGpu.get();
  return {};
}

}  // namespace

Status configureLoop(const ParamNode& config, pipeline::Rig& rig, LoopResources& res, pipeline::LoopOptions& options) {
  auto board = tracking::Board::fromRunConfig(config);
  if (!board) return std::unexpected(board.error());
  options.board = std::move(*board);
  if (const ParamNode* trackingNode = config.find("tracking")) {
    auto tracking = tracking::parseTrackingConfig(*trackingNode);
    if (!tracking) return std::unexpected(tracking.error());
    options.tracking = *tracking;
  }
  // The prototype: what the compositor draws and the hand's ray is cast at.
  if (const ParamNode* protoNode = config.find("prototype")) {
    auto model = interaction::PrototypeModel::parse(*protoNode);
    if (!model) return std::unexpected(model.error());
    res.prototype = std::move(*model);
    options.prototype = &*res.prototype;
  }
  // Hand interaction runs when the config says how to see the glove (`vision`).
  if (const ParamNode* vision = config.find("vision")) {
    auto settings = interaction::HandSettings::parse(*vision);
    if (!settings) return std::unexpected(settings.error());
    if (!res.prototype) return std::unexpected(config.at("prototype").error());  // vision needs a prototype
    res.hand = std::move(*settings);
    options.hand = &*res.hand;
  }
  // The tracked pose when there is a board; the sim's ground truth otherwise.
  if (options.prototype && !options.board) options.poses = &res.truthPoses;
  return configureRender(config, rig, res, options);
}

}  // namespace imp::app
