// Pixel tests of the compositor on Mesa's llvmpipe (headless EGL): the product lands
// where the camera model projects it, the LCD shows the model's digits, the hand is in
// front exactly where its mask is set, and only the hovered control is lit.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/lens_model.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/render/compositor.hpp"
#include "runtime/render/frame_readback.hpp"
#include "runtime/render/lcd_atlas.hpp"
#include "runtime/render/product_mesh.hpp"
#include "headless_gl_test.hpp"
#include "test_config.hpp"

namespace imp::render {
namespace {

// Camera straight above the panel looking down, prototype +y at the image top.
Eigen::Isometry3d lookingDown(double heightM, double yawDeg = 0, Eigen::Vector2d offset = Eigen::Vector2d::Zero()) {
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r * Eigen::AngleAxisd(yawDeg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(offset.x(), offset.y(), heightM);
  return t;
}

class CompositorTest : public test::HeadlessGlTest {
 protected:
  void SetUp() override {
    HeadlessGlTest::SetUp();
    if (HasFatalFailure()) return;
    auto file = config::loadYaml(test::configPath("prototypes/hot-mixer.yaml"));
    ASSERT_TRUE(file) << file.error().message;
    auto model = product::Prototype::parse(*file);
    ASSERT_TRUE(model) << model.error().message;
    model_ = *model;
    for (int e = 0; e < 2; ++e) {
      camera_[e] = cv::Mat(600, 800, CV_8UC3, cv::Scalar(0, 0, 0));
      mask_[e] = cv::Mat(600, 800, CV_8UC1, cv::Scalar(0));
    }
  }

  cv::Mat render(const product::Prototype& model, const Eigen::Isometry3d& T_camL_proto, const OutputState* outputs,
                 int hovered, bool withMask, const std::string& png) {
    auto compositor = Compositor::create(*surface_, false, calibration_, model, {});
    EXPECT_TRUE(compositor) << compositor.error().message;
    if (!compositor) return {};
    SceneState scene;
    for (int e = 0; e < 2; ++e) {
      scene.eyes[e].camera = toView(camera_[e], PixelFormat::Bgr8);
      if (withMask) scene.eyes[e].handMask = toView(mask_[e], PixelFormat::Gray8);
      scene.eyes[e].productVisible = true;
      scene.eyes[e].T_cam_prototype = e == 0 ? T_camL_proto : calibration_.T_camR_camL() * T_camL_proto;
    }
    scene.outputs = outputs;
    scene.hoveredControl = hovered;
    auto frame = (*compositor)->process(scene, 0, 1);
    EXPECT_TRUE(frame) << frame.error().message;
    if (!frame) return {};
    cv::Mat left;
    cv::cvtColor(toMat(frame->left), left, cv::COLOR_RGBA2BGR);
    cv::imwrite(::testing::TempDir() + png, left);
    return left;
  }

  Eigen::Vector2d project(const Eigen::Isometry3d& T_cam_proto, const Eigen::Vector3d& p) const {
    return calibration::projectDistorted(calibration_.left, T_cam_proto * p);
  }

  product::Prototype model_;
  cv::Mat camera_[2], mask_[2];
};

TEST_F(CompositorTest, ProductCornersLandWithinOnePixelOfTheirProjection) {
  product::Prototype bodyOnly;
  bodyOnly.bodySize = model_.bodySize;
  for (auto [height, yaw, offset] : {std::tuple{0.45, 0.0, Eigen::Vector2d(0, 0)}, std::tuple{0.40, 17.0, Eigen::Vector2d(0.08, -0.05)},
                                     std::tuple{0.55, -32.0, Eigen::Vector2d(-0.12, 0.09)}}) {
    const Eigen::Isometry3d pose = lookingDown(height, yaw, offset);
    cv::Mat image = render(bodyOnly, pose, nullptr, -1, false, "compositor_corners.png");
    ASSERT_FALSE(image.empty());
    cv::Mat gray;
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    const double hx = bodyOnly.bodySize.x() / 2, hy = bodyOnly.bodySize.y() / 2;
    for (const Eigen::Vector3d& corner : {Eigen::Vector3d(-hx, -hy, 0), Eigen::Vector3d(hx, -hy, 0),
                                          Eigen::Vector3d(hx, hy, 0), Eigen::Vector3d(-hx, hy, 0)}) {
      const Eigen::Vector2d truth = project(pose, corner);
      // Start 2 px off and let the corner detector find the drawn corner.
      std::vector<cv::Point2f> found{cv::Point2f(static_cast<float>(truth.x() + 1.5), static_cast<float>(truth.y() - 1.5))};
      cv::cornerSubPix(gray, found, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 50, 0.001));
      const double error = (Eigen::Vector2d(found[0].x, found[0].y) - truth).norm();
      EXPECT_LT(error, 1.0) << "corner " << corner.transpose() << " at height " << height << " yaw " << yaw
                            << ": drawn at " << found[0] << ", projects to " << truth.transpose();
    }
  }
}

TEST_F(CompositorTest, TheLcdShowsTheDigitsTheStateSays) {
  const Eigen::Isometry3d pose = lookingDown(0.22, 0, Eigen::Vector2d(0.0, 0.045));
  const std::vector<LcdPatch> layout = lcdLayout(model_.outputs);
  OutputState state;
  state.known = true;
  const int digits[4] = {0, 7, 3, 9};
  int next = 0;
  for (const LcdPatch& p : layout)
    state.lcdCells.push_back(p.kind == LcdPatch::Kind::Digit ? digits[next++]
                             : p.kind == LcdPatch::Kind::Colon ? int{LcdAtlas::kColon}
                                                               : LcdAtlas::iconCell(p.iconIndex, p.iconIndex % 2 == 0));
  state.ledsLit.assign(model_.outputs.leds.size(), false);
  cv::Mat image = render(model_, pose, &state, -1, false, "compositor_lcd.png");
  ASSERT_FALSE(image.empty());
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  const LcdAtlas atlas;
  const cv::Mat cells(atlas.height(), atlas.width(), CV_8UC1, const_cast<std::uint8_t*>(atlas.coverage().data()));
  const cv::Point2f dst[4] = {{0, 0}, {LcdAtlas::kCellWidth, 0}, {LcdAtlas::kCellWidth, LcdAtlas::kCellHeight}, {0, LcdAtlas::kCellHeight}};
  for (std::size_t p = 0; p < layout.size(); ++p) {
    const auto corners = lcdPatchCorners(model_.outputs, layout[p]);
    cv::Point2f src[4];
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d px = project(pose, corners[static_cast<std::size_t>(i)]);
      src[i] = cv::Point2f(static_cast<float>(px.x()), static_cast<float>(px.y()));
    }
    cv::Mat patch;
    cv::warpPerspective(gray, patch, cv::getPerspectiveTransform(src, dst), cv::Size(LcdAtlas::kCellWidth, LcdAtlas::kCellHeight));
    cv::Mat ink = 255 - patch;  // the atlas stores ink as 255
    int best = -1;
    double bestScore = -2;
    for (int cell = 0; cell < LcdAtlas::kCellCount; ++cell) {
      if (cell == LcdAtlas::kBlank) continue;  // no contrast to correlate with: checked below
      cv::Mat score;
      cv::matchTemplate(ink, cells(cv::Rect(cell * LcdAtlas::kCellWidth, 0, LcdAtlas::kCellWidth, LcdAtlas::kCellHeight)),
                        score, cv::TM_CCOEFF_NORMED);
      if (score.at<float>(0, 0) > bestScore) {
        bestScore = score.at<float>(0, 0);
        best = cell;
      }
    }
    if (state.lcdCells[p] == LcdAtlas::kBlank) {
      const cv::Mat inner = ink(cv::Rect(3, 3, LcdAtlas::kCellWidth - 6, LcdAtlas::kCellHeight - 6));
      EXPECT_LT(cv::norm(inner, cv::NORM_INF) - cv::mean(inner)[0], 40) << "patch " << p << " should be blank";
    } else {
      EXPECT_EQ(best, state.lcdCells[p]) << "patch " << p << " (" << layout[p].state << ") score " << bestScore;
    }
  }
}

TEST_F(CompositorTest, TheHandIsInFrontExactlyWhereItsMaskIsSet) {
  const Eigen::Isometry3d pose = lookingDown(0.40);
  for (int e = 0; e < 2; ++e) {
    camera_[e].setTo(cv::Scalar(30, 200, 40));
    cv::ellipse(mask_[e], cv::Point(400, 330), cv::Size(60, 140), 20, 0, 360, cv::Scalar(255), cv::FILLED);
    cv::rectangle(mask_[e], cv::Rect(100, 100, 3, 200), cv::Scalar(255), cv::FILLED);
  }
  cv::Mat image = render(model_, pose, nullptr, -1, true, "compositor_hand.png");
  ASSERT_FALSE(image.empty());
  const cv::Vec3b key(30, 200, 40);
  // The product's top face, as the camera sees it.
  const double hx = model_.bodySize.x() / 2, hy = model_.bodySize.y() / 2;
  std::vector<cv::Point> face;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(-hx, -hy, 0), Eigen::Vector3d(hx, -hy, 0), Eigen::Vector3d(hx, hy, 0),
                                   Eigen::Vector3d(-hx, hy, 0)}) {
    const Eigen::Vector2d px = project(pose, c);
    face.emplace_back(static_cast<int>(px.x()), static_cast<int>(px.y()));
  }
  cv::Mat inside(600, 800, CV_8UC1, cv::Scalar(0));
  cv::fillConvexPoly(inside, face, cv::Scalar(255));
  cv::erode(inside, inside, cv::Mat(), cv::Point(-1, -1), 3);  // away from the anti-aliased edge
  int handPixels = 0, productPixels = 0;
  for (int y = 0; y < 600; ++y)
    for (int x = 0; x < 800; ++x) {
      if (mask_[0].at<std::uint8_t>(y, x) != 0) {
        ASSERT_EQ(image.at<cv::Vec3b>(y, x), key) << "hand pixel (" << x << ", " << y << ") is not the camera's";
        ++handPixels;
      } else if (inside.at<std::uint8_t>(y, x) != 0) {
        ASSERT_NE(image.at<cv::Vec3b>(y, x), key) << "product pixel (" << x << ", " << y << ") shows the camera";
        ++productPixels;
      }
    }
  EXPECT_GT(handPixels, 20000);
  EXPECT_GT(productPixels, 50000);
}

TEST_F(CompositorTest, OnlyTheHoveredControlIsHighlighted) {
  const Eigen::Isometry3d pose = lookingDown(0.30);
  const product::Control* hovered = model_.find("timer_plus");
  ASSERT_NE(hovered, nullptr);
  const int index = static_cast<int>(hovered - model_.controls.data());
  cv::Mat image = render(model_, pose, nullptr, index, false, "compositor_hover.png");
  ASSERT_FALSE(image.empty());
  for (std::size_t i = 0; i < model_.controls.size(); ++i) {
    const product::Control& c = model_.controls[i];
    const double top = c.kind == product::Control::Kind::Knob ? kKnobHeight : kButtonHeight;
    // Beside the knob's pointer, so the sample is on the knob's own surface.
    const Eigen::Vector3d at = c.center + c.normal * top - c.v * c.size.y() * 0.25;
    const Eigen::Vector2d px = project(pose, at);
    const cv::Vec3b bgr = image.at<cv::Vec3b>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x())));
    const bool lit = bgr[2] > 180 && bgr[1] > 150 && bgr[0] < 120;
    EXPECT_EQ(lit, static_cast<int>(i) == index) << c.id << " at " << px.transpose() << " is " << bgr;
  }
}

}  // namespace
}  // namespace imp::render

namespace imp::render {
namespace {

// What the read-back of a display's surface (issue 27) delivers, on llvmpipe: the frame
// the compositor drew is put into a framebuffer of its own bottom-up, as a window's back
// buffer holds it; FrameReadback's copy through a pixel-buffer object must give it back
// row 0 at the top - equal at scale 1, close to an area average at scale 0.5.
class ReadbackTest : public CompositorTest {};

TEST_F(ReadbackTest, TheAsyncCopyEqualsTheCompositorsOwnRender) {
  cv::randu(camera_[0], 0, 255);
  cv::randu(camera_[1], 0, 255);
  auto compositor = Compositor::create(*surface_, false, calibration_, model_, {});
  ASSERT_TRUE(compositor) << compositor.error().message;
  SceneState scene;
  for (int e = 0; e < 2; ++e) {
    scene.eyes[e].camera = toView(camera_[e], PixelFormat::Bgr8);
    scene.eyes[e].productVisible = true;
    scene.eyes[e].T_cam_prototype = e == 0 ? lookingDown(0.4) : calibration_.T_camR_camL() * lookingDown(0.4);
  }
  auto frame = (*compositor)->process(scene, 0, 7);
  ASSERT_TRUE(frame) << frame.error().message;
  const int w = frame->left.width, h = frame->left.height;
  cv::Mat both(h, 2 * w, CV_8UC4, frame->left.data, frame->left.stride), upsideDown;
  cv::flip(both, upsideDown, 0);
  GLuint tex = 0, fbo = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, 2 * w, h);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 2 * w, h, GL_RGBA, GL_UNSIGNED_BYTE, upsideDown.data);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
  for (double scale : {1.0, 0.5}) {
    auto readback = FrameReadback::create(w, h, scale);
    ASSERT_TRUE(readback) << readback.error().message;
    PresentedFrame meta;
    meta.sequence = 7;
    ASSERT_TRUE((*readback)->issue(fbo, 2 * w, h, true, meta));
    auto got = (*readback)->collect(true);
    ASSERT_TRUE(got) << "scale " << scale;
    EXPECT_EQ(got->sequence, 7u);
    ASSERT_EQ(got->left.width, static_cast<int>(w * scale));
    for (int e = 0; e < 2; ++e) {
      const ImageView& v = e == 0 ? got->left : got->right;
      const cv::Mat copy(v.height, v.width, CV_8UC4, v.data, v.stride);
      cv::Mat source = both(cv::Rect(e * w, 0, w, h)), expected;
      if (scale == 1.0) {
        EXPECT_EQ(cv::norm(copy, source, cv::NORM_INF), 0.0) << "eye " << e << ": the very pixels";
      } else {
        cv::resize(source, expected, copy.size(), 0, 0, cv::INTER_AREA);
        EXPECT_GT(cv::PSNR(copy, expected), 25.0) << "eye " << e << " at half size";
      }
    }
    (*readback)->release();
    EXPECT_EQ((*readback)->stats().delivered, 1u);
    EXPECT_FALSE((*readback)->collect()) << "one copy issued, one delivered";
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &tex);
}

// A GPU that never finishes: after kDepth copies in flight the oldest is dropped and
// counted, the newest kept - issue() never waits.
TEST_F(ReadbackTest, CopiesInFlightBeyondItsDepthAreDroppedAndCounted) {
  auto readback = FrameReadback::create(64, 48, 1.0);
  ASSERT_TRUE(readback) << readback.error().message;
  GLuint fbo = 0, rb = 0;
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 128, 48);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  for (std::uint64_t i = 0; i < 5; ++i) {
    PresentedFrame meta;
    meta.sequence = i;
    ASSERT_TRUE((*readback)->issue(fbo, 128, 48, false, meta));  // never collected in between
  }
  EXPECT_EQ((*readback)->stats().dropped, 2u);
  auto oldestKept = (*readback)->collect(true);
  ASSERT_TRUE(oldestKept);
  EXPECT_EQ(oldestKept->sequence, 2u);
  (*readback)->release();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteRenderbuffers(1, &rb);
}

}  // namespace
}  // namespace imp::render
