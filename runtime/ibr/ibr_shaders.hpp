#pragma once
// GLSL ES 3.00 sources of the image-based background (dissertation §3.2.5).
#include <string>

#include "runtime/core/gl_lens.hpp"

namespace imp::ibr::shaders {

// A proxy triangle corner, projected as the camera does (pinhole plus OpenCV's lens model
// per vertex, into the image's pixel grid, as the compositor projects the product); its
// weight vector, alpha and its place in the triangle's three source cameras go through
// unchanged - the rasteriser's perspective-correct interpolation of the homogeneous
// source coordinates is the per-pixel homography of §3.2.5.
inline const std::string kIbrVertex = std::string(R"(#version 300 es
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aWeight;
layout(location = 2) in float aAlpha;
layout(location = 3) in vec3 aIn0;
layout(location = 4) in vec3 aIn1;
layout(location = 5) in vec3 aIn2;
layout(location = 6) in ivec3 aSource;
uniform mat4 uCamFromBoard;
out vec3 vWeight;
out float vAlpha;
out vec3 vIn0;
out vec3 vIn1;
out vec3 vIn2;
flat out ivec3 vSource;
)") + kGlslLens + kGlslCameraVertex + R"(
void main() {
  vec4 c = uCamFromBoard * vec4(aPos, 1.0);
  gl_Position = cameraClip(c);
  vWeight = aWeight;
  vAlpha = aAlpha;
  vIn0 = aIn0;
  vIn1 = aIn1;
  vIn2 = aIn2;
  vSource = aSource;
}
)";

// The §3.2.5 pixel shader: C1 * Alpha.x + C2 * Alpha.y + C3 * Alpha.z with C_i the
// triangle's three source images sampled at the pixel's place in each (through that
// source's lens), or, for the blend field, each source's palette colour instead.
inline const std::string kIbrFragment = std::string(R"(#version 300 es
precision highp float;
precision highp int;
precision mediump sampler2DArray;
in vec3 vWeight;
in float vAlpha;
in vec3 vIn0;
in vec3 vIn1;
in vec3 vIn2;
flat in ivec3 vSource;
uniform sampler2DArray uSources;  // RGB8 layers holding BGR bytes
uniform vec4 uSrcK[2];            // per eye: fx, fy, cx, cy
uniform float uSrcSkew[2];
uniform float uSrcDist[10];       // per eye: k1 k2 p1 p2 k3
uniform float uSrcMaxR2[2];
uniform vec2 uSrcImage;
uniform int uMode;                // 0 the background, 1 the blend field
out vec4 fragColor;
)") + kGlslLens + R"(
vec2 texcoord(vec3 p, int eye) {
  int o = eye * 5;
  vec2 px = lensPixel(p.xy / max(p.z, 1e-6), uSrcK[eye], uSrcSkew[eye], uSrcDist[o], uSrcDist[o + 1], uSrcDist[o + 2],
                      uSrcDist[o + 3], uSrcDist[o + 4], uSrcMaxR2[eye]);
  return (px + 0.5) / uSrcImage;
}
vec3 source(vec3 p, int code) {
  return texture(uSources, vec3(texcoord(p, code & 1), float(code >> 1))).bgr;
}
vec3 palette(int code) {  // blend_field.cpp sourceColour(): HSV (golden-angle hue, 0.85, 0.95)
  float h = mod(float(code >> 1) * 0.618034, 1.0) * 6.0;
  vec3 k = mod(vec3(5.0, 3.0, 1.0) + h, 6.0);
  return 0.95 - 0.95 * 0.85 * clamp(min(k, 4.0 - k), 0.0, 1.0);
}
void main() {
  vec3 c;
  if (uMode == 1)
    c = vWeight.x * palette(vSource.x) + vWeight.y * palette(vSource.y) + vWeight.z * palette(vSource.z);
  else
    c = vWeight.x * source(vIn0, vSource.x) + vWeight.y * source(vIn1, vSource.y) + vWeight.z * source(vIn2, vSource.z);
  fragColor = vec4(c, vAlpha);
}
)";

// The live image under the IBR, one camera pixel per framebuffer pixel.
inline constexpr const char* kLiveVertex = R"(#version 300 es
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

inline constexpr const char* kLiveFragment = R"(#version 300 es
precision mediump float;
uniform mediump sampler2D uLive;  // RGB8 holding BGR bytes
uniform ivec4 uViewport;
uniform int uFlipY;
out vec4 fragColor;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) - uViewport.xy;
  if (uFlipY == 0) p.y = uViewport.w - 1 - p.y;
  fragColor = vec4(texelFetch(uLive, p, 0).bgr, 1.0);
}
)";

}  // namespace imp::ibr::shaders
