#include "drivers/v4l2/mjpeg_frame.hpp"

#include <opencv2/imgcodecs.hpp>

namespace imp::drivers {
namespace {

// Where the JPEG's end-of-image marker (FF D9) is; UVC cameras may pad the buffer after it
// with zeros, so the last bytes are searched, not only the final two.
bool endsWithEoi(const std::uint8_t* data, std::size_t bytes) {
  constexpr std::size_t kPaddingSearched = 1024;
  std::size_t end = bytes;
  const std::size_t floor = bytes > kPaddingSearched ? bytes - kPaddingSearched : 0;
  while (end > floor && data[end - 1] == 0) --end;
  return end >= 2 && data[end - 2] == 0xFF && data[end - 1] == 0xD9;
}

}  // namespace

Status decodeMjpegFrame(const std::uint8_t* data, std::size_t bytes, cv::Mat& out, const std::string& device) {
  // A UVC camera hands over an empty buffer after a transfer error.
  if (bytes == 0 || data == nullptr) return fail(ErrorCode::Io, device + ": empty MJPEG frame");
  // imdecode takes any format it knows (PNG, TIFF, ...): garbage should not reach those decoders.
  if (bytes < 4 || data[0] != 0xFF || data[1] != 0xD8)
    return fail(ErrorCode::Io, device + ": MJPEG frame of " + std::to_string(bytes) + " bytes is not a JPEG (no start marker)");
  if (!endsWithEoi(data, bytes))
    return fail(ErrorCode::Io, device + ": MJPEG frame of " + std::to_string(bytes) +
                                   " bytes is cut short (no end marker): dropped");
  const cv::Mat jpeg(1, static_cast<int>(bytes), CV_8UC1, const_cast<std::uint8_t*>(data));
  cv::Mat decoded;
  try {  // imdecode throws on some inputs it cannot take (found by fuzzing)
    decoded = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return fail(ErrorCode::Io, device + ": MJPEG frame does not decode: " + e.msg);
  }
  if (decoded.empty() || decoded.size() != out.size())
    return fail(ErrorCode::Io, device + ": MJPEG frame does not decode to " + std::to_string(out.cols) + "x" +
                                   std::to_string(out.rows));
  decoded.copyTo(out);
  return {};
}

}  // namespace imp::drivers
