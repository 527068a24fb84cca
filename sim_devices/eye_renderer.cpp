#include "sim_devices/eye_renderer.hpp"

#include <apriltag.h>
#include <tag16h5.h>
#include <tag25h9.h>
#include <tag36h11.h>

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/core/lens_model.hpp"
#include "runtime/core/image_mat.hpp"

namespace imp::sim {
namespace {

constexpr double kNearM = 0.02;       // nothing nearer than this to the lens is drawn
constexpr int kTagUpscale = 8;        // bitmap cells -> pixels before warping
// Mask canvas values: the glove is the hand; the sleeve only occludes.
constexpr int kGloveMask = 255, kSleeveMask = 100;
constexpr int kShiftBits = kCanvasShiftBits;
constexpr int kDeviceMask = 255;
constexpr int kHalfCoverage = 127;  // a pixel is the device's when the device covers half of it
const cv::Scalar kSleeveColour(90, 70, 60);

double shade(const Eigen::Vector3d& normalBoard) { return lambertShade(normalBoard); }
cv::Scalar bgr(const Rgb& rgb, double gain = 1.0) { return bgrScalar(rgb, gain); }
cv::Point shifted(const cv::Point2d& p) { return canvasFixed(p); }

apriltag_family_t* createFamily(const std::string& name) {
  if (name == "tag25h9") return tag25h9_create();
  if (name == "tag16h5") return tag16h5_create();
  return tag36h11_create();
}

void destroyFamily(const std::string& name, apriltag_family_t* f) {
  if (name == "tag25h9") return tag25h9_destroy(f);
  if (name == "tag16h5") return tag16h5_destroy(f);
  tag36h11_destroy(f);
}

}  // namespace

struct EyeRenderer::Canvas {
  cv::Mat& bgr;
  cv::Mat& mask;
  cv::Mat* device;  // null: no silhouette is kept
};

EyeRenderer::EyeRenderer(const Scene& scene, const CameraIntrinsics& intrinsics,
                         const RenderSettings& settings)
    : scene_(scene), intr_(intrinsics), settings_(settings) {
  settings_.supersample = std::clamp(settings_.supersample, 1, 4);
  buildDistortionMap();
  apriltag_family_t* family = createFamily(scene.family);
  tagWidthAtBorder_ = family->width_at_border;
  tagTotalCells_ = family->total_width;
  tagBorderCells_ = (tagTotalCells_ - tagWidthAtBorder_) / 2;
  for (const SceneTag& tag : scene.tags) {
    image_u8_t* im = apriltag_to_image(family, tag.id % static_cast<int>(family->ncodes));
    cv::Mat gray(im->height, im->width, CV_8U, im->buf, im->stride);
    cv::Mat big, colour;
    cv::resize(gray, big, {}, kTagUpscale, kTagUpscale, cv::INTER_NEAREST);
    const double s = shade(tag.T_board_tag.linear().col(2));
    big.convertTo(big, CV_8U, (235.0 - 25.0) / 255.0 * s, 25.0 * s);
    cv::cvtColor(big, colour, cv::COLOR_GRAY2BGR);
    tagBitmaps_[tag.id] = colour;
    image_u8_destroy(im);
  }
  destroyFamily(scene.family, family);
}

// The output image is distorted; the canvas is an ideal pinhole image with a margin
// wide enough that every output pixel maps inside it.
void EyeRenderer::buildDistortionMap() {
  const int w = intr_.width, h = intr_.height, s = settings_.supersample;
  cv::Mat K, D;
  K = cv::Mat(cv::Mat(3, 3, CV_64F, const_cast<double*>(intr_.K.data())).t());
  cv::Mat(5, 1, CV_64F, const_cast<double*>(intr_.distortion.data())).copyTo(D);
  const bool distorted = intr_.distortion.cwiseAbs().maxCoeff() > 0;
  std::vector<cv::Point2f> pixels, ideal;
  pixels.reserve(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
  if (distorted)
    cv::undistortPoints(pixels, ideal, K, D, cv::noArray(), K,
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-6));
  else
    ideal = pixels;
  float minX = 0, minY = 0, maxX = static_cast<float>(w - 1), maxY = static_cast<float>(h - 1);
  for (const auto& p : ideal) {
    minX = std::min(minX, p.x), maxX = std::max(maxX, p.x);
    minY = std::min(minY, p.y), maxY = std::max(maxY, p.y);
  }
  const int mx = std::min(w / 2, static_cast<int>(std::ceil(std::max(-minX, maxX - (w - 1)))) + 2);
  const int my = std::min(h / 2, static_cast<int>(std::ceil(std::max(-minY, maxY - (h - 1)))) + 2);
  idealSize_ = cv::Size(w + 2 * mx, h + 2 * my);
  // Canvas pixel centres: ideal coordinate x sits at s*x + (s-1)/2 (area averaging).
  canvasK_ = intr_.K;
  canvasK_(0, 2) += mx;
  canvasK_(1, 2) += my;
  canvasK_.row(0) *= s;
  canvasK_.row(1) *= s;
  canvasK_(0, 2) += (s - 1) / 2.0;
  canvasK_(1, 2) += (s - 1) / 2.0;
  cv::Mat mapX(h, w, CV_32F), mapY(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const cv::Point2f& p = ideal[static_cast<std::size_t>(y) * w + x];
      mapX.at<float>(y, x) = p.x + mx;
      mapY.at<float>(y, x) = p.y + my;
    }
  cv::convertMaps(mapX, mapY, mapA_, mapB_, CV_16SC2);
}

cv::Point2d EyeRenderer::toCanvas(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = canvasK_ * p;
  return {q.x() / q.z(), q.y() / q.z()};
}

void EyeRenderer::render(double t, const Eigen::Isometry3d& T_world_cam, const ArmPose* arm, EyeTargets out,
                         EyeTruth& truth, cv::RNG& rng) {
  const int s = settings_.supersample;
  const Eigen::Isometry3d T_cam_world = T_world_cam.inverse();
  canvasBgr_.create(idealSize_.height * s, idealSize_.width * s, CV_8UC3);
  canvasMask_.create(canvasBgr_.size(), CV_8U);
  const bool device = out.deviceMask != nullptr && scene_.arm.present;
  if (device) canvasDevice_.create(canvasBgr_.size(), CV_8U);
  Canvas canvas{canvasBgr_, canvasMask_, device ? &canvasDevice_ : nullptr};
  drawBackdrop(T_cam_world, canvasBgr_);
  if (out.background != nullptr) canvasBgr_.copyTo(backdrop_);  // the no-device view starts from it
  drawSolidsAndHand(t, T_cam_world, arm, canvas);
  develop(out.bgr);
  developMask(canvasMask_, out.handMask, 0);
  if (device) {
    developMask(canvasDevice_, *out.deviceMask, 0);
    cv::threshold(*out.deviceMask, *out.deviceMask, kHalfCoverage, kDeviceMask, cv::THRESH_BINARY);
  } else if (out.deviceMask != nullptr) {
    out.deviceMask->setTo(0);
  }
  if (settings_.noiseSigma > 0) {
    noise_.create(out.bgr.size(), CV_16SC3);
    rng.fill(noise_, cv::RNG::NORMAL, 0.0, settings_.noiseSigma);
    cv::add(out.bgr, noise_, out.bgr, cv::noArray(), CV_8U);
  }
  if (out.background != nullptr) {  // the same view without the device, the same noise
    Canvas bare{canvasBgr_, canvasMask_, nullptr};
    backdrop_.copyTo(canvasBgr_);
    drawSolidsAndHand(t, T_cam_world, nullptr, bare);  // no device, no hand on it
    develop(*out.background);
    if (settings_.noiseSigma > 0) cv::add(*out.background, noise_, *out.background, cv::noArray(), CV_8U);
    truth.background = toView(*out.background, PixelFormat::Bgr8);
  } else {
    truth.background = {};
  }
  truth.deviceMask = device ? toView(*out.deviceMask, PixelFormat::Gray8) : ImageView{};
  fillTruth(t, T_cam_world, out.handMask, truth);  // reads the sleeve too, for occlusion
  cv::threshold(out.handMask, out.handMask, (kGloveMask + kSleeveMask) / 2, 255, cv::THRESH_BINARY);
}

// Supersampled canvas -> averaged, blurred, lens-distorted, exposed image.
void EyeRenderer::develop(cv::Mat& out) {
  if (settings_.supersample > 1)
    cv::resize(canvasBgr_, idealBgr_, idealSize_, 0, 0, cv::INTER_AREA);
  else
    canvasBgr_.copyTo(idealBgr_);
  if (settings_.blurSigma > 0) cv::GaussianBlur(idealBgr_, idealBgr_, {0, 0}, settings_.blurSigma);
  cv::remap(idealBgr_, out, mapA_, mapB_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  if (settings_.exposure != 1.0) out.convertTo(out, CV_8U, settings_.exposure);
}

void EyeRenderer::developMask(const cv::Mat& canvasMask, cv::Mat& out, int borderValue) {
  if (settings_.supersample > 1)
    cv::resize(canvasMask, idealMask_, idealSize_, 0, 0, cv::INTER_AREA);
  else
    canvasMask.copyTo(idealMask_);
  cv::remap(idealMask_, out, mapA_, mapB_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(borderValue));
}

// What lies flat on the desk and the wall behind it: drawn before, and behind, any solid.
void EyeRenderer::drawBackdrop(const Eigen::Isometry3d& T_cam_world, cv::Mat& canvas) const {
  const bool room = scene_.background.present;
  canvas.setTo(room ? bgr(scene_.background.floorColor, shade(Eigen::Vector3d::UnitZ()))
                    : bgr(scene_.deskColor, shade(Eigen::Vector3d::UnitZ())));
  if (room) {
    CanvasPainter painter(canvasK_, kNearM, canvas, nullptr);
    paintDeskAndWall(scene_.background, T_cam_world, painter);
  }
  for (const SceneTag& tag : scene_.tags)
    if (!tag.onPrototype) drawTag(tag, T_cam_world, canvas);
  if (scene_.chessboard.present) drawChessboard(T_cam_world, canvas);
}

void EyeRenderer::drawSolidsAndHand(double t, const Eigen::Isometry3d& T_cam_world, const ArmPose* arm,
                                    Canvas& canvas) {
  canvas.mask.setTo(0);
  if (canvas.device != nullptr) canvas.device->setTo(0);
  CanvasPainter painter(canvasK_, kNearM, canvas.bgr, canvas.device);
  sortSolids(scene_, arm, T_cam_world, solids_);
  for (const Solid& solid : solids_) {
    painter.setLabel(solid.kind == Solid::Kind::ArmPart ? kDeviceMask : 0);
    if (solid.kind == Solid::Kind::Box) paintBox(scene_.background.boxes[static_cast<std::size_t>(solid.index)], T_cam_world, painter);
    if (solid.kind == Solid::Kind::ArmPart) paintArmPart(scene_.arm, *arm, solid.index, T_cam_world, painter);
    if (solid.kind == Solid::Kind::Prototype) drawPrototype(T_cam_world, painter, canvas.bgr);
  }
  const bool grip = arm != nullptr && scene_.arm.grip.present;
  if (grip) drawGrip(*arm, T_cam_world, canvas);
  if (scene_.hand.present) drawHand(t, T_cam_world, canvas);
  // The hand is in front of the device: nearer the camera than the stylus it holds.
  if ((grip || scene_.hand.present) && canvas.device != nullptr) canvas.device->setTo(0, canvas.mask);
}

// Drawn over every solid, as the pointing hand is: from the participant's seat the hand
// holding the stylus is nearer than the arm behind it and the room. It is the glove,
// and so hand in the mask; the view without the device is drawn without it.
void EyeRenderer::drawGrip(const ArmPose& arm, const Eigen::Isometry3d& T_cam_world, Canvas& canvas) const {
  const SceneGrip& grip = scene_.arm.grip;
  const Eigen::Vector3d stylusUp = -scene_.arm.chain.links.back().end.normalized();
  CanvasPainter painter(canvasK_, kNearM, canvas.bgr, &canvas.mask);
  painter.setLabel(kGloveMask);
  for (const GripPart& part : gripParts(grip, arm.T_board_tip, stylusUp))
    painter.capsule(T_cam_world * part.a, T_cam_world * part.b, part.radius, bgr(grip.color, part.gain));
}

void EyeRenderer::drawTag(const SceneTag& tag, const Eigen::Isometry3d& T_cam_world,
                          cv::Mat& canvas) const {
  const double h = tag.size / 2;
  const double cell = tag.size / tagWidthAtBorder_;
  const double outer = h + tagBorderCells_ * cell;  // half-width including the white border
  const Eigen::Isometry3d T_cam_tag = T_cam_world * tag.T_board_tag;
  if (T_cam_tag.linear().col(2).dot(T_cam_tag.translation()) >= 0) return;  // seen from behind
  // Bitmap coordinates (OpenCV pixel centres) of the bitmap's outer corners and the
  // matching points in the tag frame: top-left, top-right, bottom-right, bottom-left.
  const double e = tagTotalCells_ * kTagUpscale - 0.5;
  const cv::Point2f src[4] = {{-0.5f, -0.5f}, {float(e), -0.5f}, {float(e), float(e)}, {-0.5f, float(e)}};
  const Eigen::Vector3d obj[4] = {{-outer, outer, 0}, {outer, outer, 0}, {outer, -outer, 0}, {-outer, -outer, 0}};
  cv::Point2f dst[4];
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = T_cam_tag * obj[i];
    if (p.z() < kNearM) return;
    const cv::Point2d q = toCanvas(p);
    dst[i] = cv::Point2f(static_cast<float>(q.x), static_cast<float>(q.y));
  }
  cv::Rect roi = cv::boundingRect(std::vector<cv::Point2f>(dst, dst + 4));
  roi.x -= 1, roi.y -= 1, roi.width += 3, roi.height += 3;
  roi &= cv::Rect(0, 0, canvas.cols, canvas.rows);
  if (roi.empty()) return;
  for (auto& d : dst) d -= cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
  const cv::Mat H = cv::getPerspectiveTransform(src, dst);
  cv::Mat target = canvas(roi);
  cv::warpPerspective(tagBitmaps_.at(tag.id), target, H, roi.size(), cv::INTER_LINEAR,
                      cv::BORDER_TRANSPARENT);
}

// White sheet with a one-square margin, then the black squares, each an exact
// sub-pixel polygon on the canvas.
void EyeRenderer::drawChessboard(const Eigen::Isometry3d& T_cam_world, cv::Mat& canvas) const {
  const SceneChessboard& cb = scene_.chessboard;
  const Eigen::Isometry3d T_cam_chess = T_cam_world * cb.T_board_chess;
  const double sq = cb.square;
  auto fill = [&](double x0, double y0, double x1, double y1, const cv::Scalar& colour) {
    std::vector<cv::Point> pts;
    for (const auto& [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) {
      const Eigen::Vector3d c = T_cam_chess * Eigen::Vector3d(x, y, 0);
      if (c.z() < kNearM) return;
      pts.push_back(shifted(toCanvas(c)));
    }
    cv::fillConvexPoly(canvas, pts, colour, cv::LINE_AA, kShiftBits);
  };
  const double s = shade(cb.T_board_chess.linear().col(2));
  fill(-2 * sq, -2 * sq, (cb.cols + 1) * sq, (cb.rows + 1) * sq, cv::Scalar::all(235 * s));
  for (int r = -1; r <= cb.rows - 1; ++r)
    for (int c = -1; c <= cb.cols - 1; ++c)
      if ((r + c) % 2 == 0) fill(c * sq, r * sq, (c + 1) * sq, (r + 1) * sq, cv::Scalar::all(25 * s));
}

// Through the painter, so that the box and its panel cover the device where nearer.
void EyeRenderer::drawPrototype(const Eigen::Isometry3d& T_cam_world, CanvasPainter& painter, cv::Mat& canvas) const {
  const ScenePrototype& proto = scene_.prototype;
  const Eigen::Isometry3d T_cam_proto = T_cam_world * proto.T_board_prototype;
  const Eigen::Vector3d camInProto = T_cam_proto.inverse().translation();
  const double hx = proto.bodySize.x() / 2, hy = proto.bodySize.y() / 2, z0 = -proto.bodySize.z();
  struct Face {
    Eigen::Vector3d normal;
    std::array<Eigen::Vector3d, 4> corners;
  };
  const Face faces[] = {
      {{0, 0, 1}, {{{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}}}},
      {{0, -1, 0}, {{{-hx, -hy, 0}, {hx, -hy, 0}, {hx, -hy, z0}, {-hx, -hy, z0}}}},
      {{0, 1, 0}, {{{-hx, hy, 0}, {hx, hy, 0}, {hx, hy, z0}, {-hx, hy, z0}}}},
      {{-1, 0, 0}, {{{-hx, -hy, 0}, {-hx, hy, 0}, {-hx, hy, z0}, {-hx, -hy, z0}}}},
      {{1, 0, 0}, {{{hx, -hy, 0}, {hx, hy, 0}, {hx, hy, z0}, {hx, -hy, z0}}}},
  };
  std::vector<Eigen::Vector3d> camPts;
  auto fill = [&](const std::vector<Eigen::Vector3d>& protoPts, const cv::Scalar& colour) {
    camPts.clear();
    for (const auto& p : protoPts) camPts.push_back(T_cam_proto * p);
    painter.polygon(camPts, colour);
  };
  for (const Face& f : faces) {
    if ((camInProto - f.corners[0]).dot(f.normal) <= 0) continue;  // back face
    const double s = shade(proto.T_board_prototype.linear() * f.normal);
    fill({f.corners.begin(), f.corners.end()}, bgr(proto.color, s));
  }
  if ((camInProto.z()) <= 0) return;  // the panel faces away
  const double panelShade = shade(proto.T_board_prototype.linear() * Eigen::Vector3d::UnitZ());
  auto outline = [](const SceneControl& c) {
    std::vector<Eigen::Vector3d> pts;
    if (c.shape == SceneControl::Shape::Circle) {
      for (int i = 0; i < 32; ++i) {
        const double a = 2 * M_PI * i / 32;
        pts.emplace_back(c.center.x() + c.size.x() / 2 * std::cos(a),
                         c.center.y() + c.size.x() / 2 * std::sin(a), 0);
      }
    } else {
      const Eigen::Vector2d h = c.size / 2;
      for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
        pts.emplace_back(c.center.x() + sx * h.x(), c.center.y() + sy * h.y(), 0);
    }
    return pts;
  };
  for (const SceneControl& m : proto.marks) fill(outline(m), bgr({70, 78, 74}, panelShade));
  for (const SceneControl& c : proto.controls)
    fill(outline(c), c.isKnob ? bgr({60, 60, 64}, panelShade) : bgr({185, 186, 192}, panelShade));
  for (const SceneTag& tag : scene_.tags)
    if (tag.onPrototype) drawTag(tag, T_cam_world, canvas);
}

// The gloved hand: index finger (extended, §4.2.5), palm, then the sleeve, as
// tapered capsules. Only the glove counts as hand in the mask.
void EyeRenderer::drawHand(double t, const Eigen::Isometry3d& T_cam_world, Canvas& canvas) const {
  const SceneHand& hand = scene_.hand;
  const Eigen::Vector3d tip = scene_.fingertipBoard(t);
  const Eigen::Vector3d d = hand.pointing;
  const Eigen::Vector3d knuckle = tip - d * hand.fingerLength;
  const Eigen::Vector3d wrist = knuckle - d * 0.075;
  // The forearm leaves the wrist backwards and only slightly upwards, so it runs out
  // of the bottom of the view instead of into the lens.
  const Eigen::Vector3d armDir = Eigen::Vector3d(-d.x(), -d.y(), 0.3 * std::abs(d.z())).normalized();
  struct Capsule {
    Eigen::Vector3d a, b;
    double radius;
    cv::Scalar colour;
    bool glove;
  };
  const Capsule parts[] = {
      {wrist, wrist + armDir * 0.30, 0.032, kSleeveColour, false},
      {knuckle - d * 0.012, wrist, hand.palmRadius, bgr(hand.color, 0.82), true},
      {knuckle, tip - d * hand.fingerRadius, hand.fingerRadius, bgr(hand.color, 1.0), true},
  };
  // The glove stamps the hand mask; the sleeve only occludes.
  CanvasPainter painter(canvasK_, kNearM, canvas.bgr, &canvas.mask);
  for (const Capsule& c : parts) {
    painter.setLabel(c.glove ? kGloveMask : kSleeveMask);
    painter.capsule(T_cam_world * c.a, T_cam_world * c.b, c.radius, c.colour);
  }
}

namespace {

// True when the segment from the camera centre to p (camera frame) passes through
// the box [lo, hi] (given in the box's frame by T_box_cam).
bool segmentHitsBox(const Eigen::Isometry3d& T_box_cam, const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi) {
  const Eigen::Vector3d o = T_box_cam.translation();
  const Eigen::Vector3d d = T_box_cam * p - o;
  double t0 = 0, t1 = 1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return t1 < 0.999;  // the hit is in front of p, not p itself lying on the box
}

bool maskNear(const ImageView& mask, const Eigen::Vector2d& p, int radius) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = static_cast<int>(std::lround(p.x())) + dx, y = static_cast<int>(std::lround(p.y())) + dy;
      if (x >= 0 && y >= 0 && x < mask.width && y < mask.height && mask.row(y)[x] >= kSleeveMask / 2) return true;
    }
  return false;
}

}  // namespace

void EyeRenderer::fillTruth(double t, const Eigen::Isometry3d& T_cam_world, cv::Mat& mask,
                            EyeTruth& truth) const {
  const int w = intr_.width, h = intr_.height;
  auto inImage = [&](const Eigen::Vector2d& p) {
    return p.x() >= 0 && p.y() >= 0 && p.x() <= w - 1 && p.y() <= h - 1;
  };
  truth.T_cam_board = T_cam_world;
  truth.T_cam_prototype = T_cam_world * scene_.prototype.T_board_prototype;
  truth.handMask = toView(mask, PixelFormat::Gray8);
  // Occlusion by the box, grown by a few millimetres so that corners touching its
  // silhouette count as covered too.
  const Eigen::Isometry3d T_box_cam = truth.T_cam_prototype.inverse();
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.004);
  const Eigen::Vector3d& size = scene_.prototype.bodySize;
  const Eigen::Vector3d boxLo = Eigen::Vector3d(-size.x() / 2, -size.y() / 2, -size.z()) - margin;
  const Eigen::Vector3d boxHi = Eigen::Vector3d(size.x() / 2, size.y() / 2, 0) + margin;
  truth.tags.resize(scene_.tags.size());
  for (std::size_t i = 0; i < scene_.tags.size(); ++i) {
    const SceneTag& tag = scene_.tags[i];
    TagTruth& out = truth.tags[i];
    const double s = tag.size / 2;
    const Eigen::Vector3d corners[4] = {{-s, -s, 0}, {s, -s, 0}, {s, s, 0}, {-s, s, 0}};
    out.id = tag.id;
    out.inView = true;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d p = T_cam_world * tag.T_board_tag * corners[c];
      out.inView = out.inView && p.z() > kNearM;
      out.cornersPx[c] = p.z() > kNearM ? calibration::projectDistorted(intr_, p) : Eigen::Vector2d::Zero();
      out.inView = out.inView && inImage(out.cornersPx[c]);
      out.occluded = (c > 0 && out.occluded) || (p.z() > kNearM && !tag.onPrototype && scene_.prototype.present &&
                      segmentHitsBox(T_box_cam, p, boxLo, boxHi)) ||
                     maskNear(truth.handMask, out.cornersPx[c], 6) ||
                     (truth.deviceMask.data != nullptr && maskNear(truth.deviceMask, out.cornersPx[c], 6));
    }
    out.sidePx = 0;
    for (int c = 0; c < 4; ++c)
      out.sidePx = std::max(out.sidePx, (out.cornersPx[c] - out.cornersPx[(c + 1) % 4]).norm());
  }
  const Eigen::Vector3d tip = T_cam_world * scene_.fingertipBoard(t);
  truth.fingertipDepthM = tip.z();
  truth.fingertipPx = tip.z() > kNearM ? calibration::projectDistorted(intr_, tip) : Eigen::Vector2d::Zero();
  truth.fingertipInView = scene_.hand.present && tip.z() > kNearM && inImage(truth.fingertipPx);
}

}  // namespace imp::sim
