#include "runtime/core/product/product_model.hpp"

#include "runtime/core/geometry_params.hpp"

namespace imp::product {
namespace {

// The prototype's own tags, placed on the board by its pose_on_board.
Status addPrototypeTags(const ParamNode& prototypeNode, Board& board) {
  const ParamNode* tags = prototypeNode.find("tags");
  if (tags == nullptr) return {};
  auto poseNode = prototypeNode.at("pose_on_board");
  if (!poseNode) return std::unexpected(poseNode.error());
  auto pose = config::parsePose(**poseNode);
  if (!pose) return std::unexpected(pose.error());
  return board.addTags(*tags, *pose, true);
}

}  // namespace

Result<ProductModel> ProductModel::parse(const ParamNode& runConfig) {
  ProductModel model;
  const ParamNode* boardNode = runConfig.find("board");
  const ParamNode* prototypeNode = runConfig.find("prototype");
  if (boardNode != nullptr) {
    auto board = Board::parse(*boardNode);
    if (!board) return std::unexpected(board.error());
    model.board = std::move(*board);
  }
  if (prototypeNode == nullptr) return model;
  auto prototype = Prototype::parse(*prototypeNode);
  if (!prototype) return std::unexpected(prototype.error());
  model.prototype = std::move(*prototype);
  if (!prototypeNode->has("tags")) return model;
  Board joined = model.board ? *model.board : Board();
  if (auto s = addPrototypeTags(*prototypeNode, joined); !s) return std::unexpected(s.error());
  model.board = std::move(joined);
  return model;
}

}  // namespace imp::product
