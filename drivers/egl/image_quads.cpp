#include "drivers/egl/image_quads.hpp"

#include <string>

namespace imp::drivers::egl {
namespace {

// The quad comes from gl_VertexID, so there is no vertex buffer to keep. Image row 0 is
// the top row (origin top-left) while GL's y points up: v is flipped here.
constexpr const char* kVertexShader = R"(#version 300 es
out vec2 uv;
void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  uv = vec2(corner.x, 1.0 - corner.y);
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
})";

constexpr const char* kFragmentShader = R"(#version 300 es
precision mediump float;
uniform sampler2D image;
in vec2 uv;
out vec4 colour;
void main() { colour = vec4(texture(image, uv).rgb, 1.0); })";

struct TextureFormat {
  GLint internal;
  GLenum format;
  GLint swizzle[4];
};

// Swizzles instead of converting on the CPU: BGR (OpenCV's order) and grey are read
// by the sampler as RGB, so no frame is copied.
bool textureFormat(PixelFormat f, TextureFormat& out) {
  switch (f) {
    case PixelFormat::Gray8: out = {GL_R8, GL_RED, {GL_RED, GL_RED, GL_RED, GL_ONE}}; return true;
    case PixelFormat::Rgb8: out = {GL_RGB8, GL_RGB, {GL_RED, GL_GREEN, GL_BLUE, GL_ONE}}; return true;
    case PixelFormat::Bgr8: out = {GL_RGB8, GL_RGB, {GL_BLUE, GL_GREEN, GL_RED, GL_ONE}}; return true;
    case PixelFormat::Rgba8: out = {GL_RGBA8, GL_RGBA, {GL_RED, GL_GREEN, GL_BLUE, GL_ALPHA}}; return true;
    case PixelFormat::Yuyv: return false;
  }
  return false;
}

}  // namespace

Result<std::unique_ptr<ImageQuads>> ImageQuads::create() {
  auto program = GlProgram::build("image_quad", kVertexShader, kFragmentShader);
  if (!program) return std::unexpected(program.error());
  std::unique_ptr<ImageQuads> quads(new ImageQuads());
  quads->program_ = std::move(*program);
  glGenVertexArrays(1, &quads->vertexArray_);
  for (Eye& eye : quads->eyes_) glGenTextures(1, &eye.texture);
  return quads;
}

ImageQuads::~ImageQuads() {
  for (Eye& eye : eyes_)
    if (eye.texture != 0) glDeleteTextures(1, &eye.texture);
  if (vertexArray_ != 0) glDeleteVertexArrays(1, &vertexArray_);
}

void ImageQuads::forget() {
  for (Eye& eye : eyes_) eye.texture = 0;
  vertexArray_ = 0;
  program_.forget();
}

Status ImageQuads::upload(Eye& eye, const ImageView& image) {
  TextureFormat tf{};
  if (!textureFormat(image.format, tf))
    return fail(ErrorCode::Unsupported, std::string("cannot show ") + toString(image.format) + " images");
  const int bpp = bytesPerPixel(image.format);
  if (image.stride < static_cast<std::size_t>(image.width * bpp))
    return fail(ErrorCode::InvalidArgument, "image stride is shorter than a row");
  glBindTexture(GL_TEXTURE_2D, eye.texture);
  // Reallocate only when the image changes shape: no allocation per frame.
  const bool reshape = !eye.allocated || eye.width != image.width || eye.height != image.height || eye.format != image.format;
  if (reshape) {
    glTexImage2D(GL_TEXTURE_2D, 0, tf.internal, image.width, image.height, 0, tf.format, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_R, tf.swizzle[0]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_G, tf.swizzle[1]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_B, tf.swizzle[2]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_A, tf.swizzle[3]);
    eye = Eye{eye.texture, image.width, image.height, image.format, true};
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (image.stride % static_cast<std::size_t>(bpp) == 0) {
    glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(image.stride / static_cast<std::size_t>(bpp)));
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, tf.format, GL_UNSIGNED_BYTE, image.data);
  } else {
    // A row length in pixels cannot express this stride; rows go up one by one.
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    for (int y = 0; y < image.height; ++y)
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, y, image.width, 1, tf.format, GL_UNSIGNED_BYTE, image.row(y));
  }
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  return {};
}

Status ImageQuads::draw(const ImageView& left, const ImageView& right, SurfaceSize target) {
  if (left.empty() || right.empty()) return fail(ErrorCode::InvalidArgument, "the frame has no left or right image");
  if (target.width < 2 || target.height < 1) return fail(ErrorCode::InvalidState, "the surface has no size to draw into");
  // The compositor may have left its own state (and errors) in this context.
  while (glGetError() != GL_NO_ERROR) {
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_STENCIL_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glUseProgram(program_.id());
  glUniform1i(program_.uniform("image"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(vertexArray_);
  const int half = target.width / 2;
  const ImageView* images[2] = {&left, &right};
  for (int i = 0; i < 2; ++i) {
    if (auto s = upload(eyes_[i], *images[i]); !s) return withContext(s.error(), i == 0 ? "left eye: " : "right eye: ");
    glViewport(i * half, 0, i == 0 ? half : target.width - half, target.height);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
  glBindVertexArray(0);
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) return fail(ErrorCode::Internal, "drawing the eye images failed: GL error " + std::to_string(error));
  return {};
}

}  // namespace imp::drivers::egl
