#include "runtime/vhmr/mask_algebra.hpp"

namespace imp::vhmr {
namespace {

// a ∪ b where either may be empty; both empty leaves `out` empty (nothing to remove).
void unite(const cv::Mat& a, const cv::Mat& b, cv::Mat& out) {
  if (a.empty() && b.empty()) {
    out.release();
    return;
  }
  if (a.empty()) {
    b.copyTo(out);
  } else if (b.empty()) {
    a.copyTo(out);
  } else {
    CV_Assert(a.size() == b.size() && a.type() == CV_8U && b.type() == CV_8U);
    cv::bitwise_or(a, b, out);
  }
}

void subtract(const cv::Mat& a, const cv::Mat& b, cv::Mat& out) {
  if (a.empty()) {
    out.release();
    return;
  }
  if (b.empty()) {
    a.copyTo(out);
    return;
  }
  CV_Assert(a.size() == b.size() && a.type() == CV_8U && b.type() == CV_8U);
  cv::subtract(a, b, out);  // 0/255 masks, saturating: a and not b in one pass, no temporary
}

}  // namespace

void removalMask(const cv::Mat& device, const cv::Mat& hand, cv::Mat& out) { unite(device, hand, out); }
void overlayMask(const cv::Mat& virtualGraphics, const cv::Mat& correctedHand, cv::Mat& out) {
  unite(virtualGraphics, correctedHand, out);
}
void repaintMask(const cv::Mat& removal, const cv::Mat& overlay, cv::Mat& out) { subtract(removal, overlay, out); }
void handInFront(const cv::Mat& correctedHand, const cv::Mat& toolNotHandle, cv::Mat& out) {
  subtract(correctedHand, toolNotHandle, out);
}

}  // namespace imp::vhmr
