#include "sim_devices/scene_background.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "runtime/core/geometry_params.hpp"
#include "sim_devices/scene_light.hpp"

namespace imp::sim {
namespace {

constexpr double kDeskPxPerM = 1000;  // about the canvas' resolution at the desk
constexpr double kWallPxPerM = 1000;
constexpr double kPrintPxPerM = 2500;  // labels and spines: print is fine detail
constexpr double kBoardM = 0.018;      // the shelf's boards

cv::Size texels(const Eigen::Vector2d& sizeM, double pxPerM) {
  return {std::max(8, static_cast<int>(std::lround(sizeM.x() * pxPerM))),
          std::max(8, static_cast<int>(std::lround(sizeM.y() * pxPerM)))};
}

Result<Eigen::Vector2d> parseVector2(const ParamNode& node, std::string_view key, Eigen::Vector2d fallback,
                                     bool positiveOnly) {
  const ParamNode* child = node.find(key);
  if (child == nullptr) return fallback;
  auto v = child->asNumbers(2);
  if (!v) return std::unexpected(v.error());
  if (positiveOnly && ((*v)[0] <= 0 || (*v)[1] <= 0)) return child->error("both sizes must be > 0");
  return Eigen::Vector2d((*v)[0], (*v)[1]);
}

Status parseDesk(const ParamNode& node, std::uint64_t seed, SceneBackground& out) {
  if (auto s = node.checkKeys({"size", "center", "color_rgb", "grain"}); !s) return s;
  auto size = parseVector2(node, "size", {1.6, 1.0}, true);
  if (!size) return std::unexpected(size.error());
  auto center = parseVector2(node, "center", {0, 0}, false);
  if (!center) return std::unexpected(center.error());
  auto colour = parseRgb(node, "color_rgb", {150, 112, 76});
  if (!colour) return std::unexpected(colour.error());
  auto grain = node.getOr<double>("grain", 1.0);
  if (!grain) return std::unexpected(grain.error());
  if (*grain < 0 || *grain > 3) return node.at("grain").value()->error("must be in 0..3");
  out.desk.size = *size;
  out.desk.T_board_plane.translation() = Eigen::Vector3d(center->x() - size->x() / 2, center->y() - size->y() / 2, 0);
  // Shaded once here rather than per frame: a desk's normal does not change.
  out.desk.texture = woodTexture(texels(*size, kDeskPxPerM), *colour, *grain, seed) * lambertShade(Eigen::Vector3d::UnitZ());
  return {};
}

Status parseWall(const ParamNode& node, std::uint64_t seed, SceneBackground& out) {
  if (auto s = node.checkKeys({"y", "width", "height", "color_rgb", "pictures"}); !s) return s;
  auto y = node.get<double>("y");
  if (!y) return std::unexpected(y.error());
  auto width = positive(node, "width", 1.6);
  if (!width) return std::unexpected(width.error());
  auto height = positive(node, "height", 0.7);
  if (!height) return std::unexpected(height.error());
  auto colour = parseRgb(node, "color_rgb", {206, 200, 188});
  if (!colour) return std::unexpected(colour.error());
  auto pictures = node.getOr<int>("pictures", 3);
  if (!pictures) return std::unexpected(pictures.error());
  if (*pictures < 0 || *pictures > 12) return node.at("pictures").value()->error("must be 0..12");
  // Its frame: x along the desk's x, y up, z towards the user (the side that is seen).
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  out.hasWall = true;
  out.wall.size = {*width, *height};
  out.wall.T_board_plane.linear() = r;
  out.wall.T_board_plane.translation() = Eigen::Vector3d(-*width / 2, *y, 0);
  out.wall.texture =
      wallTexture(texels(out.wall.size, kWallPxPerM), *colour, *pictures, seed) * lambertShade(r.col(2));
  return {};
}

Status parseBoxes(const ParamNode& list, std::uint64_t seed, SceneBackground& out) {
  if (!list.isList()) return list.error("expected a list of {position, rpy_deg, size, color_rgb}");
  for (const ParamNode& item : list.items()) {
    if (auto s = item.checkKeys({"position", "rpy_deg", "size", "color_rgb"}); !s) return s;
    auto placed = config::parsePlacedBox(item);
    if (!placed) return std::unexpected(placed.error());
    auto colour = parseRgb(item, "color_rgb", {185, 40, 35});
    if (!colour) return std::unexpected(colour.error());
    SceneBox box{placed->pose, placed->size, *colour, {}, {}};
    box.front = labelTexture(texels({placed->size.x(), placed->size.z()}, kPrintPxPerM / 2), *colour,
                             seed + out.boxes.size());
    out.boxes.push_back(std::move(box));
  }
  return {};
}

// Two side boards, a bottom board and a top board, and the books standing between.
void buildShelf(const Eigen::Isometry3d& T_board_shelf, double width, double depth, double height, int books,
                const Rgb& wood, std::uint64_t seed, SceneBackground& out) {
  auto board = [&](const Eigen::Vector3d& centreBottom, const Eigen::Vector3d& size) {
    Eigen::Isometry3d t = T_board_shelf;
    t.translate(centreBottom);
    out.boxes.push_back({t, size, wood, {}, {}});
  };
  board({-(width - kBoardM) / 2, 0, 0}, {kBoardM, depth, height});
  board({(width - kBoardM) / 2, 0, 0}, {kBoardM, depth, height});
  board({0, 0, 0}, {width - 2 * kBoardM, depth, kBoardM});
  board({0, 0, height - kBoardM}, {width - 2 * kBoardM, depth, kBoardM});
  cv::RNG rng(seed ^ 0x5e1fULL);
  double x = -width / 2 + kBoardM + 0.004;
  const double inner = height - 2 * kBoardM;
  for (int i = 0; i < books; ++i) {
    const double w = rng.uniform(0.018, 0.042), h = inner * rng.uniform(0.62, 0.95), d = depth * rng.uniform(0.7, 0.95);
    if (x + w > width / 2 - kBoardM) break;
    const Rgb colour{static_cast<std::uint8_t>(rng.uniform(30, 220)), static_cast<std::uint8_t>(rng.uniform(30, 200)),
                     static_cast<std::uint8_t>(rng.uniform(30, 200))};
    Eigen::Isometry3d t = T_board_shelf;
    t.translate(Eigen::Vector3d(x + w / 2, -depth / 2 + d / 2 + 0.002, kBoardM));
    SceneBox book{t, {w, d, h}, colour, {}, {}};
    book.front = spineTexture(texels({w, h}, kPrintPxPerM), colour, seed + 17 * i);
    out.boxes.push_back(std::move(book));
    x += w + 0.001;
  }
}

Status parseShelf(const ParamNode& node, std::uint64_t seed, SceneBackground& out) {
  if (auto s = node.checkKeys({"position", "rpy_deg", "width", "depth", "height", "books", "color_rgb"}); !s) return s;
  auto pose = config::parsePose(node);
  if (!pose) return std::unexpected(pose.error());
  auto width = positive(node, "width", 0.46);
  auto depth = positive(node, "depth", 0.12);
  auto height = positive(node, "height", 0.32);
  for (const auto* v : {&width, &depth, &height})
    if (!*v) return std::unexpected(v->error());
  if (*width < 0.1 || *height < 0.1) return node.error("a shelf is at least 0.1 m wide and high");
  auto books = node.getOr<int>("books", 11);
  if (!books) return std::unexpected(books.error());
  if (*books < 0 || *books > 60) return node.at("books").value()->error("must be 0..60");
  auto wood = parseRgb(node, "color_rgb", {120, 84, 50});
  if (!wood) return std::unexpected(wood.error());
  buildShelf(*pose, *width, *depth, *height, *books, *wood, seed, out);
  return {};
}

}  // namespace

Result<SceneBackground> SceneBackground::parse(const ParamNode& node, std::uint64_t seed) {
  SceneBackground out;
  if (!node.isMap()) return node.error("expected a map {desk, floor_color_rgb, wall, boxes, shelf}");
  if (auto s = node.checkKeys({"desk", "floor_color_rgb", "wall", "boxes", "shelf"}); !s) return std::unexpected(s.error());
  out.present = true;
  auto floor = parseRgb(node, "floor_color_rgb", out.floorColor);
  if (!floor) return std::unexpected(floor.error());
  out.floorColor = *floor;
  static const ParamNode noDesk = ParamNode::map("", 0, "background.desk");
  const ParamNode* desk = node.find("desk");
  if (auto s = parseDesk(desk != nullptr ? *desk : noDesk, seed, out); !s) return std::unexpected(s.error());
  if (const ParamNode* wall = node.find("wall"))
    if (auto s = parseWall(*wall, seed, out); !s) return std::unexpected(s.error());
  if (const ParamNode* boxes = node.find("boxes"))
    if (auto s = parseBoxes(*boxes, seed, out); !s) return std::unexpected(s.error());
  if (const ParamNode* shelf = node.find("shelf"))
    if (auto s = parseShelf(*shelf, seed, out); !s) return std::unexpected(s.error());
  return out;
}

}  // namespace imp::sim
