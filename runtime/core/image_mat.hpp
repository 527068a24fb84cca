#pragma once
// ImageView <-> cv::Mat without copying: the HAL's views wrap pooled memory, and
// OpenCV works on the same bytes.
#include <opencv2/core.hpp>

#include "hal/image.hpp"

namespace imp {

inline int cvTypeOf(PixelFormat f) {
  switch (f) {
    case PixelFormat::Gray8: return CV_8UC1;
    case PixelFormat::Rgb8:
    case PixelFormat::Bgr8: return CV_8UC3;
    case PixelFormat::Rgba8: return CV_8UC4;
    case PixelFormat::Yuyv: return CV_8UC2;
  }
  return CV_8UC1;
}

inline cv::Mat toMat(const ImageView& v) { return cv::Mat(v.height, v.width, cvTypeOf(v.format), v.data, v.stride); }

inline ImageView toView(cv::Mat& m, PixelFormat format) {
  return ImageView{m.cols, m.rows, m.step, format, m.data};
}

}  // namespace imp
