// The image-based background on Mesa's llvmpipe (headless EGL): the §3.2.5 shader blends
// the three vertex cameras by the hand-computed weights; the IBR of a captured view
// reproduces it; a view between two captures is rebuilt from those two and is closer to
// the simulator's true view than either; and with a removal mask only the subset and
// its ring are drawn, fading into the live image.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/lens_model.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/ibr/ibr_figures.hpp"
#include "runtime/ibr/ibr_renderer.hpp"
#include "sim_devices/eye_renderer.hpp"
#include "headless_gl_test.hpp"
#include "test_config.hpp"

namespace imp::ibr {
namespace {

Eigen::Isometry3d viewFrom(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  return sim::lookAt(eye, target).inverse();  // T_cam_board
}

class IbrRenderTest : public test::HeadlessGlTest {
 protected:
  // The haptic desk's room without the device, as the sim camera films it (noise and all).
  void loadRoom() {
    auto config = config::loadYaml(test::configPath("sim/vhmr-capture.yaml"));
    ASSERT_TRUE(config) << config.error().message;
    auto product = product::ProductModel::parse(*config);
    ASSERT_TRUE(product) << product.error().message;
    auto scene = sim::Scene::build(*product, *config->find("scenario"));
    ASSERT_TRUE(scene) << scene.error().message;
    scene_ = std::make_unique<sim::Scene>(std::move(*scene));
    eye_ = std::make_unique<sim::EyeRenderer>(*scene_, calibration_.left, sim::RenderSettings{2, 0.6, 2.0, 1.0});
    auto proxy = ProxyMesh::load(test::configPath("scenes/haptic-desk-proxy.yaml"));
    ASSERT_TRUE(proxy) << proxy.error().message;
    proxy_ = std::move(*proxy);
  }

  struct Captures {
    std::vector<Eigen::Isometry3d> poses;
    std::vector<cv::Mat> images;
  };

  // Five captures along the participant's side of the desk, 6 cm apart.
  Captures captureFive(IbrRenderer& renderer) {
    Captures c;
    for (int i = 0; i < 5; ++i) {
      const Eigen::Isometry3d pose = viewFrom({-0.12 + 0.06 * i, -0.42, 0.46}, {0.0, 0.16, 0.10});
      c.poses.push_back(pose);
      c.images.push_back(film(pose));
      EXPECT_TRUE(renderer.addSource(toView(c.images.back(), PixelFormat::Bgr8), 0, pose));
    }
    return c;
  }

  cv::Mat film(const Eigen::Isometry3d& T_cam_board) {
    cv::Mat bgr(600, 800, CV_8UC3), hand(600, 800, CV_8U);
    EyeTruth truth;
    eye_->render(0.0, T_cam_board.inverse(), nullptr, {bgr, hand}, truth, rng_);
    return bgr;
  }

  std::unique_ptr<sim::Scene> scene_;
  std::unique_ptr<sim::EyeRenderer> eye_;
  ProxyMesh proxy_;
  cv::RNG rng_{5};
};

// One triangle on the desk seen from straight above, and three sources, each placed on
// the line from one vertex through the view's centre: that vertex takes that source
// (angle 0). Each source image is one colour, so a pixel shows the blend weights.
TEST_F(IbrRenderTest, TheShaderBlendsTheVertexCamerasByTheirWeights) {
  StereoCalibration pinhole = calibration_;
  pinhole.left.distortion.setZero();
  pinhole.right.distortion.setZero();
  const std::array<Eigen::Vector3d, 3> X = {Eigen::Vector3d(-0.12, -0.09, 0), Eigen::Vector3d(0.12, -0.09, 0),
                                            Eigen::Vector3d(0.0, 0.12, 0)};
  ProxyMesh mesh;
  mesh.vertices.assign(X.begin(), X.end());
  mesh.triangles = {{0, 1, 2}};
  auto renderer = IbrRenderer::create(pinhole, mesh, 3);
  ASSERT_TRUE(renderer) << renderer.error().message;
  const Eigen::Vector3d C(0, 0, 0.5);
  const Eigen::Isometry3d view = viewFrom(C, Eigen::Vector3d::Zero());
  const cv::Scalar colours[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};  // BGR: red, green, blue
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d centre = C + (C - X[k]).normalized() * 0.05;
    cv::Mat solid(600, 800, CV_8UC3, colours[k]);
    ASSERT_TRUE((*renderer)->addSource(toView(solid, PixelFormat::Bgr8), 0, viewFrom(centre, Eigen::Vector3d::Zero())));
  }
  IbrView request;
  request.T_cam_board = view;
  auto image = (*renderer)->render(request);
  ASSERT_TRUE(image) << image.error().message;
  request.output = IbrOutput::BlendField;
  auto field = (*renderer)->render(request);
  ASSERT_TRUE(field) << field.error().message;
  EXPECT_EQ((*renderer)->geometry().chosen(), (std::vector<int>{0, 1, 2}));
  const CameraIntrinsics& in = pinhole.left;
  for (const Eigen::Vector3d& bary : {Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3), Eigen::Vector3d(0.6, 0.3, 0.1),
                                     Eigen::Vector3d(0.1, 0.15, 0.75), Eigen::Vector3d(0.45, 0.45, 0.1)}) {
    const Eigen::Vector3d P = bary[0] * X[0] + bary[1] * X[1] + bary[2] * X[2];
    const Eigen::Vector2d px = calibration::projectDistorted(in, view * P);
    // The pixel centre nearest P, and its own barycentric coordinates on the desk.
    const int u = int(std::lround(px.x())), v = int(std::lround(px.y()));
    const Eigen::Vector2d n = calibration::undistortNormalized(in, Eigen::Vector2d(u, v));
    const Eigen::Isometry3d T_board_cam = view.inverse();
    const Eigen::Vector3d ray = T_board_cam.linear() * Eigen::Vector3d(n.x(), n.y(), 1);
    const Eigen::Vector3d Q = C + ray * (-C.z() / ray.z());
    Eigen::Matrix3d A;
    A << X[0], X[1], X[2];
    A.row(2).setOnes();  // x, y and the sum: z is 0 on the desk
    const Eigen::Vector3d b = A.colPivHouseholderQr().solve(Eigen::Vector3d(Q.x(), Q.y(), 1));
    const cv::Vec4b got = image->at<cv::Vec4b>(v, u), blend = field->at<cv::Vec4b>(v, u);
    Eigen::Vector3f palette = Eigen::Vector3f::Zero();
    for (int k = 0; k < 3; ++k) palette += static_cast<float>(b[k]) * sourceColour(k);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(got[c], 255 * b[c], 2.0) << "weights " << b.transpose() << " channel " << c;
      EXPECT_NEAR(blend[c], 255 * palette[c], 2.0) << "blend field at " << b.transpose() << " channel " << c;
    }
    EXPECT_EQ(got[3], 255);
  }
}


TEST_F(IbrRenderTest, TheIbrOfACapturedViewReproducesIt) {
  loadRoom();
  auto renderer = IbrRenderer::create(calibration_, proxy_, 5);
  ASSERT_TRUE(renderer) << renderer.error().message;
  const Captures c = captureFive(**renderer);
  IbrView view;
  view.T_cam_board = c.poses[2];
  IbrStats stats;
  auto rebuilt = (*renderer)->render(view, &stats);
  ASSERT_TRUE(rebuilt) << rebuilt.error().message;
  const cv::Mat covered = fullCoverage(*rebuilt);
  EXPECT_GT(cv::countNonZero(covered), 0.9 * 800 * 600);
  const double db = psnr(c.images[2], rgbaToBgr(*rebuilt), covered);
  std::printf("IBR of capture 2 at its own pose: %.1f dB over %.0f%% of the image, %zu triangles, CPU %.2f ms\n", db,
              100.0 * cv::countNonZero(covered) / (800 * 600), stats.drawnTriangles, stats.cpuMs);
  EXPECT_GT(db, 38.0);
  const IbrGeometry& g = (*renderer)->geometry();
  int inside = 0;
  for (std::size_t v = 0; v < proxy_.vertices.size(); ++v) {  // every vertex in the image took capture 2 itself
    const Eigen::Vector2d px = g.projected()[v].px;
    if (g.chosen()[v] == -2 || !g.projected()[v].inFront || px.x() < 2 || px.y() < 2 || px.x() > 797 || px.y() > 597)
      continue;
    ++inside;
    EXPECT_EQ(g.chosen()[v], 2) << "vertex " << v << " at " << px.transpose();
  }
  EXPECT_GT(inside, 200);
  cv::imwrite(::testing::TempDir() + "ibr_reproduced.png", rgbaToBgr(*rebuilt));
}

TEST_F(IbrRenderTest, AViewBetweenTwoCapturesIsRebuiltFromThemAndIsCloserThanEither) {
  loadRoom();
  auto renderer = IbrRenderer::create(calibration_, proxy_, 5);
  ASSERT_TRUE(renderer) << renderer.error().message;
  const Captures c = captureFive(**renderer);
  const Eigen::Isometry3d between = viewFrom({-0.03, -0.42, 0.46}, {0.0, 0.16, 0.10});  // between 1 and 2
  const cv::Mat truth = film(between);
  IbrView view;
  view.T_cam_board = between;
  auto rebuilt = (*renderer)->render(view);
  ASSERT_TRUE(rebuilt) << rebuilt.error().message;
  // Away from the image's edge (where a neighbour may not see the vertex), every vertex
  // takes one of the two captures the view lies between: the others are further in angle.
  const IbrGeometry& g = (*renderer)->geometry();
  std::size_t fromNeighbours = 0, inner = 0;
  for (std::size_t v = 0; v < proxy_.vertices.size(); ++v) {
    const Eigen::Vector2d px = g.projected()[v].px;
    if (g.chosen()[v] < 0 || px.x() < 40 || px.y() < 40 || px.x() > 760 || px.y() > 560) continue;
    ++inner;
    fromNeighbours += g.chosen()[v] == 1 || g.chosen()[v] == 2;
  }
  EXPECT_GT(inner, 200u);
  EXPECT_EQ(fromNeighbours, inner) << "every vertex takes one of the two captures it lies between";
  const cv::Mat covered = fullCoverage(*rebuilt);
  const double ibrDb = psnr(truth, rgbaToBgr(*rebuilt), covered);
  const double leftDb = psnr(truth, c.images[1], covered), rightDb = psnr(truth, c.images[2], covered);
  std::printf("in-between view: IBR %.1f dB against the true view; the neighbouring captures as they are: %.1f, %.1f dB\n",
              ibrDb, leftDb, rightDb);
  EXPECT_GT(ibrDb, std::max(leftDb, rightDb) + 5.0);
  EXPECT_GT(ibrDb, 25.0);
  view.output = IbrOutput::BlendField;
  auto field = (*renderer)->render(view);
  ASSERT_TRUE(field);
  cv::imwrite(::testing::TempDir() + "ibr_between_fig36.png",
              differenceFigure(truth, *rebuilt, *field, "in-between view (Fig. 3.6)"));
}

TEST_F(IbrRenderTest, WithARemovalMaskOnlyTheSubsetAndItsRingAreDrawnFadingIntoTheLiveImage) {
  loadRoom();
  auto renderer = IbrRenderer::create(calibration_, proxy_, 5);
  ASSERT_TRUE(renderer) << renderer.error().message;
  const Captures c = captureFive(**renderer);
  const Eigen::Isometry3d pose = viewFrom({0.03, -0.43, 0.47}, {0.0, 0.16, 0.10});
  cv::Mat mask(600, 800, CV_8U, cv::Scalar(0)), live(600, 800, CV_8UC3, cv::Scalar(30, 200, 90));
  cv::circle(mask, {400, 330}, 40, cv::Scalar(255), cv::FILLED);
  IbrView whole;
  whole.T_cam_board = pose;
  auto full = (*renderer)->render(whole);
  ASSERT_TRUE(full);
  IbrView masked = whole;
  masked.removalMask = toView(mask, PixelFormat::Gray8);
  IbrStats stats;
  auto region = (*renderer)->render(masked, &stats);  // no live image: alpha is the coverage
  ASSERT_TRUE(region) << region.error().message;
  masked.live = toView(live, PixelFormat::Bgr8);
  auto over = (*renderer)->render(masked);
  ASSERT_TRUE(over) << over.error().message;
  EXPECT_GT(stats.coreTriangles, 0u);
  EXPECT_GT(stats.ringTriangles, stats.coreTriangles);
  cv::Mat alpha;
  cv::extractChannel(*region, alpha, 3);
  EXPECT_EQ(cv::countNonZero((alpha < 255) & mask), 0) << "the whole mask is rebuilt";
  EXPECT_GT(cv::countNonZero((alpha > 0) & (alpha < 255)), 1000) << "the ring fades";
  EXPECT_LT(cv::countNonZero(alpha > 0), 0.25 * 800 * 600) << "the rest is left alone";
  const cv::Mat overBgr = rgbaToBgr(*over), fullBgr = rgbaToBgr(*full);
  cv::Mat diff;
  cv::absdiff(overBgr, fullBgr, diff);
  EXPECT_LE(cv::norm(diff, cv::NORM_INF, mask), 2.0) << "inside the mask: the IBR";
  cv::absdiff(overBgr, live, diff);
  EXPECT_EQ(cv::norm(diff, cv::NORM_INF, alpha == 0), 0.0) << "outside subset and ring: the live image";
  cv::imwrite(::testing::TempDir() + "ibr_masked.png", overBgr);
}

}  // namespace
}  // namespace imp::ibr
