#pragma once
// One Motion-JPEG frame from a UVC camera, decoded and checked. A USB transfer cut short
// leaves a JPEG without its end marker, which libjpeg still "decodes" into an image grey
// below the cut; such a frame, or bytes that are no JPEG at all, is refused with the reason
// instead of reaching the tracker.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "hal/result.hpp"

namespace imp::drivers {

// Decodes into `out`, which has the camera's size already; `device` names the camera in errors.
Status decodeMjpegFrame(const std::uint8_t* data, std::size_t bytes, cv::Mat& out, const std::string& device);

}  // namespace imp::drivers
