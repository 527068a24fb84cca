#pragma once
// The lens model on the GPU (lens_model.hpp's projectDistorted): the one GLSL function
// that every shader projecting as the camera does splices in (the compositor's product,
// the IBR proxy and its source look-ups), and the one upload of its uniforms, so the
// model, its clamp and the float conversion cannot drift apart between the programs.
#include "hal/stereo_camera.hpp"
#include "runtime/core/gl_program.hpp"

namespace imp {

// Normalised coordinates xn (x/z, y/z) through OpenCV's k1 k2 p1 p2 k3 and K (fx, fy, cx,
// cy and the skew) to the camera image's pixel (centres at integer coordinates, as OpenCV
// has them); r^2 is clamped to maxR2, beyond which the polynomial folds back. Spliced in
// after a shader's precision and uniform lines, before its main().
inline constexpr const char* kGlslLens = R"(
vec2 lensPixel(vec2 xn, vec4 k, float skew, float k1, float k2, float p1, float p2, float k3, float maxR2) {
  float r2 = min(dot(xn, xn), maxR2);
  float radial = 1.0 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  vec2 d = vec2(xn.x * radial + 2.0 * p1 * xn.x * xn.y + p2 * (r2 + 2.0 * xn.x * xn.x),
                xn.y * radial + p1 * (r2 + 2.0 * xn.y * xn.y) + 2.0 * p2 * xn.x * xn.y);
  return vec2(k.x * d.x + skew * d.y + k.z, k.y * d.y + k.w);
}
)";

// A vertex shader's camera: its uniforms, and cameraClip(), a camera-frame point to the
// clip position of the pixel the camera sees it at (w = z, so that the rasteriser
// interpolates perspective-correctly; depth between uNearFar). Spliced in after
// kGlslLens, which it calls.
inline constexpr const char* kGlslCameraVertex = R"(
uniform vec4 uK;              // fx, fy, cx, cy
uniform float uSkew;
uniform float uDist[5];       // k1 k2 p1 p2 k3
uniform float uMaxR2;         // beyond the image the polynomial folds back: clamp
uniform vec2 uImage;          // width, height of the camera image
uniform float uFlipY;         // 1: image row 0 at framebuffer row 0 (read back); 0: on screen
uniform vec2 uNearFar;
vec4 cameraClip(vec4 c) {
  float z = max(c.z, 1e-5);
  vec2 px = lensPixel(c.xy / z, uK, uSkew, uDist[0], uDist[1], uDist[2], uDist[3], uDist[4], uMaxR2);
  vec2 ndc = (px + 0.5) / uImage * 2.0 - 1.0;
  if (uFlipY < 0.5) ndc.y = -ndc.y;
  float zc = (c.z * (uNearFar.y + uNearFar.x) - 2.0 * uNearFar.y * uNearFar.x) / (uNearFar.y - uNearFar.x);
  return vec4(ndc * c.z, zc, c.z);
}
)";

// lensPixel's arguments for one camera, as floats.
struct LensUniforms {
  float k[4];     // fx, fy, cx, cy
  float skew;
  float dist[5];  // k1 k2 p1 p2 k3
  float maxR2;
};
LensUniforms lensUniforms(const CameraIntrinsics& intr);

// Sets kGlslCameraVertex's uK, uSkew, uDist[5], uMaxR2 and uImage (width, height) of
// `program`, which must be the program in use; uFlipY and uNearFar are the caller's.
void setLensUniforms(const GlProgram& program, const CameraIntrinsics& intr);

}  // namespace imp
