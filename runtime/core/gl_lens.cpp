#include "runtime/core/gl_lens.hpp"

#include "runtime/core/lens_model.hpp"

namespace imp {

LensUniforms lensUniforms(const CameraIntrinsics& intr) {
  LensUniforms u{};
  const double k[4] = {intr.K(0, 0), intr.K(1, 1), intr.K(0, 2), intr.K(1, 2)};
  for (int i = 0; i < 4; ++i) u.k[i] = static_cast<float>(k[i]);
  u.skew = static_cast<float>(intr.K(0, 1));
  for (int i = 0; i < 5; ++i) u.dist[i] = static_cast<float>(intr.distortion[i]);
  u.maxR2 = static_cast<float>(calibration::maxRadiusSquared(intr));
  return u;
}

void setLensUniforms(const GlProgram& program, const CameraIntrinsics& intr) {
  const LensUniforms u = lensUniforms(intr);
  glUniform4fv(program.uniform("uK"), 1, u.k);
  glUniform1f(program.uniform("uSkew"), u.skew);
  glUniform1fv(program.uniform("uDist"), 5, u.dist);
  glUniform1f(program.uniform("uMaxR2"), u.maxR2);
  glUniform2f(program.uniform("uImage"), static_cast<float>(intr.width), static_cast<float>(intr.height));
}

}  // namespace imp
