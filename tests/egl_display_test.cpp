// The egl-window display on a real X server: Xvfb, with Mesa's llvmpipe drawing. A
// frame the compositor drew into framebuffer 0, and a frame of CPU images, must both
// reach the window - read back from the X server, as a person would see it. Closing
// the window and losing the server are errors, never a crash. Skipped without Xvfb.
#include <EGL/egl.h>
#include <opencv2/core.hpp>
#include <GLES3/gl3.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <thread>

#include "drivers/egl/egl_headless.hpp"
#include "drivers/egl/register_egl.hpp"
#include "runtime/core/calibration_io.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/render/compositor.hpp"
#include "tests/test_config.hpp"
#include "tests/x11_probe.hpp"

namespace imp {
namespace {

using namespace std::chrono_literals;

std::string findXvfb() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string candidate = dirs.substr(start, end - start) + "/Xvfb";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return {};
}

bool waitFor(const std::function<bool()>& done, std::chrono::milliseconds limit = 3s) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// One private X server per test, on a display number nobody uses.
class Xvfb {
 public:
  Xvfb() {
    const std::string binary = findXvfb();
    if (binary.empty()) return;
    for (int n = 90 + static_cast<int>(getpid() % 50); n < 400; ++n) {
      const std::string socket = "/tmp/.X11-unix/X" + std::to_string(n);
      if (std::filesystem::exists(socket) || std::filesystem::exists("/tmp/.X" + std::to_string(n) + "-lock")) continue;
      std::string name(":");
      name.append(std::to_string(n));  // append(): GCC 12's -Wrestrict false positive on ":" + string
      pid_ = fork();
      if (pid_ == 0) {
        freopen("/dev/null", "w", stderr);
        execl(binary.c_str(), "Xvfb", name.c_str(), "-screen", "0", "1600x600x24", "-nolisten", "tcp", nullptr);
        _exit(127);
      }
      if (waitFor([&] { return std::filesystem::exists(socket) || waitpid(pid_, nullptr, WNOHANG) == pid_; }, 10s) &&
          std::filesystem::exists(socket)) {
        display_ = name;
        return;
      }
      stop();  // lost a race for that number, or failed: try the next
    }
  }
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  ~Xvfb() { stop(); }
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  const std::string& display() const { return display_; }  // empty: not running

 private:
  pid_t pid_ = -1;
  std::string display_;
};

Result<std::unique_ptr<Display>> openWindow(const std::string& body) {
  DeviceRegistry registry;
  drivers::registerEglDisplays(registry);
  static ParamNode root;
  root = *config::parseYaml("devices:\n  display:\n    backend: egl-window\n" + body, "rig.yaml");
  const ParamNode config;
  RigContext context;
  return registry.create<Display>({"display", **root.atPath({"devices", "display"}), context});
}

std::string windowAt(const Xvfb& x, const std::string& title, int w = 320, int h = 120) {
  return "    x11_display: \"" + x.display() + "\"\n    title: " + title + "\n    width: " + std::to_string(w) +
         "\n    height: " + std::to_string(h) + "\n";
}

bool isColour(const std::optional<test::Rgb>& p, int r, int g, int b) {
  return p && std::abs(p->r - r) <= 2 && std::abs(p->g - g) <= 2 && std::abs(p->b - b) <= 2;
}

TEST(EglWindow, AMissingXDisplayIsDisconnectedAndNamesIt) {
  auto d = openWindow("    x11_display: \":987\"\n");
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().code, ErrorCode::Disconnected);
  EXPECT_NE(d.error().message.find("devices.display.x11_display: cannot open X display ':987'"), std::string::npos)
      << d.error().message;
}

TEST(EglWindow, NoDisplayConfiguredIsDisconnected) {
  const char* previous = std::getenv("DISPLAY");
  const std::string saved = previous != nullptr ? previous : "";
  unsetenv("DISPLAY");
  auto d = openWindow("");
  if (previous != nullptr) setenv("DISPLAY", saved.c_str(), 1);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().code, ErrorCode::Disconnected);
  EXPECT_NE(d.error().message.find("x11_display is not set and $DISPLAY is empty"), std::string::npos) << d.error().message;
}

TEST(EglWindow, ConfigErrorsNameTheKey) {
  auto width = openWindow("    width: 0\n");
  ASSERT_FALSE(width);
  EXPECT_EQ(width.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(width.error().message.find("rig.yaml:4: devices.display.width: must be between 1 and"), std::string::npos)
      << width.error().message;
  auto typo = openWindow("    fulscreen: true\n");
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.error().message.find("unknown key 'fulscreen'"), std::string::npos) << typo.error().message;
}

// Each test gets its own X server and a started window on it, found by its title from
// a second connection.
class EglWindowOnXvfb : public testing::Test {
 protected:
  void SetUp() override {
    if (findXvfb().empty()) GTEST_SKIP() << "Xvfb is not installed (apt-get install xvfb)";
    ASSERT_FALSE(x_.display().empty()) << "Xvfb did not start";
  }
  void open(const std::string& title) {
    auto d = openWindow(windowAt(x_, title));
    ASSERT_TRUE(d) << d.error().message;
    display_ = std::move(*d);
    ASSERT_TRUE(display_->start());
    probe_ = std::make_unique<test::X11Probe>(x_.display());
    ASSERT_TRUE(probe_->find(title));
  }
  static constexpr CompositedFrame kDrawn{{}, {}, true, 0, 1};

  Xvfb x_;  // destroyed last: the window goes first
  std::unique_ptr<Display> display_;
  std::unique_ptr<test::X11Probe> probe_;
};

TEST_F(EglWindowOnXvfb, ShowsWhatTheCompositorDrewIntoFramebufferZero) {
  ASSERT_NO_FATAL_FAILURE(open("imp-test-drawn"));
  GpuSurface* surface = display_->gpuSurface();
  ASSERT_NE(surface, nullptr);
  EXPECT_NE(surface->describe().find("OpenGL ES 3"), std::string::npos) << surface->describe();
  EXPECT_NE(display_->describe().find("320x120"), std::string::npos) << display_->describe();
  ASSERT_TRUE(surface->makeCurrent());
  const SurfaceSize size = surface->size();
  EXPECT_EQ(size.width, 320);
  EXPECT_EQ(size.height, 120);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, size.width, size.height);
  glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  std::uint8_t before[4] = {};
  glReadPixels(size.width / 2, size.height / 2, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, before);
  EXPECT_EQ(before[0], 0);
  EXPECT_EQ(before[1], 255);
  auto s = display_->present(kDrawn);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(waitFor([&] { return isColour(probe_->pixel(160, 60), 0, 255, 0); }));
  surface->releaseCurrent();

  EXPECT_TRUE(display_->stop());
  auto stopped = display_->present(kDrawn);
  ASSERT_FALSE(stopped);
  EXPECT_EQ(stopped.error().code, ErrorCode::InvalidState);
}

TEST_F(EglWindowOnXvfb, ShowsCpuImagesSideBySideAndGivesTheCompositorItsContextBack) {
  ASSERT_NO_FATAL_FAILURE(open("imp-test-images"));
  // Left eye, BGR: blue over white (orientation). Right eye, RGBA: red, rows padded.
  std::vector<std::uint8_t> left(16 * 8 * 3, 255), right(16 * 8 * 4 + 8 * 8, 0);
  for (std::size_t i = 0; i < 16 * 4; ++i) left[i * 3 + 1] = left[i * 3 + 2] = 0;
  for (std::size_t y = 0; y < 8; ++y)
    for (std::size_t px = 0; px < 16; ++px) right[y * 72 + px * 4] = right[y * 72 + px * 4 + 3] = 255;
  const CompositedFrame frame{{16, 8, 48, PixelFormat::Bgr8, left.data()}, {16, 8, 72, PixelFormat::Rgba8, right.data()},
                              false, 0, 1};
  // The compositor draws headless on this thread; its context must stay current.
  auto headless = drivers::createHeadlessSurface();
  ASSERT_TRUE(headless) << headless.error().message;
  const EGLContext compositor = eglGetCurrentContext();
  auto s = display_->present(frame);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(eglGetCurrentContext(), compositor);

  EXPECT_TRUE(waitFor([&] { return isColour(probe_->pixel(80, 20), 0, 0, 255); })) << "left eye, top: blue";
  EXPECT_TRUE(isColour(probe_->pixel(80, 100), 255, 255, 255)) << "left eye, bottom: white";
  EXPECT_TRUE(isColour(probe_->pixel(240, 60), 255, 0, 0)) << "right eye: red";

  const CompositedFrame yuyv{{16, 8, 32, PixelFormat::Yuyv, left.data()}, frame.right, false, 0, 2};
  auto unsupported = display_->present(yuyv);
  ASSERT_FALSE(unsupported);
  EXPECT_NE(unsupported.error().message.find("left eye: cannot show"), std::string::npos) << unsupported.error().message;
}

TEST_F(EglWindowOnXvfb, FollowsResizes) {
  ASSERT_NO_FATAL_FAILURE(open("imp-test-resize"));
  probe_->resize(200, 100);
  GpuSurface* surface = display_->gpuSurface();
  EXPECT_TRUE(waitFor([&] { return surface->size().width == 200 && surface->size().height == 100; }));
}

TEST_F(EglWindowOnXvfb, ClosingTheWindowDisconnects) {
  ASSERT_NO_FATAL_FAILURE(open("imp-test-close"));
  probe_->requestClose();
  ASSERT_TRUE(display_->gpuSurface()->makeCurrent());
  Status s;
  EXPECT_TRUE(waitFor([&] { return !(s = display_->present(kDrawn)); }));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::Disconnected);
  EXPECT_NE(s.error().message.find("was closed"), std::string::npos) << s.error().message;
  display_->gpuSurface()->releaseCurrent();
}

TEST_F(EglWindowOnXvfb, LosingTheXServerIsAnErrorNotAnExit) {
  ASSERT_NO_FATAL_FAILURE(open("imp-test-lost"));
  probe_.reset();
  x_.stop();
  Status s = display_->present(kDrawn);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::Disconnected) << s.error().message;
  EXPECT_NE(s.error().message.find("lost the connection"), std::string::npos) << s.error().message;
}


// Issue 27: a frame the compositor drew on the window's own surface, read back with the
// pixel-buffer objects, equals what the same compositor renders offscreen (and reads back
// at once) on a headless context - both on llvmpipe, the sim rig's 800x600 eyes.
TEST_F(EglWindowOnXvfb, TheReadBackOfTheWindowEqualsTheOffscreenRender) {
  auto d = openWindow(windowAt(x_, "imp-test-readback", 1600, 600));
  ASSERT_TRUE(d) << d.error().message;
  display_ = std::move(*d);
  ASSERT_TRUE(display_->start());
  auto calibration = calibration::readStereo(test::configPath("calibration/sim-stereo.yaml"));
  ASSERT_TRUE(calibration) << calibration.error().message;
  auto file = config::loadYaml(test::configPath("prototypes/hot-mixer.yaml"));
  ASSERT_TRUE(file);
  auto model = product::Prototype::parse(*file);
  ASSERT_TRUE(model) << model.error().message;
  cv::Mat camera[2] = {cv::Mat(600, 800, CV_8UC3), cv::Mat(600, 800, CV_8UC3)};
  render::SceneState scene;
  for (int e = 0; e < 2; ++e) {
    cv::randu(camera[e], 0, 255);
    scene.eyes[e].camera = toView(camera[e], PixelFormat::Bgr8);
  }
  GpuSurface* window = display_->gpuSurface();
  ASSERT_TRUE(window->makeCurrent());
  ASSERT_EQ(window->size().width, 1600);
  auto onScreen = render::Compositor::create(*window, true, *calibration, *model, {});
  ASSERT_TRUE(onScreen) << onScreen.error().message;
  ASSERT_TRUE((*onScreen)->enableReadback(1.0));
  auto drawn = (*onScreen)->process(scene, 0, 3);
  ASSERT_TRUE(drawn && drawn->drawnOnSurface);
  PresentedFrame meta;
  meta.sequence = 3;
  ASSERT_TRUE((*onScreen)->readBackDrawn(meta));
  ASSERT_TRUE(display_->present(*drawn));
  auto got = (*onScreen)->readback()->collect(true);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->sequence, 3u);
  const cv::Mat readLeft = cv::Mat(600, 800, CV_8UC4, got->left.data, got->left.stride).clone();
  const cv::Mat readRight = cv::Mat(600, 800, CV_8UC4, got->right.data, got->right.stride).clone();
  (*onScreen)->readback()->release();
  onScreen->reset();
  window->releaseCurrent();

  auto headless = drivers::createHeadlessSurface();
  ASSERT_TRUE(headless) << headless.error().message;
  auto offscreen = render::Compositor::create(**headless, false, *calibration, *model, {});
  ASSERT_TRUE(offscreen) << offscreen.error().message;
  auto own = (*offscreen)->process(scene, 0, 3);
  ASSERT_TRUE(own) << own.error().message;
  const cv::Mat ownLeft(600, 800, CV_8UC4, own->left.data, own->left.stride);
  const cv::Mat ownRight(600, 800, CV_8UC4, own->right.data, own->right.stride);
  EXPECT_LE(cv::norm(readLeft, ownLeft, cv::NORM_INF), 1.0) << "left eye";
  EXPECT_LE(cv::norm(readRight, ownRight, cv::NORM_INF), 1.0) << "right eye";
}

}  // namespace
}  // namespace imp
