#pragma once
// A multi-marker board: tags with known poses in the board frame, so that a pose
// survives when the hand covers some of them. Read from YAML (config/boards/),
// optionally joined by the prototype's own tags (placed by its pose on the board).
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"

namespace imp::tracking {

struct BoardTag {
  int id = 0;
  double size = 0;  // black square edge, metres
  Eigen::Isometry3d T_board_tag = Eigen::Isometry3d::Identity();
  // Corners in the board frame, AprilTag order (see hal/ground_truth.hpp).
  std::array<Eigen::Vector3d, 4> corners;
};

class Board {
 public:
  // `node` holds `family` and `tags: [{id, size, position, rpy_deg}]`.
  static Result<Board> parse(const ParamNode& node);
  // Adds the prototype's `tags` (in its frame), placed by its `pose_on_board`.
  Status addPrototypeTags(const ParamNode& prototype);
  // A run config's `board`, joined by its `prototype`'s tags; nullopt without a board.
  static Result<std::optional<Board>> fromRunConfig(const ParamNode& config);

  const std::string& family() const { return family_; }
  const std::vector<BoardTag>& tags() const { return tags_; }
  const BoardTag* find(int id) const;

 private:
  Status addTags(const ParamNode& list, const Eigen::Isometry3d& T_board_parent);
  std::string family_ = "tag36h11";
  std::vector<BoardTag> tags_;
};

}  // namespace imp::tracking
