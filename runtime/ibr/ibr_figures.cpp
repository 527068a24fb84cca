#include "runtime/ibr/ibr_figures.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace imp::ibr {
namespace {

// `rgba` over the dimmed live view where it was drawn (by its alpha).
cv::Mat overLive(const cv::Mat& rgba, const cv::Mat& liveBgr) {
  cv::Mat drawn = rgbaToBgr(rgba), alpha, out;
  cv::extractChannel(rgba, alpha, 3);
  cv::Mat dim = liveBgr * 0.35;
  cv::Mat a3;
  cv::cvtColor(alpha, a3, cv::COLOR_GRAY2BGR);
  a3.convertTo(a3, CV_32FC3, 1.0 / 255);
  cv::Mat f1, f2;
  drawn.convertTo(f1, CV_32FC3);
  dim.convertTo(f2, CV_32FC3);
  cv::Mat mixed = f1.mul(a3) + f2.mul(cv::Scalar::all(1.0) - a3);
  mixed.convertTo(out, CV_8UC3);
  return out;
}

cv::Mat captioned(const cv::Mat& image, const std::string& text) {
  cv::Mat out;
  cv::copyMakeBorder(image, out, 22, 0, 0, 0, cv::BORDER_CONSTANT, cv::Scalar(250, 250, 250));
  cv::putText(out, text, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  return out;
}

cv::Mat half(const cv::Mat& m) {
  cv::Mat out;
  cv::resize(m, out, {}, 0.5, 0.5, cv::INTER_AREA);
  return out;
}

}  // namespace

double psnr(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  diff.convertTo(diff, CV_64FC3);
  diff = diff.mul(diff);
  const double n = mask.empty() ? static_cast<double>(a.total()) : static_cast<double>(cv::countNonZero(mask));
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const cv::Scalar sum = mask.empty() ? cv::sum(diff) : cv::sum(diff.setTo(0, mask == 0));
  const double mse = (sum[0] + sum[1] + sum[2]) / (3 * n);
  return mse == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / mse);
}

cv::Mat rgbaToBgr(const cv::Mat& rgba) {
  cv::Mat out;
  cv::cvtColor(rgba, out, cv::COLOR_RGBA2BGR);
  return out;
}

cv::Mat fullCoverage(const cv::Mat& rgba) {
  cv::Mat alpha;
  cv::extractChannel(rgba, alpha, 3);
  return alpha == 255;
}

cv::Mat previewSheet(const cv::Mat& liveBgr, const cv::Mat& ibrRgba, const cv::Mat& blendRgba,
                     const std::string& caption) {
  cv::Mat row;
  cv::hconcat(std::vector<cv::Mat>{captioned(half(liveBgr), "live view"),
                                   captioned(half(overLive(ibrRgba, liveBgr)), "IBR of the captured images"),
                                   captioned(half(overLive(blendRgba, liveBgr)), "camera blend field")},
              row);
  return captioned(row, caption);
}

cv::Mat differenceFigure(const cv::Mat& truthBgr, const cv::Mat& ibrRgba, const cv::Mat& blendRgba,
                         const std::string& caption) {
  const cv::Mat ibr = rgbaToBgr(ibrRgba), covered = fullCoverage(ibrRgba);
  cv::Mat diff, grey, inverted, enhanced;
  cv::absdiff(truthBgr, ibr, diff);
  cv::transform(diff, grey, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));
  grey.setTo(0, covered == 0);
  inverted = 255 - grey;
  cv::Mat stretched = 255 - cv::min(grey * 4, 255);  // contrast enhancement: 4x
  cv::cvtColor(stretched, enhanced, cv::COLOR_GRAY2BGR);
  const cv::Mat blend = rgbaToBgr(blendRgba);
  cv::addWeighted(enhanced, 0.7, blend, 0.3, 0, enhanced);
  cv::Mat invertedBgr, top, bottom, all;
  cv::cvtColor(inverted, invertedBgr, cv::COLOR_GRAY2BGR);
  cv::hconcat(std::vector<cv::Mat>{captioned(half(truthBgr), "true background"),
                                   captioned(half(overLive(ibrRgba, truthBgr)), "IBR")},
              top);
  cv::hconcat(std::vector<cv::Mat>{captioned(half(invertedBgr), "|difference| (white: none)"),
                                   captioned(half(enhanced), "difference x4 with the blend field")},
              bottom);
  cv::vconcat(top, bottom, all);
  return captioned(all, caption);
}

}  // namespace imp::ibr
