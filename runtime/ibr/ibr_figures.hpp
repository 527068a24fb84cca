#pragma once
// What people look at of an image-based background: the capture preview of Fig. 6.1
// (live view, IBR reconstruction, camera blend field side by side) and the difference
// image of Fig. 3.6 (per-channel absolute difference, inverted grey - white is no
// difference - and contrast-enhanced with the blend field overlaid), and the PSNR that
// sums them up.
#include <opencv2/core.hpp>
#include <string>

namespace imp::ibr {

// PSNR (dB) of two BGR images over the pixels where `mask` is set (all when empty);
// +inf for identical pixels, NaN when the mask selects nothing.
double psnr(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask = {});

// An RGBA read-back (IbrRenderer::render) as BGR, and its coverage (alpha == 255) as a mask.
cv::Mat rgbaToBgr(const cv::Mat& rgba);
cv::Mat fullCoverage(const cv::Mat& rgba);

// live | IBR | blend field, each at half size, captioned; the IBR and the blend field
// are RGBA read-backs (where nothing was drawn they show the live view dimmed).
cv::Mat previewSheet(const cv::Mat& liveBgr, const cv::Mat& ibrRgba, const cv::Mat& blendRgba,
                     const std::string& caption);

// Fig. 3.6: truth | IBR over the top row; the inverted grey difference | enhanced
// difference with the blend field overlaid under it.
cv::Mat differenceFigure(const cv::Mat& truthBgr, const cv::Mat& ibrRgba, const cv::Mat& blendRgba,
                         const std::string& caption);

}  // namespace imp::ibr
