// The headless GL context the compositor draws with in CI: Mesa's llvmpipe through
// EGL surfaceless. Draws into a framebuffer object and reads the pixels back. And the
// choice of EGL device for the device platform, over device lists as Mesa reports
// them - this machine has only the software device, so the GPU cases are lists.
#include <GLES3/gl3.h>
#include <gtest/gtest.h>

#include "drivers/egl/egl_device_choice.hpp"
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

TEST(EglHeadless, TheDevicePlatformStillRendersOnTheSoftwareDeviceHere) {
  // No GPU here: the only EGL device is Mesa's software one, which the choice falls back to.
  auto surface = drivers::createHeadlessSurface("device");
  ASSERT_TRUE(surface) << surface.error().message;
  EXPECT_NE((*surface)->describe().find("OpenGL ES 3"), std::string::npos) << (*surface)->describe();
}

TEST(EglHeadless, ANamedNodeNoDeviceHasIsAnErrorNotTheSoftwareDevice) {
  auto surface = drivers::createHeadlessSurface("auto", "/dev/dri/renderD200");
  ASSERT_FALSE(surface);
  EXPECT_NE(surface.error().message.find("no EGL device on /dev/dri/renderD200"), std::string::npos)
      << surface.error().message;
  auto wrongPlatform = drivers::createHeadlessSurface("surfaceless", "/dev/dri/renderD128");
  ASSERT_FALSE(wrongPlatform);
  EXPECT_EQ(wrongPlatform.error().code, ErrorCode::InvalidArgument);
}

using drivers::egl::EglDeviceInfo;

// Mesa's egldevice.c: the software device's extension string is
// "EGL_MESA_device_software EGL_EXT_device_drm_render_node" (as this machine's Mesa
// 22.3.6 reports it), and its EGL_DRM_RENDER_NODE_FILE_EXT is NULL. A DRM device has
// "EGL_EXT_device_drm EGL_EXT_device_drm_render_node", and only with a render node
// (_eglDeviceRefreshList skips others). kCardOnly is what an EGL not reporting render
// nodes would list; which vendor's does is not checked here.
const EglDeviceInfo kSoftware{"EGL_MESA_device_software EGL_EXT_device_drm_render_node", "", ""};
const EglDeviceInfo kCardOnly{"EGL_EXT_device_drm", "/dev/dri/card0", ""};
const EglDeviceInfo kGpu{"EGL_EXT_device_drm EGL_EXT_device_drm_render_node", "/dev/dri/card1", "/dev/dri/renderD128"};
const EglDeviceInfo kSecondGpu{"EGL_EXT_device_drm EGL_EXT_device_drm_render_node", "/dev/dri/card2", "/dev/dri/renderD129"};

TEST(EglDeviceChoice, TheFirstHardwareDeviceByRenderNodeNotDevicesZero) {
  // Software first, as older Mesa hands the list out; then as later Mesa does.
  auto choice = drivers::egl::chooseEglDevice({kSoftware, kCardOnly, kGpu, kSecondGpu}, "");
  ASSERT_TRUE(choice) << choice.error().message;
  EXPECT_EQ(choice->index, 2u);  // a render node first
  EXPECT_NE(choice->why.find("/dev/dri/renderD128"), std::string::npos) << choice->why;
  EXPECT_EQ(drivers::egl::chooseEglDevice({kGpu, kSecondGpu, kSoftware}, "")->index, 0u);
  // A device naming only its card is still hardware, before the software device.
  EXPECT_EQ(drivers::egl::chooseEglDevice({kSoftware, kCardOnly}, "")->index, 1u);
}

TEST(EglDeviceChoice, TheSoftwareDeviceOnlyWithoutHardware) {
  const std::vector<EglDeviceInfo> onlySoftware{kSoftware};
  auto choice = drivers::egl::chooseEglDevice(onlySoftware, "");
  ASSERT_TRUE(choice) << choice.error().message;
  EXPECT_EQ(choice->index, 0u);
  EXPECT_NE(choice->why.find("Mesa's software device"), std::string::npos) << choice->why;
  // The extension decides, not the render node string Mesa's software device lacks.
  const EglDeviceInfo odd{"EGL_MESA_device_software", "", "/dev/dri/renderD128"};
  EXPECT_EQ(drivers::egl::chooseEglDevice({odd, kGpu}, "")->index, 1u);
  EXPECT_FALSE(drivers::egl::chooseEglDevice({}, ""));
}

TEST(EglDeviceChoice, ANamedNodeByCardOrRenderNode) {
  const std::vector<EglDeviceInfo> devices{kSoftware, kGpu, kSecondGpu};
  EXPECT_EQ(drivers::egl::chooseEglDevice(devices, "/dev/dri/renderD129")->index, 2u);
  EXPECT_EQ(drivers::egl::chooseEglDevice(devices, "/dev/dri/card1")->index, 1u);
  auto absent = drivers::egl::chooseEglDevice(devices, "/dev/dri/card7");
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.error().code, ErrorCode::NotFound);
  EXPECT_NE(absent.error().message.find("software, /dev/dri/renderD128, /dev/dri/renderD129"), std::string::npos)
      << absent.error().message;
}

}  // namespace
}  // namespace imp
