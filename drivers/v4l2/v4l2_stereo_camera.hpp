#pragma once
// Backend "v4l2": the HMD's two USB cameras as one StereoCamera. Each eye streams
// through V4L2 mmap buffers; frames are paired by nearest timestamps, converted
// (YUYV or MJPEG -> BGR) into the pool, and their V4L2 buffers queued back at once.
#include <functional>

#include "drivers/v4l2/v4l2_io.hpp"
#include "hal/registry.hpp"

namespace imp::drivers {

// Registers camera backend "v4l2"; `io` is the seam (the real system calls by default).
void registerV4l2Camera(DeviceRegistry& registry, std::function<std::shared_ptr<V4l2Io>()> io = systemV4l2Io);

}  // namespace imp::drivers
