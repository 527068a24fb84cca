#include "runtime/core/product/board.hpp"

#include "runtime/core/geometry_params.hpp"

namespace imp::product {
namespace {

// The AprilTag families the detector has, and how many codes each one has (ids 0..n-1).
struct Family {
  const char* name;
  int codes;
};
constexpr Family kFamilies[] = {{"tag36h11", 587}, {"tag25h9", 35}, {"tag16h5", 30}};

const Family* familyNamed(const std::string& name) {
  for (const Family& f : kFamilies)
    if (name == f.name) return &f;
  return nullptr;
}

}  // namespace

Result<Board> Board::parse(const ParamNode& node) {
  if (auto s = node.checkKeys({"family", "tags"}); !s) return std::unexpected(s.error());
  Board board;
  auto family = node.getOr<std::string>("family", board.family_);
  if (!family) return std::unexpected(family.error());
  if (familyNamed(*family) == nullptr)
    return node.at("family").value()->error("unknown AprilTag family '" + *family + "' (known: tag36h11, tag25h9, tag16h5)");
  board.family_ = *family;
  auto tags = node.at("tags");
  if (!tags) return std::unexpected(tags.error());
  if (auto s = board.addTags(**tags, Eigen::Isometry3d::Identity(), false); !s) return std::unexpected(s.error());
  if (board.tags_.empty()) return (*tags)->error("a board needs at least one tag");
  return board;
}

Status Board::addTags(const ParamNode& list, const Eigen::Isometry3d& T_board_parent, bool onPrototype) {
  if (!list.isList()) return list.error("expected a list of tags");
  for (const ParamNode& t : list.items()) {
    if (auto s = t.checkKeys({"id", "size", "position", "rpy_deg"}); !s) return s;
    auto id = t.get<int>("id");
    if (!id) return std::unexpected(id.error());
    const Family* family = familyNamed(family_);
    if (*id < 0 || (family != nullptr && *id >= family->codes))
      return t.at("id").value()->error("tag id must be within [0, " + std::to_string(family ? family->codes - 1 : 0) +
                                       "] for " + family_);
    if (find(*id) != nullptr) return t.at("id").value()->error("tag id " + std::to_string(*id) + " is used twice");
    auto size = t.get<double>("size");
    if (!size) return std::unexpected(size.error());
    if (!(*size > 0)) return t.at("size").value()->error("must be > 0");
    auto pose = config::parsePose(t);
    if (!pose) return std::unexpected(pose.error());
    BoardTag tag;
    tag.id = *id;
    tag.size = *size;
    tag.T_board_tag = T_board_parent * *pose;
    tag.onPrototype = onPrototype;
    const double h = *size / 2;
    const Eigen::Vector3d local[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    for (int c = 0; c < 4; ++c) tag.corners[c] = tag.T_board_tag * local[c];
    tags_.push_back(tag);
  }
  return {};
}

const BoardTag* Board::find(int id) const {
  for (const BoardTag& t : tags_)
    if (t.id == id) return &t;
  return nullptr;
}

}  // namespace imp::product
