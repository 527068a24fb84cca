#pragma once
// A dequeued V4L2 buffer into an eye's BGR image. Apart from the capture plumbing so that
// the bytes a camera sends - short, corrupt or of another size - are tested (and fuzzed) alone.
#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "hal/result.hpp"

namespace imp::drivers {

// What VIDIOC_S_FMT settled on: V4L2_PIX_FMT_YUYV or V4L2_PIX_FMT_MJPEG, the size and
// (YUYV) the driver's bytes per line.
struct FrameGeometry {
  std::uint32_t pixelFormat = 0;
  int width = 0, height = 0;
  std::size_t stride = 0;
};

// `out` becomes the width x height BGR image; a frame that cannot be one (short, a JPEG that
// does not decode or decodes to another size) is an error naming `device`, never a throw.
Status convertFrame(const FrameGeometry& g, const std::uint8_t* data, std::size_t bytes, const std::string& device,
                    cv::Mat& out);

}  // namespace imp::drivers
