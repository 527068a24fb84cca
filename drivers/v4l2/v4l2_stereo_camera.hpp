#pragma once
// Backend "v4l2": the HMD's two USB cameras as one StereoCamera. Each eye streams
// through V4L2 mmap buffers; frames are paired by nearest timestamps, converted
// (YUYV or MJPEG -> BGR) into the pool, and their V4L2 buffers queued back at once.
// A camera that vanishes is reopened with back-off while the other eye's frames come
// alone (the missing eye empty); with both gone, acquire() says Disconnected.
#include <functional>

#include "drivers/v4l2/v4l2_eye.hpp"
#include "drivers/v4l2/v4l2_io.hpp"
#include "hal/registry.hpp"

namespace imp::drivers {

// Registers camera backend "v4l2"; `io` is the seam (the real system calls by default),
// `clock` times the reopening of a vanished camera (tests step it by hand).
void registerV4l2Camera(DeviceRegistry& registry, std::function<std::shared_ptr<V4l2Io>()> io = systemV4l2Io,
                        V4l2Clock clock = monotonicNowNs);

}  // namespace imp::drivers
