#include "runtime/render/compositor.hpp"

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "runtime/core/gl_lens.hpp"
#include "runtime/core/gl_program.hpp"
#include "runtime/render/body_buffers.hpp"
#include "runtime/render/gltf_mesh.hpp"
#include "runtime/render/lcd_atlas.hpp"
#include "runtime/render/mesh_buffers.hpp"
#include "runtime/render/product_mesh.hpp"
#include "runtime/render/shaders.hpp"

namespace imp::render {
namespace {

glm::mat4 toGlm(const Eigen::Isometry3d& t) {
  glm::mat4 m(1.0f);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(t.matrix()(r, c));
  return m;
}

}  // namespace

struct Compositor::Gl {
  GlProgram product, image;
  GLuint vao = 0, vbo = 0, ibo = 0, emptyVao = 0;
  GLuint atlas = 0, camera[2] = {0, 0}, mask[2] = {0, 0};
  GLuint fbo = 0, colour = 0, depth = 0;
  ~Gl() {
    glDeleteVertexArrays(1, &vao);
    glDeleteVertexArrays(1, &emptyVao);
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &ibo);
    glDeleteTextures(1, &atlas);
    glDeleteTextures(2, camera);
    glDeleteTextures(2, mask);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &colour);
    glDeleteRenderbuffers(1, &depth);
  }
};

Compositor::Compositor(GpuSurface& surface, bool onScreen, const StereoCalibration& calibration,
                       const CompositorSettings& settings)
    : surface_(surface), onScreen_(onScreen), calibration_(calibration), settings_(settings), gl_(std::make_unique<Gl>()) {}

Compositor::~Compositor() = default;

Result<std::unique_ptr<Compositor>> Compositor::create(GpuSurface& surface, bool onScreen,
                                                       const StereoCalibration& calibration,
                                                       const product::Prototype& model,
                                                       const CompositorSettings& settings) {
  if (calibration.left.width <= 0 || calibration.left.height <= 0 || calibration.right.width != calibration.left.width ||
      calibration.right.height != calibration.left.height)
    return fail(ErrorCode::InvalidArgument, "compositor: both eyes need the same, non-zero image size");
  if (lcdLayout(model.outputs).size() > 15) return fail(ErrorCode::InvalidArgument, "compositor: at most 15 LCD patches are drawn");
  if (model.outputs.leds.size() > 16) return fail(ErrorCode::InvalidArgument, "compositor: at most 16 LEDs are drawn");
  if (auto s = surface.makeCurrent(); !s) return std::unexpected(s.error());
  std::unique_ptr<Compositor> c(new Compositor(surface, onScreen, calibration, settings));
  if (auto s = c->init(model); !s) return std::unexpected(s.error());
  return c;
}

namespace {

void makeTexture(GLuint& id, GLenum internal, int w, int h, GLint filter) {
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal, w, h);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

}  // namespace

Status Compositor::init(const product::Prototype& model) {
  auto product = GlProgram::build("product", shaders::kProductVertex.c_str(), shaders::kProductFragment);
  if (!product) return std::unexpected(product.error());
  auto image = GlProgram::build("image", shaders::kImageVertex, shaders::kImageFragment);
  if (!image) return std::unexpected(image.error());
  gl_->product = std::move(*product);
  gl_->image = std::move(*image);
  if (auto s = uploadMesh(model); !s) return s;
  createTextures();
  if (!onScreen_)
    if (auto s = createOffscreen(); !s) return s;
  setUniforms();
  return glCheck("compositor: setting up");
}

// The product's mesh (the parametric box, or the glTF body with the panel) into one
// vertex and index buffer; the oriented knob's place for the shader.
Status Compositor::uploadMesh(const product::Prototype& model) {
  Mesh body;
  if (!settings_.modelFile.empty()) {
    auto loaded = loadGltfMesh(settings_.modelFile);
    if (!loaded) return std::unexpected(loaded.error());
    body.append(*loaded, settings_.T_prototype_model);
  }
  const Mesh mesh = buildProductMesh(model, settings_.modelFile.empty() ? nullptr : &body);
  indexCount_ = mesh.indices.size();
  if (const product::Control* knob = model.find(model.outputs.orientedKnob)) {
    knobIndex_ = static_cast<int>(knob - model.controls.data());
    knobCenter_ = knob->center;
    knobAxis_ = knob->normal.normalized();
  }
  glGenVertexArrays(1, &gl_->emptyVao);
  uploadMeshBuffers(mesh, gl_->vao, gl_->vbo, gl_->ibo);
  return {};
}

// The LCD atlas, and per eye the camera image and the hand mask, allocated once.
void Compositor::createTextures() {
  const LcdAtlas atlas;
  makeTexture(gl_->atlas, GL_R8, atlas.width(), atlas.height(), GL_LINEAR);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, atlas.width(), atlas.height(), GL_RED, GL_UNSIGNED_BYTE, atlas.coverage().data());
  const int w = calibration_.left.width, h = calibration_.left.height;
  for (int e = 0; e < 2; ++e) {
    // Nearest: the background is the camera's pixels, one to one.
    makeTexture(gl_->camera[e], GL_RGB8, w, h, GL_NEAREST);
    makeTexture(gl_->mask[e], GL_R8, w, h, GL_NEAREST);
  }
}

// Drawn offscreen (file and null displays): both eyes side by side, read back per frame.
Status Compositor::createOffscreen() {
  const int w = calibration_.left.width, h = calibration_.left.height;
  makeTexture(gl_->colour, GL_RGBA8, 2 * w, h, GL_NEAREST);
  glGenRenderbuffers(1, &gl_->depth);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, 2 * w, h);
  glGenFramebuffers(1, &gl_->fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, gl_->colour, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    return fail(ErrorCode::Unsupported, "compositor: the offscreen framebuffer (RGBA8 + depth 24) is not complete");
  readback_.resize(static_cast<std::size_t>(2 * w) * h * 4);
  return {};
}

void Compositor::setUniforms() {
  glUseProgram(gl_->product.id());
  glUniform1i(gl_->product.uniform("uAtlas"), 0);
  glUniform1f(gl_->product.uniform("uAtlasCells"), static_cast<float>(LcdAtlas::kCellCount));
  glUniform3f(gl_->product.uniform("uLcdBackground"), 0.55f, 0.66f, 0.55f);
  glUniform3f(gl_->product.uniform("uLcdInk"), 0.06f, 0.08f, 0.06f);
  glUniform3f(gl_->product.uniform("uLedOn"), 1.0f, 0.55f, 0.05f);
  glUniform3f(gl_->product.uniform("uLedOff"), 0.22f, 0.12f, 0.08f);
  glUniform3f(gl_->product.uniform("uHighlight"), 1.0f, 0.85f, 0.15f);
  glUniform2f(gl_->product.uniform("uNearFar"), static_cast<float>(settings_.nearM), static_cast<float>(settings_.farM));
  glUniform3f(gl_->product.uniform("uKnobCenter"), static_cast<float>(knobCenter_.x()), static_cast<float>(knobCenter_.y()),
              static_cast<float>(knobCenter_.z()));
  glUniform3f(gl_->product.uniform("uKnobAxis"), static_cast<float>(knobAxis_.x()), static_cast<float>(knobAxis_.y()),
              static_cast<float>(knobAxis_.z()));
  glUseProgram(gl_->image.id());
  glUniform1i(gl_->image.uniform("uCamera"), 1);
  glUniform1i(gl_->image.uniform("uMask"), 2);
  glUseProgram(0);
}

Status Compositor::upload(int eye, const EyeScene& scene) {
  const int w = calibration_.left.width, h = calibration_.left.height;
  if (scene.camera.empty()) return {};  // that eye's camera is gone: drawEye() blacks it out
  if (scene.camera.format != PixelFormat::Bgr8 || scene.camera.width != w || scene.camera.height != h)
    return fail(ErrorCode::InvalidArgument, "compositor: the " + std::string(eye == 0 ? "left" : "right") +
                                                " camera image must be BGR " + std::to_string(w) + "x" + std::to_string(h));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glBindTexture(GL_TEXTURE_2D, gl_->camera[eye]);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(scene.camera.stride / 3));
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, scene.camera.data);
  // With VHMR the hand drawn in front is the corrected one, moved by S and cut by the tool.
  const bool vhmr = vhmrOn(eye, scene, w, h);
  const ImageView& hand = vhmr ? scene.vhmr->handFront : scene.handMask;
  hasMask_[eye] = settings_.handInFront && !hand.empty();
  if (hasMask_[eye]) {
    if (hand.format != PixelFormat::Gray8 || hand.width != w || hand.height != h)
      return fail(ErrorCode::InvalidArgument, "compositor: the hand mask must be Gray8 at the camera's size");
    glBindTexture(GL_TEXTURE_2D, gl_->mask[eye]);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(hand.stride));
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, hand.data);
  }
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  return {};
}

// The haptic scene's bodies (the virtual tool, the virtual objects): plain shaded
// meshes with the product's projection (setLens), in the depth test with it and the hand.
void Compositor::drawBodies(const EyeScene& s) {
  if (s.bodies.empty() || !bodies_) return;
  glUseProgram(gl_->product.id());
  glUniform1i(gl_->product.uniform("uHovered"), -1);
  for (const BodyPose& b : s.bodies) {
    glUniformMatrix4fv(gl_->product.uniform("uCamFromProto"), 1, GL_FALSE, glm::value_ptr(toGlm(b.T_cam_body)));
    bodies_->draw(static_cast<std::size_t>(b.body));
  }
}

Status Compositor::setBodies(const std::vector<Mesh>& meshes) {
  if (auto s = surface_.makeCurrent(); !s) return s;
  auto buffers = std::make_unique<BodyBuffers>();
  if (auto s = buffers->upload(meshes); !s) return s;
  bodies_ = std::move(buffers);
  return {};
}

Status Compositor::enableVhmr(ibr::IbrRenderer& ibr, const vhmr::ToolModel& tool) {
  if (auto s = surface_.makeCurrent(); !s) return s;
  auto pass = VhmrPass::create(ibr, tool);
  if (!pass) return std::unexpected(pass.error());
  vhmr_ = std::move(*pass);
  return {};
}

// The eye gets the visuo-haptic passes when they are enabled, its scene asks for them
// with a repaint mask, and its viewport is the camera's size (one pixel per pixel).
bool Compositor::vhmrOn(int eye, const EyeScene& s, int w, int h) const {
  (void)eye;
  return vhmr_ != nullptr && s.vhmr != nullptr && !s.camera.empty() && !s.vhmr->repaint.empty() &&
         w == calibration_.left.width && h == calibration_.left.height;
}

void Compositor::setLens(const CameraIntrinsics& intr) {
  const float flip = onScreen_ ? 0.0f : 1.0f;
  glUseProgram(gl_->product.id());
  setLensUniforms(gl_->product, intr);
  glUniform1f(gl_->product.uniform("uFlipY"), flip);
}

void Compositor::drawProduct(int eye, const SceneState& scene) {
  const EyeScene& s = scene.eyes[eye];
  glUseProgram(gl_->product.id());
  glUniformMatrix4fv(gl_->product.uniform("uCamFromProto"), 1, GL_FALSE, glm::value_ptr(toGlm(s.T_cam_prototype)));
  glUniform1i(gl_->product.uniform("uHovered"), settings_.highlightHovered ? scene.hoveredControl : -1);
  GLint cells[16], leds[16] = {};
  std::fill(std::begin(cells), std::end(cells), LcdAtlas::kBlank);  // cell 15 is the LCD's glass
  float knob = 0;
  if (scene.outputs != nullptr) {
    for (std::size_t i = 0; i < scene.outputs->lcdCells.size() && i < 15; ++i) cells[i] = scene.outputs->lcdCells[i];
    for (std::size_t i = 0; i < scene.outputs->ledsLit.size() && i < 16; ++i) leds[i] = scene.outputs->ledsLit[i];
    knob = static_cast<float>(scene.outputs->knobAngleRad);
  }
  glUniform1iv(gl_->product.uniform("uLcdCells"), 16, cells);
  glUniform1iv(gl_->product.uniform("uLedLit"), 16, leds);
  glUniform1f(gl_->product.uniform("uKnobAngle"), knob);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, gl_->atlas);
  glDepthFunc(GL_LESS);
  glBindVertexArray(gl_->vao);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indexCount_), GL_UNSIGNED_INT, nullptr);
}

// Plain: product, then the camera behind it and in front where the hand is (4.2.4).
// VHMR (6.6.4): the live image with the IBR over B, the product and the virtual tool, then
// only the corrected hand, in front, its pixels fetched from where the camera saw them.
void Compositor::drawEye(int eye, const SceneState& scene, int x, int y, int w, int h) {
  glViewport(x, y, w, h);
  const EyeScene& s = scene.eyes[eye];
  ibrStats_[eye] = {};
  if (s.camera.empty()) {  // black rather than the other eye's image: a wrong view would mislead more
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, y, w, h);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    return;
  }
  const bool vhmr = vhmrOn(eye, s, w, h);
  if (vhmr) {
    auto stats = vhmr_->background(eye, *s.vhmr, s.camera, x, y, !onScreen_);
    if (!stats) drawStatus_ = std::unexpected(stats.error());
    else ibrStats_[eye] = *stats;
    glViewport(x, y, w, h);
  }
  glEnable(GL_DEPTH_TEST);
  setLens(eye == 0 ? calibration_.left : calibration_.right);
  if (s.productVisible && indexCount_ > 0) drawProduct(eye, scene);
  drawBodies(s);
  if (vhmr) vhmr_->tool(gl_->product, *s.vhmr);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, gl_->camera[eye]);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, gl_->mask[eye]);
  glUseProgram(gl_->image.id());
  glUniform4i(gl_->image.uniform("uViewport"), x, y, w, h);
  glUniform1i(gl_->image.uniform("uFlipY"), onScreen_ ? 0 : 1);
  glUniform1i(gl_->image.uniform("uUseMask"), hasMask_[eye] ? 1 : 0);
  glUniform1i(gl_->image.uniform("uOnlyMask"), vhmr ? 1 : 0);
  glUniform2i(gl_->image.uniform("uShift"), vhmr ? s.vhmr->handShiftPx[0] : 0, vhmr ? s.vhmr->handShiftPx[1] : 0);
  glDepthFunc(GL_LEQUAL);
  glBindVertexArray(gl_->emptyVao);
  if (!vhmr || hasMask_[eye]) glDrawArrays(GL_TRIANGLES, 0, 3);
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(0);
}

Status Compositor::enableReadback(double scale) {
  if (!onScreen_) return fail(ErrorCode::InvalidState, "compositor: offscreen frames are read back by process()");
  auto r = FrameReadback::create(calibration_.left.width, calibration_.left.height, scale);
  if (!r) return std::unexpected(r.error());
  readbackAsync_ = std::move(*r);
  return {};
}

Status Compositor::readBackDrawn(const PresentedFrame& meta) {
  if (!readbackAsync_) return fail(ErrorCode::InvalidState, "compositor: read-back not enabled");
  const SurfaceSize size = surface_.size();
  return readbackAsync_->issue(0, size.width, size.height, true, meta);
}

Result<CompositedFrame> Compositor::process(const SceneState& scene, TimestampNs captureTimestamp, std::uint64_t sequence) {
  for (int e = 0; e < 2; ++e)
    if (auto s = upload(e, scene.eyes[e]); !s) return std::unexpected(s.error());
  const int w = calibration_.left.width, h = calibration_.left.height;
  CompositedFrame frame;
  frame.captureTimestamp = captureTimestamp;
  frame.sequence = sequence;
  if (onScreen_) {
    const SurfaceSize size = surface_.size();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    drawEye(0, scene, 0, 0, size.width / 2, size.height);
    drawEye(1, scene, size.width / 2, 0, size.width - size.width / 2, size.height);
    frame.drawnOnSurface = true;
  } else {
    glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
    glClearDepthf(1.0f);
    glClear(GL_DEPTH_BUFFER_BIT);
    drawEye(0, scene, 0, 0, w, h);
    drawEye(1, scene, w, 0, w, h);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, 2 * w, h, GL_RGBA, GL_UNSIGNED_BYTE, readback_.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    const std::size_t stride = static_cast<std::size_t>(2 * w) * 4;
    frame.left = ImageView{w, h, stride, PixelFormat::Rgba8, readback_.data()};
    frame.right = ImageView{w, h, stride, PixelFormat::Rgba8, readback_.data() + static_cast<std::size_t>(w) * 4};
  }
  if (!drawStatus_) {
    Error e = drawStatus_.error();
    drawStatus_ = {};
    return std::unexpected(e);
  }
  if (auto s = glCheck("compositor: drawing frame " + std::to_string(sequence)); !s) return std::unexpected(s.error());
  return frame;
}

}  // namespace imp::render
