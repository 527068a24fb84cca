#include "runtime/ibr/ibr_renderer.hpp"

#include <algorithm>
#include <cstddef>

#include "runtime/core/gl_lens.hpp"
#include "runtime/core/gl_program.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/ibr/ibr_shaders.hpp"

namespace imp::ibr {
namespace {

void glMatrix(const Eigen::Isometry3d& t, float out[16]) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[c * 4 + r] = static_cast<float>(t.matrix()(r, c));
}

}  // namespace

struct IbrRenderer::Gl {
  GlProgram ibr, live;
  GLuint vao = 0, vbo = 0, emptyVao = 0;
  GLuint sources = 0, liveTexture = 0;
  GLuint fbo = 0, colour = 0, depth = 0;
  std::size_t vboBytes = 0;
  cv::Mat readback;
  ~Gl() {
    glDeleteVertexArrays(1, &vao);
    glDeleteVertexArrays(1, &emptyVao);
    glDeleteBuffers(1, &vbo);
    glDeleteTextures(1, &sources);
    glDeleteTextures(1, &liveTexture);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &colour);
    glDeleteRenderbuffers(1, &depth);
  }
};

IbrRenderer::IbrRenderer(const StereoCalibration& calibration, ProxyMesh proxy, int capacity,
                         const IbrSettings& settings)
    : calibration_(calibration),
      settings_(settings),
      capacity_(capacity),
      geometry_(std::move(proxy), settings.geometry),
      gl_(std::make_unique<Gl>()) {}

IbrRenderer::~IbrRenderer() = default;

Result<std::unique_ptr<IbrRenderer>> IbrRenderer::create(const StereoCalibration& calibration, ProxyMesh proxy,
                                                         int capacity, const IbrSettings& settings) {
  if (calibration.left.width <= 0 || calibration.left.height <= 0 || calibration.right.width != calibration.left.width ||
      calibration.right.height != calibration.left.height)
    return fail(ErrorCode::InvalidArgument, "ibr: both eyes need the same, non-zero image size");
  GLint maxLayers = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
  if (capacity < 1 || capacity > maxLayers)
    return fail(ErrorCode::InvalidArgument, "ibr: room for " + std::to_string(capacity) +
                                                " captured images asked; this GL holds 1.." + std::to_string(maxLayers));
  if (proxy.triangles.empty()) return fail(ErrorCode::InvalidArgument, "ibr: the proxy has no triangles");
  std::unique_ptr<IbrRenderer> r(new IbrRenderer(calibration, std::move(proxy), capacity, settings));
  if (auto s = r->init(); !s) return std::unexpected(s.error());
  return r;
}

Status IbrRenderer::init() {
  auto ibr = GlProgram::build("ibr", shaders::kIbrVertex.c_str(), shaders::kIbrFragment.c_str());
  if (!ibr) return std::unexpected(ibr.error());
  auto live = GlProgram::build("ibr-live", shaders::kLiveVertex, shaders::kLiveFragment);
  if (!live) return std::unexpected(live.error());
  gl_->ibr = std::move(*ibr);
  gl_->live = std::move(*live);
  const int w = calibration_.left.width, h = calibration_.left.height;
  glGenTextures(1, &gl_->sources);
  glBindTexture(GL_TEXTURE_2D_ARRAY, gl_->sources);
  glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_RGB8, w, h, capacity_);
  for (GLenum p : {GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER}) glTexParameteri(GL_TEXTURE_2D_ARRAY, p, GL_LINEAR);
  for (GLenum p : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T}) glTexParameteri(GL_TEXTURE_2D_ARRAY, p, GL_CLAMP_TO_EDGE);
  glGenTextures(1, &gl_->liveTexture);
  glBindTexture(GL_TEXTURE_2D, gl_->liveTexture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGB8, w, h);
  for (GLenum p : {GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER}) glTexParameteri(GL_TEXTURE_2D, p, GL_NEAREST);
  glGenVertexArrays(1, &gl_->emptyVao);
  glGenVertexArrays(1, &gl_->vao);
  glBindVertexArray(gl_->vao);
  glGenBuffers(1, &gl_->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, gl_->vbo);
  const GLsizei stride = sizeof(IbrCorner);
  const std::size_t floats[6] = {offsetof(IbrCorner, position), offsetof(IbrCorner, weight), offsetof(IbrCorner, alpha),
                                 offsetof(IbrCorner, inSource), offsetof(IbrCorner, inSource) + 3 * sizeof(float),
                                 offsetof(IbrCorner, inSource) + 6 * sizeof(float)};
  const GLint sizes[6] = {3, 3, 1, 3, 3, 3};
  for (GLuint a = 0; a < 6; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(floats[a]));
  }
  glEnableVertexAttribArray(6);
  glVertexAttribIPointer(6, 3, GL_INT, stride, reinterpret_cast<const void*>(offsetof(IbrCorner, source)));
  glBindVertexArray(0);
  setSourceUniforms();
  return glCheck("ibr: setting up");
}

void IbrRenderer::setSourceUniforms() {
  glUseProgram(gl_->ibr.id());
  glUniform1i(gl_->ibr.uniform("uSources"), 0);
  float k[8], skew[2], dist[10], maxR2[2];
  for (int e = 0; e < 2; ++e) {
    const LensUniforms u = lensUniforms(e == 0 ? calibration_.left : calibration_.right);
    std::copy(u.k, u.k + 4, k + e * 4);
    skew[e] = u.skew;
    std::copy(u.dist, u.dist + 5, dist + e * 5);
    maxR2[e] = u.maxR2;
  }
  glUniform4fv(gl_->ibr.uniform("uSrcK"), 2, k);
  glUniform1fv(gl_->ibr.uniform("uSrcSkew"), 2, skew);
  glUniform1fv(gl_->ibr.uniform("uSrcDist"), 10, dist);
  glUniform1fv(gl_->ibr.uniform("uSrcMaxR2"), 2, maxR2);
  glUniform2f(gl_->ibr.uniform("uSrcImage"), static_cast<float>(calibration_.left.width),
              static_cast<float>(calibration_.left.height));
  glUniform2f(gl_->ibr.uniform("uNearFar"), static_cast<float>(settings_.geometry.nearM),
              static_cast<float>(settings_.farM));
  glUseProgram(gl_->live.id());
  glUniform1i(gl_->live.uniform("uLive"), 1);
  glUseProgram(0);
}

Status IbrRenderer::addDataset(const SceneDataset& ds) {
  for (std::size_t i = 0; i < ds.views.size(); ++i) {
    auto image = ds.image(i);
    if (!image) return std::unexpected(image.error());
    if (auto s = addSource(toView(*image, PixelFormat::Bgr8), ds.views[i].eye, ds.views[i].T_cam_board); !s) return s;
  }
  return {};
}

Status IbrRenderer::addSource(const ImageView& bgr, int eye, const Eigen::Isometry3d& T_cam_board) {
  const int w = calibration_.left.width, h = calibration_.left.height;
  if (static_cast<int>(sources_.size()) >= capacity_)
    return fail(ErrorCode::InvalidState, "ibr: all " + std::to_string(capacity_) + " image slots are taken");
  if (bgr.format != PixelFormat::Bgr8 || bgr.width != w || bgr.height != h || bgr.data == nullptr)
    return fail(ErrorCode::InvalidArgument, "ibr: a captured image must be BGR " + std::to_string(w) + "x" +
                                                std::to_string(h));
  if (eye != 0 && eye != 1) return fail(ErrorCode::InvalidArgument, "ibr: eye must be 0 (left) or 1 (right)");
  glBindTexture(GL_TEXTURE_2D_ARRAY, gl_->sources);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(bgr.stride / 3));
  glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, static_cast<GLint>(sources_.size()), w, h, 1, GL_RGB,
                  GL_UNSIGNED_BYTE, bgr.data);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  sources_.push_back({T_cam_board, eye == 0 ? &calibration_.left : &calibration_.right, eye});
  return glCheck("ibr: uploading captured image " + std::to_string(sources_.size()));
}

void IbrRenderer::setViewUniforms(const CameraIntrinsics& intr, const Eigen::Isometry3d& T_cam_board, bool flipY) {
  float m[16];
  glMatrix(T_cam_board, m);
  glUniformMatrix4fv(gl_->ibr.uniform("uCamFromBoard"), 1, GL_FALSE, m);
  setLensUniforms(gl_->ibr, intr);
  glUniform1f(gl_->ibr.uniform("uFlipY"), flipY ? 1.0f : 0.0f);
}

Status IbrRenderer::drawLive(const ImageView& live, int x, int y, bool flipY) {
  const int w = calibration_.left.width, h = calibration_.left.height;
  if (live.format != PixelFormat::Bgr8 || live.width != w || live.height != h)
    return fail(ErrorCode::InvalidArgument, "ibr: the live image must be BGR " + std::to_string(w) + "x" +
                                                std::to_string(h));
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, gl_->liveTexture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(live.stride / 3));
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, live.data);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glUseProgram(gl_->live.id());
  glUniform4i(gl_->live.uniform("uViewport"), x, y, w, h);
  glUniform1i(gl_->live.uniform("uFlipY"), flipY ? 1 : 0);
  glDisable(GL_BLEND);
  glBindVertexArray(gl_->emptyVao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  return {};
}

Result<IbrStats> IbrRenderer::draw(const IbrView& view, int x, int y, bool flipY) {
  const CameraIntrinsics& intr = view.eye == 0 ? calibration_.left : calibration_.right;
  if (view.removalMask.data != nullptr &&
      (view.removalMask.format != PixelFormat::Gray8 || view.removalMask.width != intr.width ||
       view.removalMask.height != intr.height))
    return fail(ErrorCode::InvalidArgument, "ibr: the removal mask must be Gray8 at the view's size");
  IbrStats stats;
  geometry_.build(intr, view.T_cam_board, view.removalMask, sources_, stats);
  glViewport(x, y, intr.width, intr.height);
  if (view.live.data != nullptr)
    if (auto s = drawLive(view.live, x, y, flipY); !s) return std::unexpected(s.error());
  const std::vector<IbrCorner>& corners = geometry_.corners();
  if (!corners.empty()) {
    glBindBuffer(GL_ARRAY_BUFFER, gl_->vbo);
    const std::size_t bytes = corners.size() * sizeof(IbrCorner);
    if (bytes > gl_->vboBytes) {  // grows to the largest view, then is reused
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), nullptr, GL_STREAM_DRAW);
      gl_->vboBytes = bytes;
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), corners.data());
    glUseProgram(gl_->ibr.id());
    setViewUniforms(intr, view.T_cam_board, flipY);
    glUniform1i(gl_->ibr.uniform("uMode"), view.output == IbrOutput::BlendField ? 1 : 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D_ARRAY, gl_->sources);
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, y, intr.width, intr.height);
    glClearDepthf(1.0f);
    glClear(GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(gl_->vao);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(corners.size()));
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
  }
  glBindVertexArray(0);
  if (auto s = glCheck("ibr: drawing"); !s) return std::unexpected(s.error());
  return stats;
}

Result<cv::Mat> IbrRenderer::render(const IbrView& view, IbrStats* stats) {
  const int w = calibration_.left.width, h = calibration_.left.height;
  if (gl_->fbo == 0) {
    glGenTextures(1, &gl_->colour);
    glBindTexture(GL_TEXTURE_2D, gl_->colour);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, w, h);
    glGenRenderbuffers(1, &gl_->depth);
    glBindRenderbuffer(GL_RENDERBUFFER, gl_->depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glGenFramebuffers(1, &gl_->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, gl_->colour, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return fail(ErrorCode::Unsupported, "ibr: the offscreen framebuffer (RGBA8 + depth 24) is not complete");
    gl_->readback.create(h, w, CV_8UC4);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  auto drawn = draw(view, 0, 0, true);
  if (!drawn) return std::unexpected(drawn.error());
  if (stats != nullptr) *stats = *drawn;
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, gl_->readback.data);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (auto s = glCheck("ibr: reading back"); !s) return std::unexpected(s.error());
  return gl_->readback.clone();
}

}  // namespace imp::ibr
