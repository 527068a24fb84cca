// Reading a physics scene file: the tool, the real objects' counterparts and the
// virtual objects, every key checked as the rest of config is.
#include <algorithm>
#include <array>
#include <filesystem>
#include <string_view>

#include "runtime/core/config_files.hpp"
#include "runtime/core/geometry_params.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/haptics/haptic_frame.hpp"
#include "runtime/haptics/scene.hpp"

namespace imp::haptics {
namespace {

using Keys = std::vector<std::string_view>;

Status checkKeyList(const ParamNode& node, const Keys& allowed) {
  for (const auto& [key, value] : node.members()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    return value.error("unknown key '" + key + "' (expected one of: " + list + ")");
  }
  return {};
}

Result<double> positive(const ParamNode& node, std::string_view key) {
  auto v = node.get<double>(key);
  if (!v) return v;
  if (!(*v > 0)) return node.find(key)->error("must be > 0");
  return v;
}

Result<double> nonNegative(const ParamNode& node, std::string_view key, double fallback) {
  auto v = node.getOr<double>(key, fallback);
  if (!v) return v;
  if (!(*v >= 0)) return node.find(key)->error("must be >= 0");
  return v;
}

Result<Eigen::Vector3f> colour(const ParamNode& node, Eigen::Vector3f fallback) {
  if (!node.has("color_rgb")) return fallback;
  auto rgb = config::parseVector3(node, "color_rgb");
  if (!rgb) return std::unexpected(rgb.error());
  if (!(rgb->minCoeff() >= 0 && rgb->maxCoeff() <= 255))
    return node.find("color_rgb")->error("components must be in 0..255");
  return (*rgb / 255.0).cast<float>();
}

Result<ShapeKind> shapeKind(const ParamNode& node, bool planeAllowed) {
  auto name = node.get<std::string>("shape");
  if (!name) return std::unexpected(name.error());
  static constexpr std::array<ShapeKind, 5> kinds{ShapeKind::Box, ShapeKind::Sphere, ShapeKind::Cylinder,
                                                  ShapeKind::Capsule, ShapeKind::Plane};
  for (ShapeKind k : kinds)
    if (*name == toString(k) && (planeAllowed || k != ShapeKind::Plane)) return k;
  return node.find("shape")->error("unknown shape '" + *name + "' (expected " +
                                   (planeAllowed ? "box, sphere, cylinder, capsule or plane" : "box, sphere, cylinder or capsule") +
                                   ")");
}

Keys shapeKeys(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Box: return {"size"};
    case ShapeKind::Sphere: return {"radius"};
    case ShapeKind::Cylinder:
    case ShapeKind::Capsule: return {"radius", "length"};
    case ShapeKind::Plane: return {"normal", "offset"};
  }
  return {};
}

Status shapeDimensions(const ParamNode& node, Shape& shape) {
  if (shape.kind == ShapeKind::Plane) {
    auto normal = config::parseVector3(node, "normal");
    if (!normal) return std::unexpected(normal.error());
    if (!(normal->norm() > 1e-9)) return node.find("normal")->error("must not be zero");
    auto offset = node.getOr<double>("offset", 0.0);
    if (!offset) return std::unexpected(offset.error());
    shape.normal = normal->normalized();
    shape.offset = *offset;
    return {};
  }
  if (shape.kind == ShapeKind::Box) {
    auto size = config::parseVector3(node, "size");
    if (!size) return std::unexpected(size.error());
    if (!(size->minCoeff() > 0)) return node.find("size")->error("every edge must be > 0");
    shape.size = *size;
    return {};
  }
  auto radius = positive(node, "radius");
  if (!radius) return std::unexpected(radius.error());
  shape.radius = *radius;
  if (shape.kind == ShapeKind::Sphere) return {};
  auto length = positive(node, "length");
  if (!length) return std::unexpected(length.error());
  shape.length = *length;
  return {};
}

// A shape with its pose; `extra` are the keys of what carries it (a body's name, mass...).
Result<Shape> parseShape(const ParamNode& node, bool planeAllowed, Keys extra) {
  if (!node.isMap()) return node.error("expected a map {shape, ...}");
  auto kind = shapeKind(node, planeAllowed);
  if (!kind) return std::unexpected(kind.error());
  Keys allowed = shapeKeys(*kind);
  allowed.insert(allowed.end(), {"shape", "position", "rpy_deg"});
  allowed.insert(allowed.end(), extra.begin(), extra.end());
  if (*kind == ShapeKind::Plane) std::erase(allowed, std::string_view("position")), std::erase(allowed, std::string_view("rpy_deg"));
  if (auto s = checkKeyList(node, allowed); !s) return std::unexpected(s.error());
  Shape shape;
  shape.kind = *kind;
  if (auto s = shapeDimensions(node, shape); !s) return std::unexpected(s.error());
  if (*kind != ShapeKind::Plane) {
    auto pose = node.has("position") ? config::parsePose(node) : Result<Eigen::Isometry3d>(Eigen::Isometry3d::Identity());
    if (!pose) return std::unexpected(pose.error());
    shape.pose = *pose;
  }
  return shape;
}

Result<Material> parseMaterial(const ParamNode& node) {
  Material m;
  auto friction = nonNegative(node, "friction", m.friction);
  if (!friction) return std::unexpected(friction.error());
  auto restitution = nonNegative(node, "restitution", m.restitution);
  if (!restitution) return std::unexpected(restitution.error());
  if (*restitution > 1) return node.find("restitution")->error("must be in 0..1");
  return Material{*friction, *restitution};
}

Result<BodySpec> parseBody(const ParamNode& node, bool dynamic) {
  Keys extra{"name", "friction", "restitution", "color_rgb"};
  if (dynamic) extra.push_back("mass_kg");
  auto shape = parseShape(node, !dynamic, extra);
  if (!shape) return std::unexpected(shape.error());
  BodySpec body;
  body.shape = *shape;
  auto name = node.get<std::string>("name");
  if (!name) return std::unexpected(name.error());
  body.name = *name;
  auto material = parseMaterial(node);
  if (!material) return std::unexpected(material.error());
  body.material = *material;
  auto rgb = colour(node, body.color);
  if (!rgb) return std::unexpected(rgb.error());
  body.color = *rgb;
  if (dynamic) {
    auto mass = positive(node, "mass_kg");
    if (!mass) return std::unexpected(mass.error());
    body.massKg = *mass;
  }
  return body;
}

Status parseBodies(const ParamNode& root, std::string_view key, bool dynamic, std::vector<BodySpec>& out) {
  const ParamNode* list = root.find(key);
  if (list == nullptr || list->isNull()) return {};
  if (!list->isList()) return list->error("expected a list of bodies");
  if (dynamic && list->items().size() > static_cast<std::size_t>(kMaxVirtualObjects))
    return list->error("at most " + std::to_string(kMaxVirtualObjects) + " virtual objects (the haptic frame carries their poses)");
  for (const ParamNode& item : list->items()) {
    auto body = parseBody(item, dynamic);
    if (!body) return std::unexpected(body.error());
    for (const BodySpec& other : out)
      if (other.name == body->name) return item.find("name")->error("'" + body->name + "' is there twice");
    out.push_back(std::move(*body));
  }
  return {};
}


// Both or neither: a centre of mass without its inertia (or the reverse) would leave
// half of the body's mass distribution to a guess.
Status parseMassDistribution(const ParamNode& node, ToolSpec& tool) {
  const bool com = node.has("center_of_mass"), inertia = node.has("inertia_kg_m2");
  if (com != inertia)
    return node.find(com ? "center_of_mass" : "inertia_kg_m2")->error("give both center_of_mass and inertia_kg_m2, or neither");
  if (!com) return {};
  auto c = config::parseVector3(node, "center_of_mass");
  if (!c) return std::unexpected(c.error());
  auto i = config::parseVector3(node, "inertia_kg_m2");
  if (!i) return std::unexpected(i.error());
  if (!(i->minCoeff() > 0)) return node.find("inertia_kg_m2")->error("every moment must be > 0");
  tool.centerOfMass = *c;
  tool.inertiaKgM2 = *i;
  return {};
}

Status parseToolMesh(const ParamNode& node, ToolSpec& tool) {
  const ParamNode* mesh = node.find("mesh");
  if (mesh == nullptr || mesh->isNull()) return {};
  if (!mesh->isMap()) return mesh->error("expected a map {file, position, rpy_deg}");
  if (auto s = mesh->checkKeys({"file", "position", "rpy_deg"}); !s) return s;
  auto file = mesh->get<std::string>("file");
  if (!file) return std::unexpected(file.error());
  tool.meshFile = config::resolveRelative(mesh->file(), *file);
  if (mesh->has("position")) {
    auto pose = config::parsePose(*mesh);
    if (!pose) return std::unexpected(pose.error());
    tool.T_tool_mesh = *pose;
  }
  return {};
}

Status parseTool(const ParamNode& node, ToolSpec& tool) {
  if (!node.isMap()) return node.error("expected a map {name, mass_kg, shapes, ...}");
  if (auto s = node.checkKeys({"name", "mass_kg", "center_of_mass", "inertia_kg_m2", "linear_damping",
                               "angular_damping", "friction", "restitution", "shapes", "mesh", "color_rgb"});
      !s)
    return s;
  auto name = node.getOr<std::string>("name", tool.name);
  if (!name) return std::unexpected(name.error());
  tool.name = *name;
  auto mass = positive(node, "mass_kg");
  if (!mass) return std::unexpected(mass.error());
  tool.massKg = *mass;
  if (auto s = parseMassDistribution(node, tool); !s) return s;
  auto linear = nonNegative(node, "linear_damping", 0), angular = nonNegative(node, "angular_damping", 0);
  if (!linear) return std::unexpected(linear.error());
  if (!angular) return std::unexpected(angular.error());
  if (*linear > 1 || *angular > 1) return node.find(*linear > 1 ? "linear_damping" : "angular_damping")->error("must be in 0..1");
  tool.linearDamping = *linear;
  tool.angularDamping = *angular;
  auto material = parseMaterial(node);
  if (!material) return std::unexpected(material.error());
  tool.material = *material;
  auto rgb = colour(node, tool.color);
  if (!rgb) return std::unexpected(rgb.error());
  tool.color = *rgb;
  auto shapes = node.at("shapes");
  if (!shapes) return std::unexpected(shapes.error());
  if (!(*shapes)->isList() || (*shapes)->items().empty()) return (*shapes)->error("expected a list of at least one shape");
  for (const ParamNode& item : (*shapes)->items()) {
    auto shape = parseShape(item, false, {});
    if (!shape) return std::unexpected(shape.error());
    tool.shapes.push_back(*shape);
  }
  return parseToolMesh(node, tool);
}

}  // namespace

const char* toString(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Box: return "box";
    case ShapeKind::Sphere: return "sphere";
    case ShapeKind::Cylinder: return "cylinder";
    case ShapeKind::Capsule: return "capsule";
    case ShapeKind::Plane: return "plane";
  }
  return "?";
}

Result<Scene> parseScene(const ParamNode& root) {
  if (!root.isMap()) return root.error("expected a scene map {gravity, tool, real, objects}");
  if (auto s = root.checkKeys({"gravity", "tool", "real", "objects"}); !s) return std::unexpected(s.error());
  Scene scene;
  scene.file = root.file();
  if (root.has("gravity")) {
    auto g = config::parseVector3(root, "gravity");
    if (!g) return std::unexpected(g.error());
    scene.gravity = *g;
  }
  auto tool = root.at("tool");
  if (!tool) return std::unexpected(tool.error());
  if (auto s = parseTool(**tool, scene.tool); !s) return std::unexpected(s.error());
  if (auto s = parseBodies(root, "real", false, scene.real); !s) return std::unexpected(s.error());
  if (auto s = parseBodies(root, "objects", true, scene.objects); !s) return std::unexpected(s.error());
  return scene;
}

Result<Scene> loadScene(const std::string& path) {
  auto root = config::loadYaml(path);
  if (!root) return std::unexpected(root.error());
  return parseScene(*root);
}

}  // namespace imp::haptics
