#pragma once
// GLSL ES 3.00 sources of the compositor's two programs.
#include <string>

#include "runtime/core/gl_lens.hpp"

namespace imp::render::shaders {

// The product, projected exactly as the camera does: pinhole plus OpenCV's 5-coefficient
// lens model per vertex (meshes are subdivided so edges bend), into the camera image's
// pixel grid (pixel centres at integer coordinates, as OpenCV has them).
inline const std::string kProductVertex = std::string(R"(#version 300 es
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec3 aColor;
layout(location = 4) in vec2 aKindPart;
uniform mat4 uCamFromProto;   // T_cam_prototype
uniform vec3 uKnobCenter;
uniform vec3 uKnobAxis;
uniform float uKnobAngle;
out vec3 vNormal;
out vec2 vUv;
out vec3 vColor;
flat out int vKind;
flat out int vPart;
)") + kGlslLens + kGlslCameraVertex + R"(
vec3 rotateAbout(vec3 v, vec3 k, float a) {
  return v * cos(a) + cross(k, v) * sin(a) + k * dot(k, v) * (1.0 - cos(a));
}
void main() {
  vec3 p = aPos;
  vec3 n = aNormal;
  vKind = int(aKindPart.x + 0.5);
  vPart = int(aKindPart.y + 0.5);
  if (vKind == 4) {
    p = uKnobCenter + rotateAbout(p - uKnobCenter, uKnobAxis, uKnobAngle);
    n = rotateAbout(n, uKnobAxis, uKnobAngle);
  }
  vec4 c = uCamFromProto * vec4(p, 1.0);
  vNormal = mat3(uCamFromProto) * n;
  gl_Position = cameraClip(c);
  vUv = aUv;
  vColor = aColor;
}
)";

inline constexpr const char* kProductFragment = R"(#version 300 es
precision highp float;
precision highp int;
in vec3 vNormal;
in vec2 vUv;
in vec3 vColor;
flat in int vKind;
flat in int vPart;
uniform sampler2D uAtlas;      // LCD cells side by side, coverage in .r
uniform float uAtlasCells;
uniform int uLcdCells[16];
uniform int uLedLit[16];
uniform int uHovered;          // control index, -1 = none
uniform vec3 uLcdBackground;
uniform vec3 uLcdInk;
uniform vec3 uLedOn;
uniform vec3 uLedOff;
uniform vec3 uHighlight;
out vec4 fragColor;
void main() {
  // Lit from the camera: faces turned to the viewer are brightest.
  float shade = 0.45 + 0.55 * abs(normalize(vNormal).z);
  vec3 colour = vColor * shade;
  if (vKind == 2) {
    float u = (float(uLcdCells[vPart]) + clamp(vUv.x, 0.02, 0.98)) / uAtlasCells;
    float ink = texture(uAtlas, vec2(u, vUv.y)).r;
    colour = mix(uLcdBackground, uLcdInk, ink);
  } else if (vKind == 3) {
    colour = uLedLit[vPart] != 0 ? uLedOn : uLedOff;
  } else if ((vKind == 1 || vKind == 4) && vPart == uHovered) {
    colour = mix(colour, uHighlight, 0.75);
  }
  fragColor = vec4(colour, 1.0);
}
)";

// One full-viewport pass over the camera image, after the product: the camera's pixel
// goes behind the product (depth 1, kept only where no product was drawn) or, where the
// hand mask is set, in front of it (depth 0: the hand occludes the product, §4.2.4).
// texelFetch: one camera pixel per framebuffer pixel, no filtering to pay for.
inline constexpr const char* kImageVertex = R"(#version 300 es
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

inline constexpr const char* kImageFragment = R"(#version 300 es
precision mediump float;
uniform mediump sampler2D uCamera;   // RGB8 holding BGR bytes
uniform mediump sampler2D uMask;     // R8, 1 = hand
uniform ivec4 uViewport;             // x, y, width, height in framebuffer pixels
uniform int uFlipY;
uniform int uUseMask;
uniform int uOnlyMask;               // 1: the hand only (VHMR: the background is the IBR's)
uniform ivec2 uShift;                // image pixels the hand moves by (6.6.2); 0 without VHMR
out vec4 fragColor;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) - uViewport.xy;
  if (uFlipY == 0) p.y = uViewport.w - 1 - p.y;
  bool hand = uUseMask != 0 && texelFetch(uMask, p, 0).r > 0.5;
  if (uOnlyMask != 0 && !hand) discard;
  // The mask is already the moved hand; its pixels come from where the camera saw them.
  ivec2 q = hand ? clamp(p - uShift, ivec2(0), uViewport.zw - 1) : p;
  gl_FragDepth = hand ? 0.0 : 1.0;
  fragColor = vec4(texelFetch(uCamera, q, 0).bgr, 1.0);
}
)";

}  // namespace imp::render::shaders
