// The headless GL context the compositor draws with in CI: Mesa's llvmpipe through
// EGL surfaceless. Draws into a framebuffer object and reads the pixels back.
#include <GLES3/gl3.h>
#include <gtest/gtest.h>

#include "drivers/egl/egl_headless.hpp"

namespace imp {
namespace {

TEST(EglHeadless, ClearsAFramebufferAndReadsItBack) {
  auto surface = drivers::createHeadlessSurface();
  ASSERT_TRUE(surface) << surface.error().message;
  EXPECT_NE((*surface)->describe().find("OpenGL ES 3"), std::string::npos) << (*surface)->describe();
  GLuint texture = 0, fbo = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, 8, 4);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
  glViewport(0, 0, 8, 4);
  glClearColor(1.0f, 0.5f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  std::uint8_t pixels[8 * 4 * 4] = {};
  glReadPixels(0, 0, 8, 4, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  EXPECT_EQ(pixels[0], 255);
  EXPECT_NEAR(pixels[1], 128, 1);
  EXPECT_EQ(pixels[2], 0);
  EXPECT_EQ(pixels[4 * 31 + 3], 255);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &texture);
}

TEST(EglHeadless, AnUnknownPlatformIsAnError) {
  auto surface = drivers::createHeadlessSurface("x11-please");
  ASSERT_FALSE(surface);
  EXPECT_NE(surface.error().message.find("x11-please"), std::string::npos);
}

}  // namespace
}  // namespace imp
