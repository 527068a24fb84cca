#pragma once
// A V4L2 device that answers as the kernel's uvcvideo driver does, for the v4l2 backend's
// tests. Each behaviour names the kernel source it follows (drivers/media/usb/uvc/, and
// the V4L2 docs in Documentation/userspace-api/media/v4l/):
// - S_FMT: an unknown fourcc gets the default format, the size is the nearest the camera
//   lists (uvc_v4l2.c, uvc_v4l2_try_format: "distance" = non-overlapping area);
// - S_PARM: the nearest interval of the frame size in force, written back; G_PARM reports
//   it with V4L2_CAP_TIMEPERFRAME (uvc_v4l2.c, uvc_v4l2_set_streamparm ->
//   uvc_try_frame_interval); frame timestamps then follow that period;
// - controls: the camera powers up in auto exposure and auto white balance; a write to
//   EXPOSURE_ABSOLUTE or WHITE_BALANCE_TEMPERATURE while its auto mode is on - in the same
//   S_EXT_CTRLS request (its last occurrence) or else its current value - fails with
//   EACCES, and error_idx = count (uvc_ctrl.c, uvc_ctrl_is_accessible; uvc_v4l2.c,
//   uvc_ctrl_check_access); values are clamped to the range and rounded to the step
//   (uvc_ctrl.c, uvc_ctrl_set);
// - DQBUF: a damaged frame comes back flagged V4L2_BUF_FLAG_ERROR with the ioctl
//   succeeding (uvc_queue.c: vb2_buffer_done(VB2_BUF_STATE_ERROR); nodrop=1 by default,
//   uvc_driver.c);
// - STREAMON: EIO when no alternate setting has the bandwidth (uvc_video.c,
//   uvc_video_start_transfer: "No fast enough alt setting for requested bandwidth");
// - frames come in real time (poll waits for the next one; see FakeV4l2::poll);
// - an unplugged camera polls ready and fails every ioctl with ENODEV, its node gone until
//   it is plugged back (uvc_driver.c, uvc_disconnect; v4l2-dev.c video_unregister_device).
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "drivers/v4l2/v4l2_io.hpp"
#include "hal/clock.hpp"

namespace imp::fake {

struct FakeControl {
  std::uint32_t type = V4L2_CTRL_TYPE_INTEGER;
  std::int32_t minimum = 0, maximum = 255, step = 1, defaultValue = 0, current = 0;
  std::uint32_t master = 0;        // the auto control that must be manual for a write (0: none)
  std::int32_t masterManual = 0;   // its value meaning manual
};

// A typical UVC webcam's camera and processing-unit controls (uvc_ctrl.c's mappings):
// EXPOSURE_AUTO is a menu whose default is aperture priority (3), the camera's auto mode.
inline std::map<std::uint32_t, FakeControl> uvcControls() {
  return {
      {V4L2_CID_EXPOSURE_AUTO, {V4L2_CTRL_TYPE_MENU, 0, 3, 1, 3, 3, 0, 0}},
      {V4L2_CID_EXPOSURE_ABSOLUTE, {V4L2_CTRL_TYPE_INTEGER, 3, 2047, 1, 250, 250, V4L2_CID_EXPOSURE_AUTO,
                                    V4L2_EXPOSURE_MANUAL}},
      {V4L2_CID_EXPOSURE_AUTO_PRIORITY, {V4L2_CTRL_TYPE_BOOLEAN, 0, 1, 1, 1, 1, 0, 0}},
      {V4L2_CID_AUTO_WHITE_BALANCE, {V4L2_CTRL_TYPE_BOOLEAN, 0, 1, 1, 1, 1, 0, 0}},
      {V4L2_CID_WHITE_BALANCE_TEMPERATURE, {V4L2_CTRL_TYPE_INTEGER, 2000, 6500, 10, 4000, 4000,
                                            V4L2_CID_AUTO_WHITE_BALANCE, 0}},
      {V4L2_CID_GAIN, {V4L2_CTRL_TYPE_INTEGER, 0, 255, 1, 0, 0, 0, 0}},
      {V4L2_CID_SATURATION, {V4L2_CTRL_TYPE_INTEGER, 0, 255, 1, 128, 128, 0, 0}},
  };
}

struct FakeFrameSize {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint32_t> fpsList;  // discrete intervals 1/fps, as the frame descriptor lists them
};

struct FakeCamera {
  int width = 800, height = 600;
  TimestampNs offsetNs = 0;  // when this camera's frame n is taken: n * period + offset
  TimestampNs periodNs = 33'333'333;
  std::uint32_t pixfmt = 0;
  // What S_FMT can give: YUYV at two sizes (the first is the default format).
  std::vector<FakeFrameSize> sizes = {{800, 600, {30, 15}}, {640, 480, {30}}};
  std::vector<std::vector<std::uint8_t>> buffers;
  std::deque<int> queued;
  bool streaming = false;
  std::uint32_t sequence = 0;
  std::vector<std::uint32_t> ioctls;
  std::map<std::uint32_t, FakeControl> controls = uvcControls();
  std::set<std::uint32_t> errorSequences;  // frames delivered with V4L2_BUF_FLAG_ERROR
  bool bandwidthShort = false;             // STREAMON fails with EIO
  bool metadata = false;                   // UVC's second node per camera: no video formats
  bool unplugged = false;
  int opens = 0;  // open() calls, failed ones too

  std::int32_t control(std::uint32_t id) const { return controls.at(id).current; }
};

// What the fake's capture nodes list, for the probe (`imp devices`): YUYV in two discrete
// sizes (one with a continuous rate range), MJPG in a stepwise size range.
int enumerate(unsigned long req, void* arg);

class FakeV4l2 final : public drivers::V4l2Io {
 public:
  std::map<std::string, int> paths = {{"/dev/video0", 10}, {"/dev/video2", 11}};
  std::map<int, FakeCamera> cams;
  std::map<std::string, int> denied;  // path -> errno of its open()
  drivers::V4l2Nodes nodes;
  TimestampNs now = 0;  // the fake's clock: what poll() has waited for so far

  int open(const char* path) override;
  int close(int) override { return 0; }
  drivers::V4l2Nodes listNodes() override { return nodes; }
  FakeCamera& at(const std::string& path) { return cams.at(paths.at(path)); }
  void* mmap(std::size_t length, int fd, off_t offset) override;
  int munmap(void*, std::size_t) override { return 0; }
  int poll(int fd, int) override;
  int ioctl(int fd, unsigned long req, void* arg) override;
};

}  // namespace imp::fake
