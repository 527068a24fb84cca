#include "runtime/interaction/prototype_model.hpp"

#include <cmath>

namespace imp::interaction {
namespace {

Result<Eigen::Vector3d> vector3(const ParamNode& node, std::string_view key) {
  auto child = node.at(key);
  if (!child) return std::unexpected(child.error());
  auto v = (*child)->asNumbers(3);
  if (!v) return std::unexpected(v.error());
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

Result<Eigen::Vector2d> size2(const ParamNode& node, std::string_view key) {
  auto child = node.at(key);
  if (!child) return std::unexpected(child.error());
  auto v = (*child)->asNumbers(2);
  if (!v) return std::unexpected(v.error());
  if ((*v)[0] <= 0 || (*v)[1] <= 0) return (*child)->error("sizes must be > 0");
  return Eigen::Vector2d((*v)[0], (*v)[1]);
}

Result<double> positive(const ParamNode& node, std::string_view key) {
  auto v = node.get<double>(key);
  if (!v) return v;
  if (!(*v > 0)) return node.at(key).value()->error("must be > 0");
  return v;
}

Result<std::vector<std::string>> names(const ParamNode& node, std::string_view key) {
  std::vector<std::string> out;
  const ParamNode* list = node.find(key);
  if (list == nullptr) return out;
  if (!list->isList()) return list->error("expected a list of names");
  for (const ParamNode& item : list->items()) {
    auto s = item.as<std::string>();
    if (!s) return std::unexpected(s.error());
    out.push_back(*s);
  }
  return out;
}

Eigen::Isometry3d poseOf(const Eigen::Vector3d& position, const Eigen::Vector3d& rpyDeg) {
  const Eigen::Vector3d r = rpyDeg * M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = position;
  return T;
}

// Panel axes for a control facing `normal`: u follows the prototype's x as closely
// as the plane allows, so a panel in z = 0 gets u = x, v = y as the file reads.
Status setFrame(Control& c, const ParamNode& node, const Eigen::Vector3d& normal) {
  if (normal.norm() < 1e-9) return node.error("normal/axis must not be zero");
  c.normal = normal.normalized();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX() - c.normal.dot(Eigen::Vector3d::UnitX()) * c.normal;
  if (u.norm() < 1e-6) u = Eigen::Vector3d::UnitY() - c.normal.dot(Eigen::Vector3d::UnitY()) * c.normal;
  c.u = u.normalized();
  c.v = c.normal.cross(c.u);
  return {};
}

Result<Control> parseButton(const ParamNode& n) {
  if (auto s = n.checkKeys({"id", "center", "size", "shape", "normal"}); !s) return std::unexpected(s.error());
  Control c;
  auto id = n.get<std::string>("id");
  auto center = vector3(n, "center");
  auto size = size2(n, "size");
  auto shape = n.getOr<std::string>("shape", "rect");
  for (const Error* e : {id ? nullptr : &id.error(), center ? nullptr : &center.error(),
                         size ? nullptr : &size.error(), shape ? nullptr : &shape.error()})
    if (e) return std::unexpected(*e);
  if (*shape != "rect" && *shape != "circle")
    return n.at("shape").value()->error("expected 'rect' or 'circle', got '" + *shape + "'");
  c.id = *id;
  c.center = *center;
  c.size = *size;
  c.shape = *shape == "circle" ? Control::Shape::Circle : Control::Shape::Rect;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  if (n.has("normal")) {
    auto nv = vector3(n, "normal");
    if (!nv) return std::unexpected(nv.error());
    normal = *nv;
  }
  if (auto s = setFrame(c, n, normal); !s) return std::unexpected(s.error());
  return c;
}

Result<Control> parseKnob(const ParamNode& n) {
  if (auto s = n.checkKeys({"id", "center", "axis", "radius", "counts_per_detent", "angle_range_deg"}); !s)
    return std::unexpected(s.error());
  Control c;
  c.kind = Control::Kind::Knob;
  c.shape = Control::Shape::Circle;
  auto id = n.get<std::string>("id");
  auto center = vector3(n, "center");
  auto radius = positive(n, "radius");
  auto detent = n.getOr<int>("counts_per_detent", 1);
  for (const Error* e : {id ? nullptr : &id.error(), center ? nullptr : &center.error(),
                         radius ? nullptr : &radius.error(), detent ? nullptr : &detent.error()})
    if (e) return std::unexpected(*e);
  if (*detent < 1) return n.at("counts_per_detent").value()->error("must be >= 1");
  c.id = *id;
  c.center = *center;
  c.size = Eigen::Vector2d::Constant(2 * *radius);
  c.countsPerDetent = *detent;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  if (n.has("axis")) {
    auto a = vector3(n, "axis");
    if (!a) return std::unexpected(a.error());
    axis = *a;
  }
  if (auto s = setFrame(c, n, axis); !s) return std::unexpected(s.error());
  c.angleMinRad = 0;
  c.angleMaxRad = 2 * M_PI;
  c.endless = !n.has("angle_range_deg");
  if (const ParamNode* range = n.find("angle_range_deg")) {
    auto r = range->asNumbers(2);
    if (!r) return std::unexpected(r.error());
    if (!((*r)[1] > (*r)[0])) return range->error("expected [min, max] with max > min");
    c.angleMinRad = (*r)[0] * M_PI / 180.0;
    c.angleMaxRad = (*r)[1] * M_PI / 180.0;
  }
  return c;
}

Result<OutputPatch> parsePatch(const ParamNode& n, bool led) {
  OutputPatch p;
  if (led) {
    if (auto s = n.checkKeys({"id", "center", "radius"}); !s) return std::unexpected(s.error());
    auto id = n.get<std::string>("id");
    if (!id) return std::unexpected(id.error());
    p.id = *id;
    auto r = positive(n, "radius");
    if (!r) return std::unexpected(r.error());
    p.size = Eigen::Vector2d::Constant(2 * *r);
  } else {
    p.id = "lcd";
    auto s = size2(n, "size");
    if (!s) return std::unexpected(s.error());
    p.size = *s;
  }
  auto c = vector3(n, "center");
  if (!c) return std::unexpected(c.error());
  p.center = *c;
  return p;
}

Status parseOutputs(const ParamNode& node, Outputs& out) {
  if (auto s = node.checkKeys({"lcd", "leds", "knob_orientation"}); !s) return s;
  if (const ParamNode* lcd = node.find("lcd")) {
    if (auto s = lcd->checkKeys({"center", "size", "digits", "colon", "icons"}); !s) return s;
    auto patch = parsePatch(*lcd, false);
    if (!patch) return std::unexpected(patch.error());
    auto digits = names(*lcd, "digits");
    auto icons = names(*lcd, "icons");
    auto colon = lcd->getOr<std::string>("colon", "");
    for (const Error* e : {digits ? nullptr : &digits.error(), icons ? nullptr : &icons.error(),
                           colon ? nullptr : &colon.error()})
      if (e) return std::unexpected(*e);
    out.hasLcd = true;
    out.lcd = *patch;
    out.lcdDigits = *digits;
    out.lcdIcons = *icons;
    out.lcdColon = *colon;
  }
  if (const ParamNode* leds = node.find("leds")) {
    if (!leds->isList()) return leds->error("expected a list of LEDs");
    for (const ParamNode& l : leds->items()) {
      auto led = parsePatch(l, true);
      if (!led) return std::unexpected(led.error());
      out.leds.push_back(*led);
    }
  }
  if (const ParamNode* k = node.find("knob_orientation")) {
    if (auto s = k->checkKeys({"knob", "state"}); !s) return s;
    auto knob = k->get<std::string>("knob");
    auto state = k->get<std::string>("state");
    if (!knob) return std::unexpected(knob.error());
    if (!state) return std::unexpected(state.error());
    out.orientedKnob = *knob;
    out.knobState = *state;
  }
  return {};
}

}  // namespace

bool Control::contains(const Eigen::Vector2d& p) const {
  if (shape == Shape::Circle) return p.norm() <= size.x() / 2;
  return std::abs(p.x()) <= size.x() / 2 && std::abs(p.y()) <= size.y() / 2;
}

const Control* PrototypeModel::find(std::string_view id) const {
  for (const Control& c : controls)
    if (c.id == id) return &c;
  return nullptr;
}

const Control* PrototypeModel::firstKnob() const {
  for (const Control& c : controls)
    if (c.kind == Control::Kind::Knob) return &c;
  return nullptr;
}

Result<PrototypeModel> PrototypeModel::parse(const ParamNode& proto) {
  PrototypeModel model;
  auto name = proto.getOr<std::string>("name", "prototype");
  if (!name) return std::unexpected(name.error());
  model.name = *name;
  if (const ParamNode* pose = proto.find("pose_on_board")) {
    if (auto s = pose->checkKeys({"position", "rpy_deg"}); !s) return std::unexpected(s.error());
    auto position = vector3(*pose, "position");
    if (!position) return std::unexpected(position.error());
    Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
    if (pose->has("rpy_deg")) {
      auto r = vector3(*pose, "rpy_deg");
      if (!r) return std::unexpected(r.error());
      rpy = *r;
    }
    model.T_board_prototype = poseOf(*position, rpy);
  }
  if (const ParamNode* body = proto.find("body")) {
    if (auto s = body->checkKeys({"size", "color_rgb"}); !s) return std::unexpected(s.error());
    auto size = vector3(*body, "size");
    if (!size) return std::unexpected(size.error());
    if (size->minCoeff() <= 0) return body->at("size").value()->error("every side must be > 0");
    model.bodySize = *size;
    if (body->has("color_rgb")) {
      auto colour = vector3(*body, "color_rgb");
      if (!colour) return std::unexpected(colour.error());
      if (colour->minCoeff() < 0 || colour->maxCoeff() > 255)
        return body->at("color_rgb").value()->error("components must be in 0..255");
      model.bodyColorRgb = *colour;
    }
  }
  if (const ParamNode* controls = proto.find("controls")) {
    if (auto s = controls->checkKeys({"buttons", "knobs"}); !s) return std::unexpected(s.error());
    for (const char* kind : {"buttons", "knobs"}) {
      const ParamNode* list = controls->find(kind);
      if (list == nullptr) continue;
      if (!list->isList()) return list->error("expected a list");
      for (const ParamNode& item : list->items()) {
        auto c = std::string_view(kind) == "knobs" ? parseKnob(item) : parseButton(item);
        if (!c) return std::unexpected(c.error());
        if (model.find(c->id) != nullptr) return item.error("control id '" + c->id + "' is used twice");
        model.controls.push_back(std::move(*c));
      }
    }
  }
  if (const ParamNode* outputs = proto.find("outputs"))
    if (auto s = parseOutputs(*outputs, model.outputs); !s) return std::unexpected(s.error());
  if (!model.outputs.orientedKnob.empty() && model.find(model.outputs.orientedKnob) == nullptr)
    return proto.atPath({"outputs", "knob_orientation"}).value()->error(
        "names knob '" + model.outputs.orientedKnob + "', which controls.knobs does not declare");
  return model;
}

}  // namespace imp::interaction
