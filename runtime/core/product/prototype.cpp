#include "runtime/core/product/prototype.hpp"

#include <cmath>

#include "runtime/core/geometry_params.hpp"

namespace imp::product {
namespace {

using config::parseVector3;

Result<Eigen::Vector2d> size2(const ParamNode& node, std::string_view key) {
  auto child = node.at(key);
  if (!child) return std::unexpected(child.error());
  auto v = (*child)->asNumbers(2);
  if (!v) return std::unexpected(v.error());
  if (!((*v)[0] > 0) || !((*v)[1] > 0)) return (*child)->error("sizes must be > 0");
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

// The first error of several parsed values, if any.
Status firstError(std::initializer_list<const Error*> errors) {
  for (const Error* e : errors)
    if (e != nullptr) return std::unexpected(*e);
  return {};
}
template <class T>
const Error* errorOf(const Result<T>& r) {
  return r ? nullptr : &r.error();
}

// Panel axes for a control facing `normal`: u follows the prototype's x as closely
// as the plane allows, so a panel in z = 0 gets u = x, v = y as the file reads.
Status setFrame(Control& c, const ParamNode& node, std::string_view key) {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  if (node.has(key)) {
    auto n = parseVector3(node, key);
    if (!n) return std::unexpected(n.error());
    normal = *n;
  }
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
  auto id = n.get<std::string>("id");
  auto center = parseVector3(n, "center");
  auto size = size2(n, "size");
  auto shape = n.getOr<std::string>("shape", "rect");
  if (auto s = firstError({errorOf(id), errorOf(center), errorOf(size), errorOf(shape)}); !s)
    return std::unexpected(s.error());
  if (*shape != "rect" && *shape != "circle")
    return n.at("shape").value()->error("expected 'rect' or 'circle', got '" + *shape + "'");
  Control c;
  c.id = *id;
  c.center = *center;
  c.size = *size;
  c.shape = *shape == "circle" ? Control::Shape::Circle : Control::Shape::Rect;
  if (auto s = setFrame(c, n, "normal"); !s) return std::unexpected(s.error());
  return c;
}

Result<Control> parseKnob(const ParamNode& n) {
  if (auto s = n.checkKeys({"id", "center", "axis", "radius", "counts_per_detent", "angle_range_deg"}); !s)
    return std::unexpected(s.error());
  auto id = n.get<std::string>("id");
  auto center = parseVector3(n, "center");
  auto radius = positive(n, "radius");
  auto detent = n.getOr<int>("counts_per_detent", 1);
  if (auto s = firstError({errorOf(id), errorOf(center), errorOf(radius), errorOf(detent)}); !s)
    return std::unexpected(s.error());
  if (*detent < 1) return n.at("counts_per_detent").value()->error("must be >= 1");
  Control c;
  c.kind = Control::Kind::Knob;
  c.shape = Control::Shape::Circle;
  c.id = *id;
  c.center = *center;
  c.size = Eigen::Vector2d::Constant(2 * *radius);
  c.countsPerDetent = *detent;
  if (auto s = setFrame(c, n, "axis"); !s) return std::unexpected(s.error());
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

Result<OutputPatch> parseLed(const ParamNode& n) {
  if (auto s = n.checkKeys({"id", "center", "radius"}); !s) return std::unexpected(s.error());
  auto id = n.get<std::string>("id");
  auto r = positive(n, "radius");
  auto c = parseVector3(n, "center");
  if (auto s = firstError({errorOf(id), errorOf(r), errorOf(c)}); !s) return std::unexpected(s.error());
  return OutputPatch{*id, *c, Eigen::Vector2d::Constant(2 * *r)};
}

Status parseLcd(const ParamNode& lcd, Outputs& out) {
  if (auto s = lcd.checkKeys({"center", "size", "digits", "colon", "icons"}); !s) return s;
  auto center = parseVector3(lcd, "center");
  auto size = size2(lcd, "size");
  auto digits = names(lcd, "digits");
  auto icons = names(lcd, "icons");
  auto colon = lcd.getOr<std::string>("colon", "");
  if (auto s = firstError({errorOf(center), errorOf(size), errorOf(digits), errorOf(icons), errorOf(colon)}); !s)
    return s;
  out.hasLcd = true;
  out.lcd = OutputPatch{"lcd", *center, *size};
  out.lcdDigits = *digits;
  out.lcdIcons = *icons;
  out.lcdColon = *colon;
  return {};
}

Status parseOutputs(const ParamNode& node, Outputs& out) {
  if (auto s = node.checkKeys({"lcd", "leds", "knob_orientation"}); !s) return s;
  if (const ParamNode* lcd = node.find("lcd"))
    if (auto s = parseLcd(*lcd, out); !s) return s;
  if (const ParamNode* leds = node.find("leds")) {
    if (!leds->isList()) return leds->error("expected a list of LEDs");
    for (const ParamNode& l : leds->items()) {
      auto led = parseLed(l);
      if (!led) return std::unexpected(led.error());
      out.leds.push_back(*led);
    }
  }
  if (const ParamNode* k = node.find("knob_orientation")) {
    if (auto s = k->checkKeys({"knob", "state"}); !s) return s;
    auto knob = k->get<std::string>("knob");
    auto state = k->get<std::string>("state");
    if (auto s = firstError({errorOf(knob), errorOf(state)}); !s) return s;
    out.orientedKnob = *knob;
    out.knobState = *state;
  }
  return {};
}

Status parseBody(const ParamNode& body, Prototype& model) {
  if (auto s = body.checkKeys({"size", "color_rgb"}); !s) return s;
  auto size = parseVector3(body, "size");
  if (!size) return std::unexpected(size.error());
  if (!(size->minCoeff() > 0)) return body.at("size").value()->error("every side must be > 0");
  model.bodySize = *size;
  if (body.has("color_rgb")) {
    auto colour = parseVector3(body, "color_rgb");
    if (!colour) return std::unexpected(colour.error());
    if (!(colour->minCoeff() >= 0 && colour->maxCoeff() <= 255))
      return body.at("color_rgb").value()->error("components must be in 0..255");
    model.bodyColorRgb = *colour;
  }
  return {};
}

Status parseControls(const ParamNode& controls, Prototype& model) {
  if (auto s = controls.checkKeys({"buttons", "knobs"}); !s) return s;
  for (const char* kind : {"buttons", "knobs"}) {
    const ParamNode* list = controls.find(kind);
    if (list == nullptr) continue;
    if (!list->isList()) return list->error("expected a list");
    for (const ParamNode& item : list->items()) {
      auto c = std::string_view(kind) == "knobs" ? parseKnob(item) : parseButton(item);
      if (!c) return std::unexpected(c.error());
      if (model.find(c->id) != nullptr) return item.error("control id '" + c->id + "' is used twice");
      model.controls.push_back(std::move(*c));
    }
  }
  return {};
}

}  // namespace

bool Control::contains(const Eigen::Vector2d& p) const {
  if (shape == Shape::Circle) return p.norm() <= size.x() / 2;
  return std::abs(p.x()) <= size.x() / 2 && std::abs(p.y()) <= size.y() / 2;
}

const Control* Prototype::find(std::string_view id) const {
  for (const Control& c : controls)
    if (c.id == id) return &c;
  return nullptr;
}

const Control* Prototype::firstKnob() const {
  for (const Control& c : controls)
    if (c.kind == Control::Kind::Knob) return &c;
  return nullptr;
}

namespace {

// A detents binding turns a knob's angle into detents: only a knob has one, and an endless
// knob's angle wraps at 360, which the binding must undo (else 345 -> 0 is 23 detents back).
Status checkDetents(const behavior::EventBinding& e, const Control& control) {
  if (e.mode != behavior::EventMode::Detents) return {};
  if (control.kind != Control::Kind::Knob)
    return fail(ErrorCode::InvalidArgument, e.where + ": mode detents needs a knob, and '" + e.event + "' is a button");
  if (control.endless && std::abs(e.wrapDeg - 360.0) > 1e-9)
    return fail(ErrorCode::InvalidArgument, e.where + ".wrap_deg: knob '" + e.event +
                                                "' is endless (no angle_range_deg): its angle wraps, so wrap_deg: 360");
  return {};
}

}  // namespace

Result<Prototype> Prototype::parse(const ParamNode& proto) {
  if (!proto.isMap()) return proto.error("expected a prototype map (name, pose_on_board, body, tags, controls, outputs, behavior)");
  if (auto s = proto.checkKeys({"name", "pose_on_board", "body", "tags", "controls", "outputs", "behavior"}); !s)
    return std::unexpected(s.error());
  Prototype model;
  auto name = proto.getOr<std::string>("name", "prototype");
  if (!name) return std::unexpected(name.error());
  model.name = *name;
  if (const ParamNode* pose = proto.find("pose_on_board")) {
    if (auto s = pose->checkKeys({"position", "rpy_deg"}); !s) return std::unexpected(s.error());
    auto T = config::parsePose(*pose);
    if (!T) return std::unexpected(T.error());
    model.T_board_prototype = *T;
  }
  const ParamNode* body = proto.find("body");
  const ParamNode* controls = proto.find("controls");
  const ParamNode* outputs = proto.find("outputs");
  if (body != nullptr)
    if (auto s = parseBody(*body, model); !s) return std::unexpected(s.error());
  if (controls != nullptr)
    if (auto s = parseControls(*controls, model); !s) return std::unexpected(s.error());
  if (outputs != nullptr)
    if (auto s = parseOutputs(*outputs, model.outputs); !s) return std::unexpected(s.error());
  if (!model.outputs.orientedKnob.empty() && model.find(model.outputs.orientedKnob) == nullptr)
    return proto.atPath({"outputs", "knob_orientation"}).value()->error(
        "names knob '" + model.outputs.orientedKnob + "', which controls.knobs does not declare");
  if (const ParamNode* section = proto.find("behavior")) {
    auto bc = behavior::parseBehaviorConfig(*section);
    if (!bc) return std::unexpected(bc.error());
    // Events are the controls' ids: an event no control can raise is a typo.
    for (const behavior::EventBinding& e : bc->events) {
      const Control* control = model.find(e.event);
      if (control == nullptr)
        return fail(ErrorCode::InvalidArgument, e.where + ": no control '" + e.event + "' in controls (buttons, knobs)");
      if (auto s = checkDetents(e, *control); !s) return std::unexpected(s.error());
    }
    model.behavior = std::move(*bc);
  }
  return model;
}

}  // namespace imp::product
