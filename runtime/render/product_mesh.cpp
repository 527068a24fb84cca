#include "runtime/render/product_mesh.hpp"

#include "runtime/render/output_state.hpp"

namespace imp::render {
namespace {

using product::Control;

const Eigen::Vector3f kButtonColour(0.24f, 0.24f, 0.27f);
const Eigen::Vector3f kKnobColour(0.16f, 0.16f, 0.18f);
const Eigen::Vector3f kPointerColour(0.95f, 0.95f, 0.95f);
const Eigen::Vector3f kLcdFrameColour(0.10f, 0.11f, 0.10f);
constexpr int kLcdGlassPart = 15;  // the last LCD cell uniform, always blank

void addControl(MeshBuilder& b, const product::Control& c, int index) {
  if (c.kind == product::Control::Kind::Knob) {
    const double radius = c.size.x() > 0 ? c.size.x() / 2 : 0.02;
    b.cylinder(c.center, c.normal, radius, kKnobHeight, {PartKind::Knob, index, kKnobColour});
    // The pointer shows the knob's angle: it lies along u at angle 0.
    const Eigen::Vector3d top = c.center + c.normal * (kKnobHeight + 0.0003);
    b.rect(top + c.u * radius * 0.45, c.u, c.v, {radius * 0.8, radius * 0.18}, {PartKind::Knob, index, kPointerColour});
    return;
  }
  const PartTag tag{PartKind::Control, index, kButtonColour};
  if (c.shape == product::Control::Shape::Circle) {
    b.cylinder(c.center, c.normal, c.size.x() / 2, kButtonHeight, tag);
  } else {
    b.box(c.center + c.normal * kButtonHeight, c.u, c.v, {c.size.x(), c.size.y(), kButtonHeight}, tag);
  }
}

void addLcd(MeshBuilder& b, const product::Outputs& outputs) {
  const product::OutputPatch& lcd = outputs.lcd;
  const Eigen::Vector3d u = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY(), n = Eigen::Vector3d::UnitZ();
  b.rect(lcd.center + n * kLcdLift, u, v, lcd.size * 1.08, {PartKind::Plain, 0, kLcdFrameColour});
  // The glass between the patches: the blank cell, so it has the LCD's own colour.
  b.rect(lcd.center + n * (1.5 * kLcdLift), u, v, lcd.size, {PartKind::LcdPatch, kLcdGlassPart, Eigen::Vector3f::Ones()});
  const std::vector<LcdPatch> patches = lcdLayout(outputs);
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const std::array<Eigen::Vector3d, 4> c = lcdPatchCorners(outputs, patches[p]);
    b.rect((c[0] + c[2]) / 2, u, v, {(c[1] - c[0]).norm(), (c[0] - c[3]).norm()},
           {PartKind::LcdPatch, static_cast<int>(p), Eigen::Vector3f::Ones()});
  }
}

}  // namespace

std::array<Eigen::Vector3d, 4> lcdPatchCorners(const product::Outputs& outputs, const LcdPatch& patch) {
  const product::OutputPatch& lcd = outputs.lcd;
  // Patch rectangle (x right, y down in the LCD) on the panel (y away from the participant).
  auto at = [&](double x, double y) {
    return Eigen::Vector3d(lcd.center.x() + (x - 0.5) * lcd.size.x(), lcd.center.y() - (y - 0.5) * lcd.size.y(),
                           lcd.center.z() + 2 * kLcdLift);
  };
  return {at(patch.x0, patch.y0), at(patch.x1, patch.y0), at(patch.x1, patch.y1), at(patch.x0, patch.y1)};
}

Mesh buildProductMesh(const product::Prototype& model, const Mesh* body) {
  Mesh mesh;
  MeshBuilder b(mesh);
  if (body != nullptr) {
    mesh.append(*body);
  } else if (model.bodySize.minCoeff() > 0) {
    const Eigen::Vector3f colour = (model.bodyColorRgb / 255.0).cast<float>();
    b.box(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), model.bodySize,
          {PartKind::Plain, 0, colour}, 12);
  }
  for (std::size_t i = 0; i < model.controls.size(); ++i) addControl(b, model.controls[i], static_cast<int>(i));
  if (model.outputs.hasLcd) addLcd(b, model.outputs);
  for (std::size_t l = 0; l < model.outputs.leds.size(); ++l) {
    const product::OutputPatch& led = model.outputs.leds[l];
    b.disc(led.center + Eigen::Vector3d::UnitZ() * (2 * kLcdLift), Eigen::Vector3d::UnitZ(), led.size.x() / 2,
           {PartKind::Led, static_cast<int>(l), Eigen::Vector3f::Ones()});
  }
  return mesh;
}

}  // namespace imp::render
