#include "runtime/app/loop_setup.hpp"

#include "runtime/tracking/tracking_config.hpp"

namespace imp::app {

Status configureLoop(const ParamNode& config, LoopResources& res, pipeline::LoopOptions& options) {
  if (const ParamNode* boardNode = config.find("board")) {
    auto board = tracking::Board::parse(*boardNode);
    if (!board) return std::unexpected(board.error());
    if (const ParamNode* prototype = config.find("prototype")) {
      if (auto s = board->addPrototypeTags(*prototype); !s) return s;
    }
    options.board = std::move(*board);
  }
  if (const ParamNode* trackingNode = config.find("tracking")) {
    auto tracking = tracking::parseTrackingConfig(*trackingNode);
    if (!tracking) return std::unexpected(tracking.error());
    options.tracking = *tracking;
  }
  // Hand interaction runs when the config says how to see the glove (`vision`).
  if (const ParamNode* vision = config.find("vision")) {
    auto settings = interaction::HandSettings::parse(*vision);
    if (!settings) return std::unexpected(settings.error());
    auto protoNode = config.at("prototype");
    if (!protoNode) return std::unexpected(protoNode.error());
    auto model = interaction::PrototypeModel::parse(**protoNode);
    if (!model) return std::unexpected(model.error());
    res.hand = std::move(*settings);
    res.prototype = std::move(*model);
    options.prototype = &*res.prototype;
    options.hand = &*res.hand;
    // The tracked pose when there is a board; the sim's ground truth otherwise.
    options.poses = options.board ? nullptr : &res.truthPoses;
  }
  return {};
}

}  // namespace imp::app
