#pragma once
// The semantic masks of dissertation 6.6.4, Gray8 (0 / 255), all of one size:
//   R = D ∪ H        what must go: the device and the hand where the camera saw it
//   O = VG ∪ CH      what is drawn over the image: virtual graphics and the corrected hand
//   B = R − O        where the background is rebuilt by IBR
// The hand is in R because, once shifted by S (6.6.2), the place it was seen at is
// background again. VG here is what is known of the virtual graphics on the CPU (the
// virtual tool's silhouette); the product's coverage is taken out of B by the depth test
// when it is drawn after the IBR, which gives the same picture.
#include <opencv2/core.hpp>

namespace imp::vhmr {

// R = D ∪ H; either may be empty (none).
void removalMask(const cv::Mat& device, const cv::Mat& hand, cv::Mat& out);
// O = VG ∪ CH; either may be empty.
void overlayMask(const cv::Mat& virtualGraphics, const cv::Mat& correctedHand, cv::Mat& out);
// B = R − (R ∩ O); O may be empty.
void repaintMask(const cv::Mat& removal, const cv::Mat& overlay, cv::Mat& out);

// The hand drawn in front of the virtual tool only where it holds the handle (6.6.1):
// the corrected hand less the tool's parts other than its handle.
void handInFront(const cv::Mat& correctedHand, const cv::Mat& toolNotHandle, cv::Mat& out);

}  // namespace imp::vhmr
