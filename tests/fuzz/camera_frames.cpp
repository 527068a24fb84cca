// A camera's frame bytes through the V4L2 driver's conversion (YUYV, MJPEG). The first four
// bytes play the driver's part - format, width and height as negotiated, bytes per line as
// the driver reports them - and the rest is the buffer it hands over.
#include <linux/videodev2.h>

#include "drivers/v4l2/frame_convert.hpp"
#include "tests/fuzz/fuzz_input.hpp"

IMP_FUZZ_ENTRY {
  if (size < 4) return 0;
  imp::drivers::FrameGeometry g;
  g.pixelFormat = (data[0] & 1) != 0 ? V4L2_PIX_FMT_MJPEG : V4L2_PIX_FMT_YUYV;
  g.width = 1 + data[1] % 64;
  g.height = 1 + data[2] % 64;
  // Mostly the usual width * 2 plus padding; sometimes less, as a broken driver might say.
  g.stride = (data[0] & 2) != 0 ? data[3] : static_cast<std::size_t>(g.width) * 2 + data[3] % 16;
  cv::Mat out(g.height, g.width, CV_8UC3);
  auto s = imp::drivers::convertFrame(g, data + 4, size - 4, "/dev/video-fuzz", out);
  if (s && (out.cols != g.width || out.rows != g.height || out.type() != CV_8UC3)) std::abort();
  return 0;
}
