#pragma once
// The built-in parametric model of a test product, from its prototype file alone, so
// the default demo needs no asset: the body box, raised buttons, the knob with its
// pointer, the LCD with its patches and the LEDs. A glTF model may replace the body;
// the interactive parts are always drawn from the prototype file, where the ray
// caster and the model's state find them.
#include <array>

#include "runtime/core/product/prototype.hpp"
#include "runtime/render/output_state.hpp"
#include "runtime/render/mesh.hpp"

namespace imp::render {

// Heights above the panel (z = 0), metres: what stands proud of the panel.
constexpr double kButtonHeight = 0.0025;
constexpr double kKnobHeight = 0.016;
constexpr double kLcdLift = 0.0004;  // LCD and LEDs lie just above the panel, not in it

// Corners of an LCD patch in the prototype frame - top left, top right, bottom right,
// bottom left as the participant reads it - where the mesh puts them.
std::array<Eigen::Vector3d, 4> lcdPatchCorners(const product::Outputs& outputs, const LcdPatch& patch);

// `body`: replaces the box when not null (a glTF model, already in the prototype frame).
Mesh buildProductMesh(const product::Prototype& model, const Mesh* body = nullptr);

}  // namespace imp::render
