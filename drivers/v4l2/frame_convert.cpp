#include "drivers/v4l2/frame_convert.hpp"

#include <linux/videodev2.h>

#include <opencv2/imgcodecs.hpp>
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

Status convertMjpeg(const FrameGeometry& g, const std::uint8_t* data, std::size_t bytes, const std::string& device,
                    cv::Mat& out) {
  // A UVC camera hands over an empty buffer after a transfer error; imdecode would throw on it
  // (found by fuzzing), as on anything else it cannot take.
  if (bytes == 0) return fail(ErrorCode::Io, device + ": empty MJPEG frame");
  // imdecode takes any format it knows (PNG, TIFF, JPEG 2000, ...): a camera's frame is a JPEG
  // or garbage, and garbage should not reach a dozen other decoders.
  if (bytes < 2 || data[0] != 0xFF || data[1] != 0xD8) return fail(ErrorCode::Io, device + ": MJPEG frame is not a JPEG");
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(cv::Mat(1, static_cast<int>(bytes), CV_8UC1, const_cast<std::uint8_t*>(data)), cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return fail(ErrorCode::Io, device + ": MJPEG frame does not decode: " + e.msg);
  }
  if (decoded.empty() || decoded.cols != g.width || decoded.rows != g.height)
    return fail(ErrorCode::Io, device + ": MJPEG frame does not decode to " + std::to_string(g.width) + "x" +
                                   std::to_string(g.height));
  decoded.copyTo(out);
  return {};
}

}  // namespace

Status convertFrame(const FrameGeometry& g, const std::uint8_t* data, std::size_t bytes, const std::string& device,
                    cv::Mat& out) {
  if (g.pixelFormat == V4L2_PIX_FMT_YUYV) return convertYuyv(g, data, bytes, device, out);
  return convertMjpeg(g, data, bytes, device, out);
}

}  // namespace imp::drivers
