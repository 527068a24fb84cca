#include "drivers/v4l2/mjpeg_frame.hpp"

#include <opencv2/imgcodecs.hpp>
#include <optional>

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

struct DeclaredSize {
  int width = 0, height = 0;
};

// The frame size the JPEG's start-of-frame header declares, read by walking the marker
// segments up to it; none when the segments run off the buffer or the scan starts first.
std::optional<DeclaredSize> declaredSize(const std::uint8_t* data, std::size_t bytes) {
  std::size_t at = 2;  // after SOI
  while (at + 4 <= bytes) {
    if (data[at] != 0xFF) return std::nullopt;
    const std::uint8_t marker = data[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length field
      at += 2;
      continue;
    }
    const std::size_t length = static_cast<std::size_t>(data[at + 2]) << 8 | data[at + 3];
    if (length < 2 || at + 2 + length > bytes) return std::nullopt;
    const bool startOfFrame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (startOfFrame) {
      if (length < 7) return std::nullopt;
      return DeclaredSize{data[at + 7] << 8 | data[at + 8], data[at + 5] << 8 | data[at + 6]};
    }
    if (marker == 0xDA || marker == 0xD9) return std::nullopt;  // scan or end before any frame header
    at += 2 + length;
  }
  return std::nullopt;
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
  // The header is checked against the camera's size before anything is decoded: a frame whose
  // header was corrupted in transfer can declare 62983 x 16400 pixels, and libjpeg would
  // allocate the 3 GB for it (found by fuzzing).
  const auto declared = declaredSize(data, bytes);
  if (!declared)
    return fail(ErrorCode::Io, device + ": MJPEG frame of " + std::to_string(bytes) +
                                   " bytes has no readable frame header (SOF): dropped");
  if (declared->width != out.cols || declared->height != out.rows)
    return fail(ErrorCode::Io, device + ": MJPEG frame declares " + std::to_string(declared->width) + "x" +
                                   std::to_string(declared->height) + ", the camera was set to " +
                                   std::to_string(out.cols) + "x" + std::to_string(out.rows) + ": dropped");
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
