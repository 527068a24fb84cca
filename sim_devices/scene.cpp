#include "sim_devices/scene.hpp"

#include <cmath>

#include "runtime/core/product/control_hit.hpp"
#include "sim_devices/sim_haptic.hpp"

namespace imp::sim {
namespace {

std::vector<SceneTag> sceneTags(const product::Board& board) {
  std::vector<SceneTag> tags;
  for (const product::BoardTag& t : board.tags()) tags.push_back({t.id, t.size, t.T_board_tag, t.onPrototype});
  return tags;
}

SceneControl drawnShape(std::string id, const Eigen::Vector3d& center, const Eigen::Vector2d& size, bool circle,
                        bool knob) {
  SceneControl c;
  c.id = std::move(id);
  c.center = center.head<2>();
  c.size = size;
  c.shape = circle ? SceneControl::Shape::Circle : SceneControl::Shape::Rect;
  c.isKnob = knob;
  return c;
}

// The prototype as the simulated camera draws it: box, panel controls, and the LCD
// window and LEDs as dark marks on the physical prototype.
ScenePrototype scenePrototype(const product::Prototype& proto) {
  ScenePrototype p;
  p.present = true;
  p.T_board_prototype = proto.T_board_prototype;
  p.bodySize = proto.bodySize;
  for (int i = 0; i < 3; ++i) p.color[i] = static_cast<std::uint8_t>(proto.bodyColorRgb[i]);
  for (const product::Control& c : proto.controls)
    p.controls.push_back(drawnShape(c.id, c.center, c.size, c.shape == product::Control::Shape::Circle,
                                    c.kind == product::Control::Kind::Knob));
  if (proto.outputs.hasLcd)
    p.marks.push_back(drawnShape("lcd", proto.outputs.lcd.center, proto.outputs.lcd.size, false, false));
  for (const product::OutputPatch& led : proto.outputs.leds)
    p.marks.push_back(drawnShape(led.id, led.center, led.size, true, false));
  return p;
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

Status parseArm(const ParamNode& haptic, SceneArm& out) {
  const ParamNode* base = haptic.find("base");
  if (base == nullptr || base->isNull()) return {};
  if (auto s = base->checkKeys({"position", "rpy_deg"}); !s) return s;
  auto pose = parsePose(*base);
  if (!pose) return std::unexpected(pose.error());
  out.present = true;
  out.T_board_base = *pose;
  out.chain = SimHapticGeometry::chain();
  if (const ParamNode* grip = haptic.find("grip"); grip != nullptr && !grip->isNull())
    if (auto s = parseGrip(*grip, out.grip); !s) return s;
  return {};
}

}  // namespace

ArmPose Scene::armPose(const std::array<double, kMaxHapticJoints>& joints) const {
  ArmPose pose;
  for (const Eigen::Isometry3d& T_base_link : linkPoses(arm.chain, joints))
    pose.T_board_link.push_back(arm.T_board_base * T_base_link);
  if (!pose.T_board_link.empty()) {
    pose.T_board_tip = pose.T_board_link.back();
    pose.T_board_tip.translate(arm.chain.links.back().end);
  }
  return pose;
}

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
  const product::ControlHit hit =
      product::hitControl(panelControls, T_proto_board * origin, T_proto_board.linear() * (through - origin));
  return hit.control != nullptr ? hit.control->id : std::string();
}

Result<Scene> Scene::build(const product::ProductModel& product, const ParamNode& scenario) {
  Scene scene;
  if (product.board) {
    scene.family = product.board->family();
    scene.tags = sceneTags(*product.board);
  }
  if (product.prototype) {
    scene.prototype = scenePrototype(*product.prototype);
    scene.panelControls = product.prototype->controls;
  }
  auto seed = scenario.getOr<std::int64_t>("seed", 1);
  if (!seed) return std::unexpected(seed.error());
  scene.seed = static_cast<std::uint64_t>(*seed);
  auto desk = parseRgb(scenario, "desk_color_rgb", scene.deskColor);
  if (!desk) return std::unexpected(desk.error());
  scene.deskColor = *desk;
  auto head = scenario.atPath({"head", "keyframes"});
  if (!head) return std::unexpected(head.error());
  auto trajectory = CameraTrajectory::parse(**head);
  if (!trajectory) return std::unexpected(trajectory.error());
  scene.head = *trajectory;
  if (const ParamNode* hand = scenario.find("hand")) {
    if (auto s = parseHand(*hand, scene.hand); !s) return std::unexpected(s.error());
  }
  if (const ParamNode* background = scenario.find("background")) {
    auto parsed = SceneBackground::parse(*background, scene.seed);
    if (!parsed) return std::unexpected(parsed.error());
    scene.background = std::move(*parsed);
  }
  if (const ParamNode* haptic = scenario.find("haptic"); haptic != nullptr && haptic->isMap())
    if (auto s = parseArm(*haptic, scene.arm); !s) return std::unexpected(s.error());
  if (const ParamNode* chess = scenario.find("chessboard")) {
    if (auto s = parseChessboard(*chess, scene.chessboard); !s) return std::unexpected(s.error());
  }
  return scene;
}

}  // namespace imp::sim
