#pragma once
// The marker board: tags with known poses in the board (desk) frame, so that a pose
// survives when the hand covers some of them. The desk's tags from config/boards/,
// joined by the prototype's own tags placed by its pose on the desk. Plain data,
// parsed once (product_model.hpp); tracking, the simulator and calibration read it.
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"

namespace imp::product {

struct BoardTag {
  int id = 0;
  double size = 0;  // black square edge, metres
  Eigen::Isometry3d T_board_tag = Eigen::Isometry3d::Identity();
  // Corners in the board frame, AprilTag order (see hal/ground_truth.hpp).
  std::array<Eigen::Vector3d, 4> corners;
  bool onPrototype = false;  // carried by the rapid prototype rather than glued to the desk
};

class Board {
 public:
  // `node` holds `family` and `tags: [{id, size, position, rpy_deg}]`.
  static Result<Board> parse(const ParamNode& node);
  // Adds the tags of `list` (each in the frame T_board_parent places on the board).
  Status addTags(const ParamNode& list, const Eigen::Isometry3d& T_board_parent, bool onPrototype);

  const std::string& family() const { return family_; }
  const std::vector<BoardTag>& tags() const { return tags_; }
  const BoardTag* find(int id) const;

 private:
  std::string family_ = "tag36h11";
  std::vector<BoardTag> tags_;
};

}  // namespace imp::product
