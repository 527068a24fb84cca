#include "runtime/vhmr/eye_masks.hpp"

#include <opencv2/imgproc.hpp>

#include "runtime/core/lens_model.hpp"
#include "runtime/vhmr/hand_shift.hpp"
#include "runtime/vhmr/mask_algebra.hpp"

namespace imp::vhmr {
namespace {

bool kept(const cv::Mat& m, cv::Size size) { return m.size() == size && m.type() == CV_8U && m.isContinuous(); }

// `m` at `size`: kept from the last frame, with 0 over `dirty`; new, all 0.
void keepZeroed(cv::Mat& m, cv::Size size, const cv::Rect& dirty) {
  if (kept(m, size)) {
    if (!dirty.empty()) m(dirty & cv::Rect({}, size)).setTo(0);
    return;
  }
  m.create(size, CV_8U);
  m.setTo(0);
}

// 0 over `last` less `now` (up to four strips): what `now` is about to overwrite is not
// cleared first.
void zeroOutside(cv::Mat& m, const cv::Rect& last, const cv::Rect& now) {
  const cv::Rect both = last & now;
  if (both.empty()) {
    if (!last.empty()) m(last).setTo(0);
    return;
  }
  const int lastBottom = last.y + last.height, bothBottom = both.y + both.height;
  const cv::Rect strips[] = {{last.x, last.y, last.width, both.y - last.y},
                             {last.x, bothBottom, last.width, lastBottom - bothBottom},
                             {last.x, both.y, both.x - last.x, both.height},
                             {both.x + both.width, both.y, last.x + last.width - both.x - both.width, both.height}};
  for (const cv::Rect& r : strips)
    if (!r.empty()) m(r).setTo(0);
}

cv::Mat within(const cv::Mat& m, const cv::Rect& r) { return m.empty() ? cv::Mat() : m(r); }

}  // namespace

void EyeMasker::keepMasks(EyeMasks& out, cv::Size size, bool hasTool, bool hasHand) {
  const EyeMasks::Extents& was = out.extents;
  keepZeroed(out.device, size, was.device);
  for (cv::Mat* m : {&out.handle, &out.notHandle}) hasTool ? keepZeroed(*m, size, was.tool) : m->release();
  hasHand ? keepZeroed(out.correctedHand, size, was.correctedHand) : out.correctedHand.release();
  hasHand ? keepZeroed(out.grownHand, size, was.grownHand) : out.grownHand.release();
  // The results: a kept one is cleared by combine(), over what this frame does not write.
  auto result = [&](cv::Mat& m, bool present) { present ? keepZeroed(m, size, {}) : m.release(); };
  result(out.virtualGraphics, hasTool);
  result(out.handFront, hasHand);
  result(out.overlay, hasTool || hasHand);
  result(out.removal, true);
  result(out.repaint, true);
}

// A square kernel, which OpenCV runs as two cheap 1-D passes.
cv::Rect EyeMasker::growHand(const cv::Mat& hand, const cv::Rect& box, cv::Mat& grown) const {
  const int m = handMarginPx_;
  const cv::Rect around = (box + cv::Point(-m, -m) + cv::Size(2 * m, 2 * m)) & cv::Rect(0, 0, hand.cols, hand.rows);
  cv::Mat target = grown(around);
  if (m == 0) {
    hand(around).copyTo(target);
  } else {
    cv::dilate(hand(around), target, cv::getStructuringElement(cv::MORPH_RECT, {2 * m + 1, 2 * m + 1}), {-1, -1}, 1,
               cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  return around;
}

void EyeMasker::combine(EyeMasks& out, const cv::Rect& lastWork) {
  const cv::Rect& w = out.extents.work;
  for (cv::Mat* m : {&out.virtualGraphics, &out.handFront, &out.removal, &out.overlay, &out.repaint})
    if (!m->empty()) zeroOutside(*m, lastWork, w);
  if (w.empty()) return;  // nothing anywhere: every mask is 0
  cv::Mat handFront = within(out.handFront, w), removal = out.removal(w), overlay = within(out.overlay, w),
          repaint = out.repaint(w);
  if (!out.virtualGraphics.empty()) {
    cv::Mat vg = out.virtualGraphics(w);
    cv::bitwise_or(out.handle(w), out.notHandle(w), vg);
  }
  if (!handFront.empty()) handInFront(out.correctedHand(w), within(out.notHandle, w), handFront);
  removalMask(out.device(w), within(out.grownHand, w), removal);
  if (!overlay.empty()) overlayMask(within(out.virtualGraphics, w), handFront, overlay);
  repaintMask(removal, overlay, repaint);
}

void EyeMasker::build(const CameraIntrinsics& intr, const Eigen::Isometry3d& T_cam_board, const cv::Mat& hand,
                      const HapticSample& sample, EyeMasks& out) const {
  const cv::Size size(intr.width, intr.height);
  const bool hasTool = sample.valid && tool_.present, hasHand = !hand.empty();
  const cv::Rect lastWork = out.extents.work & cv::Rect({}, size);  // an eye of another size: masks all new
  keepMasks(out, size, hasTool, hasHand);
  out.hand = hand;  // shared, not copied: the masks live for this frame, as the hand mask does
  const Eigen::Isometry3d T_cam_base = T_cam_board * device_.model().T_board_base;
  out.T_cam_tool = T_cam_base * sample.T_base_virtualTool();
  const Eigen::Isometry3d T_cam_physical = T_cam_base * sample.T_base_tool;
  // S's origin is the physical tool, its tip the virtual one (6.6.2).
  const Eigen::Vector3d separationCam = T_cam_base.linear() * sample.separation;
  out.shiftPx = sample.valid ? projectSeparation(intr, T_cam_physical.translation(), separationCam)
                             : Eigen::Vector2d::Zero();
  const Eigen::Vector3d handleMid = (tool_.handle.from + tool_.handle.to) / 2;
  out.physicalHandlePx = calibration::projectDistorted(intr, T_cam_physical * handleMid);
  out.virtualHandlePx = calibration::projectDistorted(intr, out.T_cam_tool * handleMid);

  EyeMasks::Extents& ext = out.extents;
  ext = {};
  ext.device = device_.stamp(intr, T_cam_board, sample, out.device);
  if (hasTool) ext.tool = stampToolMasks(tool_, intr, out.T_cam_tool, out.handle, out.notHandle);
  out.handBox = hasHand ? cv::boundingRect(hand) : cv::Rect();
  if (!out.handBox.empty()) {
    ext.correctedHand = shiftMaskWithin(hand, out.handBox, wholePixels(out.shiftPx), out.correctedHand);
    ext.grownHand = growHand(hand, out.handBox, out.grownHand);
  }
  ext.work = ext.device;
  for (const cv::Rect& r : {ext.tool, ext.correctedHand, ext.grownHand}) ext.work |= r;
  combine(out, lastWork);
}

}  // namespace imp::vhmr
