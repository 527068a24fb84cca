#include "sim_devices/scene.hpp"

#include <cmath>

namespace imp::sim {
namespace {

Result<Rgb> parseRgb(const ParamNode& node, std::string_view key, Rgb fallback) {
  const ParamNode* child = node.find(key);
  if (child == nullptr) return fallback;
  auto v = child->asNumbers(3);
  if (!v) return std::unexpected(v.error());
  Rgb rgb{};
  for (int i = 0; i < 3; ++i) {
    if ((*v)[i] < 0 || (*v)[i] > 255) return child->error("colour components must be 0..255");
    rgb[i] = static_cast<std::uint8_t>((*v)[i]);
  }
  return rgb;
}

Result<double> positive(const ParamNode& node, std::string_view key, double fallback) {
  auto v = node.getOr<double>(key, fallback);
  if (!v) return v;
  if (*v <= 0) return node.at(key).value()->error("must be > 0");
  return v;
}

Status parseTags(const ParamNode& list, bool onPrototype, const Eigen::Isometry3d& T_board_parent,
                 std::vector<SceneTag>& out) {
  if (!list.isList()) return list.error("expected a list of tags");
  for (const ParamNode& t : list.items()) {
    if (auto s = t.checkKeys({"id", "size", "position", "rpy_deg"}); !s) return s;
    SceneTag tag;
    auto id = t.get<int>("id");
    if (!id) return std::unexpected(id.error());
    if (*id < 0) return t.error("tag id must be >= 0");
    auto size = positive(t, "size", 0);
    if (!size) return std::unexpected(size.error());
    auto pose = parsePose(t);
    if (!pose) return std::unexpected(pose.error());
    for (const SceneTag& other : out)
      if (other.id == *id) return t.error("tag id " + std::to_string(*id) + " is used twice");
    tag.id = *id;
    tag.size = *size;
    tag.T_board_tag = T_board_parent * *pose;
    tag.onPrototype = onPrototype;
    out.push_back(tag);
  }
  return {};
}

Result<SceneControl> parseControl(const ParamNode& c, bool knob) {
  SceneControl control;
  auto id = c.get<std::string>("id");
  if (!id) return std::unexpected(id.error());
  control.id = *id;
  control.isKnob = knob;
  auto center = parseVector3(c, "center");
  if (!center) return std::unexpected(center.error());
  control.center = center->head<2>();
  if (knob || c.has("radius") || c.getOr<std::string>("shape", "rect").value_or("") == "circle") {
    control.shape = SceneControl::Shape::Circle;
    if (knob || c.has("radius")) {
      auto r = positive(c, "radius", 0);
      if (!r) return std::unexpected(r.error());
      control.size = Eigen::Vector2d::Constant(2 * *r);
      return control;
    }
  }
  auto size = c.at("size");
  if (!size) return std::unexpected(size.error());
  auto wh = (*size)->asNumbers(2);
  if (!wh) return std::unexpected(wh.error());
  if ((*wh)[0] <= 0 || (*wh)[1] <= 0) return (*size)->error("sizes must be > 0");
  control.size = Eigen::Vector2d((*wh)[0], (*wh)[1]);
  return control;
}

Status parseControls(const ParamNode& proto, ScenePrototype& out) {
  const ParamNode* controls = proto.find("controls");
  if (controls == nullptr) return {};
  for (const char* kind : {"buttons", "knobs"}) {
    const ParamNode* list = controls->find(kind);
    if (list == nullptr) continue;
    if (!list->isList()) return list->error("expected a list");
    for (const ParamNode& c : list->items()) {
      auto control = parseControl(c, std::string_view(kind) == "knobs");
      if (!control) return std::unexpected(control.error());
      out.controls.push_back(*control);
    }
  }
  return {};
}

// The LCD window and LEDs, drawn on the physical prototype as dark marks.
Status parseMarks(const ParamNode& proto, ScenePrototype& out) {
  const ParamNode* outputs = proto.find("outputs");
  if (outputs == nullptr) return {};
  if (const ParamNode* lcd = outputs->find("lcd")) {
    SceneControl mark;
    mark.id = "lcd";
    auto center = parseVector3(*lcd, "center");
    if (!center) return std::unexpected(center.error());
    auto sizeNode = lcd->at("size");
    if (!sizeNode) return std::unexpected(sizeNode.error());
    auto size = (*sizeNode)->asNumbers(2);
    if (!size) return std::unexpected(size.error());
    mark.center = center->head<2>();
    mark.size = Eigen::Vector2d((*size)[0], (*size)[1]);
    out.marks.push_back(mark);
  }
  if (const ParamNode* leds = outputs->find("leds"); leds != nullptr && leds->isList()) {
    for (const ParamNode& l : leds->items()) {
      auto led = parseControl(l, false);
      if (!led) return std::unexpected(led.error());
      led->shape = SceneControl::Shape::Circle;
      out.marks.push_back(*led);
    }
  }
  return {};
}

Status parsePrototype(const ParamNode& proto, Scene& scene) {
  ScenePrototype& p = scene.prototype;
  p.present = true;
  auto poseNode = proto.at("pose_on_board");
  if (!poseNode) return std::unexpected(poseNode.error());
  if (auto s = (*poseNode)->checkKeys({"position", "rpy_deg"}); !s) return std::unexpected(s.error());
  auto pose = parsePose(**poseNode);
  if (!pose) return std::unexpected(pose.error());
  p.T_board_prototype = *pose;
  auto body = proto.at("body");
  if (!body) return std::unexpected(body.error());
  auto size = parseVector3(**body, "size");
  if (!size) return std::unexpected(size.error());
  if (size->minCoeff() <= 0) return (*body)->error("body size must be > 0");
  p.bodySize = *size;
  auto color = parseRgb(**body, "color_rgb", p.color);
  if (!color) return std::unexpected(color.error());
  p.color = *color;
  if (const ParamNode* tags = proto.find("tags")) {
    if (auto s = parseTags(*tags, true, p.T_board_prototype, scene.tags); !s) return s;
  }
  if (auto s = parseControls(proto, p); !s) return s;
  return parseMarks(proto, p);
}

Status parseChessboard(const ParamNode& node, SceneChessboard& out) {
  if (auto s = node.checkKeys({"inner_corners", "square", "position", "rpy_deg"}); !s) return s;
  auto inner = node.at("inner_corners");
  if (!inner) return std::unexpected(inner.error());
  auto n = (*inner)->asNumbers(2);
  if (!n) return std::unexpected(n.error());
  if ((*n)[0] < 2 || (*n)[1] < 2) return (*inner)->error("needs at least 2 x 2 inner corners");
  auto square = positive(node, "square", 0);
  if (!square) return std::unexpected(square.error());
  auto pose = parsePose(node);
  if (!pose) return std::unexpected(pose.error());
  out = {true, static_cast<int>((*n)[0]), static_cast<int>((*n)[1]), *square, *pose};
  return {};
}

Status parseHand(const ParamNode& hand, SceneHand& out) {
  out.present = true;
  if (auto s = hand.checkKeys({"color_rgb", "finger_radius", "finger_length", "palm_radius",
                               "pointing", "fingertip"});
      !s)
    return s;
  auto color = parseRgb(hand, "color_rgb", out.color);
  auto fr = positive(hand, "finger_radius", out.fingerRadius);
  auto fl = positive(hand, "finger_length", out.fingerLength);
  auto pr = positive(hand, "palm_radius", out.palmRadius);
  for (const Error* e : {color ? nullptr : &color.error(), fr ? nullptr : &fr.error(),
                         fl ? nullptr : &fl.error(), pr ? nullptr : &pr.error()})
    if (e) return std::unexpected(*e);
  out.color = *color;
  out.fingerRadius = *fr;
  out.fingerLength = *fl;
  out.palmRadius = *pr;
  if (hand.has("pointing")) {
    auto d = parseVector3(hand, "pointing");
    if (!d) return std::unexpected(d.error());
    if (d->norm() < 1e-9) return hand.at("pointing").value()->error("must not be zero");
    out.pointing = d->normalized();
  }
  if (const ParamNode* tip = hand.find("fingertip")) {
    auto trajectory = PointTrajectory::parse(*tip);
    if (!trajectory) return std::unexpected(trajectory.error());
    out.fingertip = *trajectory;
  }
  return {};
}

}  // namespace

bool SceneControl::contains(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = p - center;
  if (shape == Shape::Circle) return d.norm() <= size.x() / 2;
  return std::abs(d.x()) <= size.x() / 2 && std::abs(d.y()) <= size.y() / 2;
}

Eigen::Vector3d Scene::fingertipBoard(double t) const {
  return prototype.T_board_prototype * hand.fingertip.at(t);
}

std::string Scene::controlHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& through) const {
  if (!prototype.present || !hand.present) return {};
  const Eigen::Isometry3d T_proto_board = prototype.T_board_prototype.inverse();
  const Eigen::Vector3d o = T_proto_board * origin;
  const Eigen::Vector3d d = T_proto_board.linear() * (through - origin);
  if (std::abs(d.z()) < 1e-12) return {};
  const double s = -o.z() / d.z();
  if (s <= 0) return {};
  const Eigen::Vector2d hit = (o + s * d).head<2>();
  for (const SceneControl& c : prototype.controls)
    if (c.contains(hit)) return c.id;
  return {};
}

Result<Scene> Scene::parse(const ParamNode& config) {
  Scene scene;
  if (const ParamNode* board = config.find("board")) {
    if (auto s = board->checkKeys({"family", "tags"}); !s) return std::unexpected(s.error());
    auto family = board->getOr<std::string>("family", scene.family);
    if (!family) return std::unexpected(family.error());
    scene.family = *family;
    auto boardTags = board->at("tags");
    if (!boardTags) return std::unexpected(boardTags.error());
    if (auto s = parseTags(**boardTags, false, Eigen::Isometry3d::Identity(), scene.tags); !s)
      return std::unexpected(s.error());
  }

  if (const ParamNode* proto = config.find("prototype")) {
    if (auto s = parsePrototype(*proto, scene); !s) return std::unexpected(s.error());
  }

  auto scenario = config.at("scenario");
  if (!scenario) return std::unexpected(scenario.error());
  auto seed = (*scenario)->getOr<std::int64_t>("seed", 1);
  if (!seed) return std::unexpected(seed.error());
  scene.seed = static_cast<std::uint64_t>(*seed);
  auto desk = parseRgb(**scenario, "desk_color_rgb", scene.deskColor);
  if (!desk) return std::unexpected(desk.error());
  scene.deskColor = *desk;
  auto head = (*scenario)->atPath({"head", "keyframes"});
  if (!head) return std::unexpected(head.error());
  auto trajectory = CameraTrajectory::parse(**head);
  if (!trajectory) return std::unexpected(trajectory.error());
  scene.head = *trajectory;
  if (const ParamNode* hand = (*scenario)->find("hand")) {
    if (auto s = parseHand(*hand, scene.hand); !s) return std::unexpected(s.error());
  }
  if (const ParamNode* chess = (*scenario)->find("chessboard")) {
    if (auto s = parseChessboard(*chess, scene.chessboard); !s) return std::unexpected(s.error());
  }
  return scene;
}

}  // namespace imp::sim
