#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "hal/ground_truth.hpp"
#include "runtime/core/calibration_io.hpp"
#include "runtime/core/lens_model.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/tracking/roi_tag_detector.hpp"
#include "runtime/tracking/stereo_tracker.hpp"
#include "sim_devices/register_cameras.hpp"
#include "runtime/core/product/product_model.hpp"
#include "test_config.hpp"

namespace imp {
namespace {

using tracking::TagDetection;
using tracking::TrackingMode;

struct Fixture {
  product::Board board;
  StereoCalibration calib;
};

Fixture loadFixture() {
  const ParamNode config = test::loadDefaultConfig();
  auto product = product::ProductModel::parse(config);  // the desk's tags joined by the prototype's
  EXPECT_TRUE(product && product->board) << (product ? "" : product.error().message);
  auto calib = calibration::readStereo(test::configPath("calibration/sim-stereo.yaml"));
  EXPECT_TRUE(calib);
  return {*product->board, *calib};
}

Eigen::Isometry3d viewPose(double distance) {
  // Looking down at the desk from the participant's side, like the scenario.
  Eigen::Isometry3d T_board_cam = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d eye(0.02, -0.7 * distance, 0.7 * distance), target(0, 0.05, 0.05);
  const Eigen::Vector3d z = (target - eye).normalized(), x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  T_board_cam.linear() << x, z.cross(x), z;
  T_board_cam.translation() = eye;
  return T_board_cam.inverse();
}

std::vector<TagDetection> project(const product::Board& board, const CameraIntrinsics& intr,
                                  const Eigen::Isometry3d& T_cam_board) {
  std::vector<TagDetection> out;
  for (const auto& tag : board.tags()) {
    TagDetection d;
    d.id = tag.id;
    for (int c = 0; c < 4; ++c) d.cornersPx[c] = calibration::projectDistorted(intr, T_cam_board * tag.corners[c]);
    out.push_back(d);
  }
  return out;
}

double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

TEST(Tracking, ExactRecoveryFromNoiseFreeCornersMonoAndStereo) {
  Fixture f = loadFixture();
  const Eigen::Isometry3d T_L_b = viewPose(0.6);
  const Eigen::Isometry3d T_R_b = f.calib.T_camR_camL() * T_L_b;
  const auto left = project(f.board, f.calib.left, T_L_b);
  const auto right = project(f.board, f.calib.right, T_R_b);
  for (bool refine : {false, true}) {
    tracking::StereoTracker tracker(f.board, f.calib, {.refine = refine, .lm = {}});
    struct Case {
      std::span<const TagDetection> l, r;
      TrackingMode mode;
    } cases[] = {{left, right, TrackingMode::Stereo}, {left, {}, TrackingMode::MonoLeft}, {{}, right, TrackingMode::MonoRight}};
    for (const Case& c : cases) {
      const auto& res = tracker.track(c.l, c.r);
      EXPECT_EQ(res.mode, c.mode);
      EXPECT_FALSE(res.lost);
      EXPECT_LT((res.T_camL_board.translation() - T_L_b.translation()).norm(), 1e-6)
          << toString(c.mode) << " refine=" << refine;
      EXPECT_LT(rotationErrorDeg(res.T_camL_board, T_L_b), 1e-5);
      EXPECT_LT(res.rmsPx, 1e-4);
    }
  }
}

TEST(Tracking, MultiViewLinearSolvesOneTagSeenTwice) {
  Fixture f = loadFixture();
  const Eigen::Isometry3d T_L_tag = viewPose(0.5);
  const tracking::ViewModel views[2] = {{f.calib.left.K, Eigen::Isometry3d::Identity()},
                                        {f.calib.right.K, f.calib.T_camR_camL()}};
  std::vector<tracking::PlanarObservation> obs;
  const double h = 0.025;
  for (int v = 0; v < 2; ++v)
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(-h, -h), Eigen::Vector2d(h, -h), Eigen::Vector2d(h, h), Eigen::Vector2d(-h, h)}) {
      const Eigen::Vector3d X = views[v].T_view_left * (T_L_tag * Eigen::Vector3d(p.x(), p.y(), 0));
      const Eigen::Vector3d q = views[v].K * X;
      obs.push_back({p, q.head<2>() / q.z(), v});
    }
  auto pose = tracking::solveMultiViewLinear(views, obs);
  ASSERT_TRUE(pose) << pose.error().message;
  EXPECT_LT((pose->translation() - T_L_tag.translation()).norm(), 1e-9);
  EXPECT_LT(rotationErrorDeg(*pose, T_L_tag), 1e-7);
}

TEST(Tracking, LostHoldsTheLastPose) {
  Fixture f = loadFixture();
  const Eigen::Isometry3d T_L_b = viewPose(0.6);
  tracking::StereoTracker tracker(f.board, f.calib);
  const auto left = project(f.board, f.calib.left, T_L_b);
  EXPECT_TRUE(tracker.track({}, {}).lost);
  EXPECT_FALSE(tracker.last().everTracked);
  tracker.track(left, {});
  std::vector<TagDetection> predicted;
  tracker.predictTags(0, predicted);
  EXPECT_EQ(predicted.size(), left.size()) << "every board tag is in view at this pose";
  const auto& res = tracker.track({}, {});
  EXPECT_EQ(res.mode, TrackingMode::Lost);
  EXPECT_TRUE(res.lost);
  tracker.predictTags(0, predicted);
  EXPECT_TRUE(predicted.empty()) << "no prediction while lost";
  EXPECT_TRUE(res.everTracked);
  EXPECT_LT((res.T_camL_board.translation() - T_L_b.translation()).norm(), 1e-6);
  // Tags that are not on the board are ignored, not tracked.
  std::vector<TagDetection> stranger = {left.front()};
  stranger.front().id = 99;
  EXPECT_EQ(tracker.track(stranger, {}).mode, TrackingMode::Lost);
}

TEST(Tracking, OneBadCornerDoesNotDragThePose) {
  Fixture f = loadFixture();
  const Eigen::Isometry3d T_L_b = viewPose(0.6);
  auto left = project(f.board, f.calib.left, T_L_b);
  auto right = project(f.board, f.calib.right, f.calib.T_camR_camL() * T_L_b);
  left[1].cornersPx[2] += Eigen::Vector2d(25, -18);  // a corner pulled by the glove's edge
  tracking::StereoTracker robust(f.board, f.calib);
  tracking::StereoTracker plain(f.board, f.calib, {.refine = true, .lm = {.maxIterations = 30, .huberPx = 0}});
  const double robustErr = (robust.track(left, right).T_camL_board.translation() - T_L_b.translation()).norm();
  const double plainErr = (plain.track(left, right).T_camL_board.translation() - T_L_b.translation()).norm();
  EXPECT_LT(robustErr, 0.5e-3);
  EXPECT_LT(robustErr, plainErr);
}

TEST(Tracking, PoseFromRenderedSimFrames) {
  const ParamNode config = test::loadDefaultConfig();
  Fixture f = loadFixture();
  DeviceRegistry registry;
  sim::registerSimCameras(registry);
  RigContext context;
  auto cam = registry.create<StereoCamera>({"camera", *config.atPath({"rig", "devices", "camera"}).value(), test::withRunConfig(context, config)});
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE((*cam)->start());
  auto detector = tracking::AprilTagDetector::create({});
  ASSERT_TRUE(detector);
  tracking::StereoTracker tracker(f.board, (*cam)->calibration());
  cv::Mat gray[2];
  for (int i = 0; i < 6; ++i) {
    auto lease = (*cam)->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    std::vector<TagDetection> found[2];
    const ImageView* eyes[2] = {&(*lease)->left, &(*lease)->right};
    for (int e = 0; e < 2; ++e) {
      cv::cvtColor(toMat(*eyes[e]), gray[e], cv::COLOR_BGR2GRAY);
      auto d = (*detector)->detect(toView(gray[e], PixelFormat::Gray8));
      ASSERT_TRUE(d);
      found[e] = **d;
    }
    const auto& res = tracker.track(found[0], found[1]);
    const Eigen::Isometry3d& truth = (*lease)->truth->left.T_cam_board;
    ASSERT_EQ(res.mode, TrackingMode::Stereo);
    EXPECT_NEAR(truth.translation().norm(), 0.55, 0.1);  // the scenario's viewing distance
    EXPECT_LT((res.T_camL_board.translation() - truth.translation()).norm(), 2e-3) << "frame " << i;
    EXPECT_LT(rotationErrorDeg(res.T_camL_board, truth), 0.2) << "frame " << i;
    // The pose predicts where each tag is, through the lens, in both eyes - to a few
    // pixels (the pose is within 2 mm), well inside the ROI margin of >= 16 px.
    for (int e = 0; e < 2; ++e) {
      std::vector<TagDetection> predicted;
      tracker.predictTags(e, predicted);
      for (const TagDetection& d : found[e]) {
        auto it = std::find_if(predicted.begin(), predicted.end(), [&](const TagDetection& p) { return p.id == d.id; });
        ASSERT_NE(it, predicted.end()) << "tag " << d.id << " eye " << e;
        for (int c = 0; c < 4; ++c) EXPECT_LT((it->cornersPx[c] - d.cornersPx[c]).norm(), 3.0);
      }
    }
    for (int skip = 0; skip < 20; ++skip) ASSERT_TRUE((*cam)->acquire(1'000'000'000));
  }
}

TEST(Tracking, MalformedBoardNamesTheKey) {
  auto yaml = config::parseYaml("family: tag36h11\ntags:\n  - {id: 3, size: -0.05, position: [0, 0, 0]}\n", "board.yaml");
  ASSERT_TRUE(yaml);
  auto board = product::Board::parse(*yaml);
  ASSERT_FALSE(board);
  EXPECT_NE(board.error().message.find("board.yaml:3: tags[0].size: must be > 0"), std::string::npos) << board.error().message;
  auto dup = config::parseYaml("tags:\n  - {id: 3, size: 0.05, position: [0, 0, 0]}\n  - {id: 3, size: 0.05, position: [1, 0, 0]}\n", "b.yaml");
  EXPECT_NE(product::Board::parse(*dup).error().message.find("used twice"), std::string::npos);
  auto typo = config::parseYaml("tags:\n  - {id: 3, sise: 0.05, position: [0, 0, 0]}\n", "b.yaml");
  EXPECT_NE(product::Board::parse(*typo).error().message.find("unknown key 'sise'"), std::string::npos);
}

}  // namespace
}  // namespace imp

namespace imp {
namespace {

// The default config's simulated stereo camera, started.
Result<std::unique_ptr<StereoCamera>> startSimCamera() {
  const ParamNode config = test::loadDefaultConfig();
  DeviceRegistry registry;
  sim::registerSimCameras(registry);
  RigContext context;
  auto cam = registry.create<StereoCamera>({"camera", *config.atPath({"rig", "devices", "camera"}).value(), test::withRunConfig(context, config)});
  if (!cam) return std::unexpected(cam.error());
  if (auto s = (*cam)->start(); !s) return std::unexpected(s.error());
  return cam;
}

// The grey left image of the default sim camera's first frame (empty on failure).
cv::Mat firstLeftGray() {
  cv::Mat gray;
  auto cam = startSimCamera();
  if (!cam) return gray;
  auto lease = (*cam)->acquire(1'000'000'000);
  if (lease) cv::cvtColor(toMat((*lease)->left), gray, cv::COLOR_BGR2GRAY);
  return gray;
}

// ROI tracking finds what the full-frame search finds, with the same corners, and
// falls back to the full frame when a tag it followed is gone.
TEST(RoiTagDetector, MatchesFullFrameDetectionOnSimFrames) {
  auto cam = startSimCamera();
  ASSERT_TRUE(cam);
  auto full = tracking::AprilTagDetector::create({});
  auto roi = tracking::RoiTagDetector::create({}, {.marginFraction = 0.6, .marginMinPx = 16, .fullFrameEvery = 0});
  ASSERT_TRUE(full && roi);
  cv::Mat gray;
  double errFull = 0, errRoi = 0;
  for (int i = 0; i < 12; ++i) {
    auto lease = (*cam)->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    cv::cvtColor(toMat((*lease)->left), gray, cv::COLOR_BGR2GRAY);
    const ImageView view = toView(gray, PixelFormat::Gray8);
    const std::vector<TagDetection> expected = **(*full)->detect(view);
    const std::vector<TagDetection> got = **(*roi)->detect(view);
    ASSERT_EQ(got.size(), expected.size()) << "frame " << i;
    for (const TagDetection& e : expected) {
      auto it = std::find_if(got.begin(), got.end(), [&](const TagDetection& g) { return g.id == e.id; });
      ASSERT_NE(it, got.end()) << "tag " << e.id;
      // Same detector, same pixels, but a region's border changes the quad fit a little.
      for (int c = 0; c < 4; ++c) EXPECT_LT((it->cornersPx[c] - e.cornersPx[c]).norm(), 0.2);
      for (const TagTruth& t : (*lease)->truth->left.tags) {
        if (t.id != e.id || t.occluded) continue;
        for (int c = 0; c < 4; ++c) {
          errFull += (e.cornersPx[c] - t.cornersPx[c]).norm();
          errRoi += (it->cornersPx[c] - t.cornersPx[c]).norm();
        }
      }
    }
  }
  EXPECT_LT(errRoi, errFull * 1.1);  // no loss of corner accuracy against ground truth
  EXPECT_EQ((*roi)->stats().fullFrames, 1u + (*roi)->stats().fallbacks);  // the first frame, then ROIs
  EXPECT_GE((*roi)->stats().roiFrames, 9u);
  // A blank image: every followed tag is missing, so it searches the full frame and finds none.
  gray.setTo(128);
  const auto fallbacks = (*roi)->stats().fallbacks;
  EXPECT_TRUE((**(*roi)->detect(toView(gray, PixelFormat::Gray8))).empty());
  EXPECT_EQ((*roi)->stats().fallbacks, fallbacks + 1);
}

// Without the full-frame search (the frame loop's deadline) the tiles find every tag
// the full search finds, one tile per frame, and the regions keep them after that.
TEST(RoiTagDetector, TileScanFindsTheTagsWithoutAFullFrameSearch) {
  auto cam = startSimCamera();
  ASSERT_TRUE(cam);
  auto full = tracking::AprilTagDetector::create({});
  tracking::RoiSettings settings;
  auto roi = tracking::RoiTagDetector::create({}, settings);
  ASSERT_TRUE(full && roi);
  auto lease = (*cam)->acquire(1'000'000'000);
  ASSERT_TRUE(lease);
  cv::Mat gray;
  cv::cvtColor(toMat((*lease)->left), gray, cv::COLOR_BGR2GRAY);
  const ImageView view = toView(gray, PixelFormat::Gray8);
  const std::vector<TagDetection> expected = **(*full)->detect(view);
  ASSERT_GE(expected.size(), 4u);
  std::size_t found = 0, searched = 0;
  const int tiles = settings.acquireCols * settings.acquireRows + settings.scanCols * settings.scanRows;
  for (int i = 0; i < tiles; ++i) {
    found = (**(*roi)->detect(view, false)).size();
    searched = std::max(searched, (*roi)->searchedPixels());
  }
  EXPECT_EQ(found, expected.size()) << "after one pass over the coarse and the fine tiles";
  EXPECT_EQ((*roi)->stats().fullFrames, 0u);
  EXPECT_EQ((*roi)->stats().tilesScanned, static_cast<std::uint64_t>(tiles));
  EXPECT_LT(searched, static_cast<std::size_t>(gray.total()) * 6 / 10) << "never near a full frame per call";
}

// `search: tiles`: where the whole frame may be searched, it is only to acquire - not
// periodically, not for a lost tag; a tile takes each periodic search's place, and the
// regions and tiles keep every tag.
TEST(RoiTagDetector, TileSearchNeverSearchesTheWholeFrame) {
  cv::Mat gray = firstLeftGray();
  ASSERT_FALSE(gray.empty());
  const ImageView view = toView(gray, PixelFormat::Gray8);
  auto full = tracking::AprilTagDetector::create({});
  ASSERT_TRUE(full);
  const std::size_t all = (**(*full)->detect(view)).size();
  tracking::RoiSettings settings;
  settings.fullFrameEvery = 3;
  settings.tileSearch = true;
  auto roi = tracking::RoiTagDetector::create({}, settings);
  ASSERT_TRUE(roi);
  const int fine = settings.scanCols * settings.scanRows;
  const int calls = 1 + fine * settings.fullFrameEvery;
  std::size_t found = (**(*roi)->detect(view, true)).size(), searched = 0;
  for (int i = 1; i < calls; ++i) {
    found = (**(*roi)->detect(view, true)).size();
    searched = std::max(searched, (*roi)->searchedPixels());
  }
  EXPECT_EQ(found, all);
  EXPECT_EQ((*roi)->stats().fullFrames, 1u) << "the first call, to acquire";
  // Then a tile per periodic search, and never near a full frame.
  EXPECT_NEAR(static_cast<double>((*roi)->stats().tilesScanned), (calls - 1) / settings.fullFrameEvery, 1.0);
  EXPECT_LT(searched, static_cast<std::size_t>(gray.total()) * 6 / 10);
  gray.setTo(128);  // every followed tag gone at once: no fallback to the whole frame
  EXPECT_TRUE((**(*roi)->detect(view, true)).empty());
  EXPECT_EQ((*roi)->stats().fullFrames, 1u);
  EXPECT_EQ((*roi)->stats().fallbacks, 0u);
  EXPECT_EQ((*roi)->stats().fullFramesDeferred, 0u) << "nothing was deferred: the caller allowed it";
}

// A tag the hand covered when the frame was searched is found the frame it is
// uncovered, in its predicted box, without a full search.
TEST(RoiTagDetector, ExpectedTagsAreSearchedWhereTheyShouldBe) {
  cv::Mat gray = firstLeftGray();
  ASSERT_FALSE(gray.empty());
  auto full = tracking::AprilTagDetector::create({});
  ASSERT_TRUE(full);
  const std::vector<TagDetection> all = **(*full)->detect(toView(gray, PixelFormat::Gray8));
  ASSERT_GE(all.size(), 4u);
  const TagDetection& hidden = all.front();
  cv::Mat covered = gray.clone();
  std::vector<cv::Point> quad;
  for (const auto& c : hidden.cornersPx) quad.emplace_back(static_cast<int>(c.x()), static_cast<int>(c.y()));
  cv::fillConvexPoly(covered, quad, cv::Scalar(128));
  for (bool withExpected : {false, true}) {
    auto roi = tracking::RoiTagDetector::create({}, {.fullFrameEvery = 0});
    ASSERT_TRUE(roi);
    const auto first = **(*roi)->detect(toView(covered, PixelFormat::Gray8));
    ASSERT_TRUE(std::none_of(first.begin(), first.end(), [&](const TagDetection& d) { return d.id == hidden.id; }));
    const auto next = **(*roi)->detect(toView(gray, PixelFormat::Gray8), true, true,
                                       withExpected ? std::span(all) : std::span<const TagDetection>());
    const bool found = std::any_of(next.begin(), next.end(), [&](const TagDetection& d) { return d.id == hidden.id; });
    EXPECT_EQ(found, withExpected) << (withExpected ? "searched in its predicted box" : "nobody looked there");
    EXPECT_EQ((*roi)->stats().fullFrames, 1u) << "only the first frame was searched whole";
  }
}

// The contrast floor (min_white_black_diff 20, libapriltag's own is 5) skips the noise
// but no tag of the sim frames, with the same corners; a faint tag below it is skipped.
TEST(AprilTagDetector, ContrastFloorKeepsTheTagsAndSkipsFaintOnes) {
  auto cam = startSimCamera();
  ASSERT_TRUE(cam);
  auto floor20 = tracking::AprilTagDetector::create({});
  auto floor5 = tracking::AprilTagDetector::create({.minWhiteBlackDiff = 5});
  ASSERT_TRUE(floor20 && floor5);
  auto lease = (*cam)->acquire(1'000'000'000);
  ASSERT_TRUE(lease);
  cv::Mat gray;
  cv::cvtColor(toMat((*lease)->left), gray, cv::COLOR_BGR2GRAY);
  const std::vector<TagDetection> a = **(*floor20)->detect(toView(gray, PixelFormat::Gray8));
  const std::vector<TagDetection> b = **(*floor5)->detect(toView(gray, PixelFormat::Gray8));
  ASSERT_GE(a.size(), 4u);
  ASSERT_EQ(a.size(), b.size());
  for (const TagDetection& t : a) {
    auto it = std::find_if(b.begin(), b.end(), [&](const TagDetection& o) { return o.id == t.id; });
    ASSERT_NE(it, b.end()) << "tag " << t.id;
    for (int c = 0; c < 4; ++c) EXPECT_LT((it->cornersPx[c] - t.cornersPx[c]).norm(), 0.05);
  }
  // The same frame at 6 % of its contrast: a tag's black and white now differ by ~12 grey levels.
  cv::Mat faint;
  gray.convertTo(faint, CV_8U, 0.06, 120);
  EXPECT_TRUE((**(*floor20)->detect(toView(faint, PixelFormat::Gray8))).empty());
  EXPECT_FALSE((**(*floor5)->detect(toView(faint, PixelFormat::Gray8))).empty());
}

}  // namespace
}  // namespace imp
