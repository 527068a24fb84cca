#include "drivers/v4l2/frame_convert.hpp"

#include "drivers/v4l2/mjpeg_frame.hpp"

#include <linux/videodev2.h>

#include <opencv2/imgproc.hpp>

namespace imp::drivers {
namespace {

Status convertYuyv(const FrameGeometry& g, const std::uint8_t* data, std::size_t bytes, const std::string& device,
                   cv::Mat& out) {
  // The driver's bytes per line must hold a row, and YUYV pairs pixels: OpenCV throws
  // otherwise (found by fuzzing).
  if (g.stride < static_cast<std::size_t>(g.width) * 2 || g.width % 2 != 0)
    return fail(ErrorCode::Io, device + ": YUYV " + std::to_string(g.width) + "x" + std::to_string(g.height) +
                                   " cannot have " + std::to_string(g.stride) + " bytes per line");
  if (bytes < g.stride * static_cast<std::size_t>(g.height))
    return fail(ErrorCode::Io, device + ": short YUYV frame (" + std::to_string(bytes) + " bytes)");
  const cv::Mat yuyv(g.height, g.width, CV_8UC2, const_cast<std::uint8_t*>(data), g.stride);
  cv::cvtColor(yuyv, out, cv::COLOR_YUV2BGR_YUYV);
  return {};
}

}  // namespace

Status convertFrame(const FrameGeometry& g, const std::uint8_t* data, std::size_t bytes, const std::string& device,
                    cv::Mat& out) {
  if (g.pixelFormat == V4L2_PIX_FMT_YUYV) return convertYuyv(g, data, bytes, device, out);
  out.create(g.height, g.width, CV_8UC3);  // the size the JPEG must decode to
  return decodeMjpegFrame(data, bytes, out, device);
}

}  // namespace imp::drivers
