#pragma once
// What the fault matrix gets from the composition root (runtime/app/): a frame loop
// prepared as `imp run` prepares it, the null display, and the drivers' parts two rows
// test through a seam (the AVI recovery of the file display, the V4L2 MJPEG decoder) -
// empty where this binary is built without that driver.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <opencv2/core.hpp>

#include "hal/param_tree.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::faults {

struct FaultParts {
  using RunBody = std::function<Status(pipeline::Rig& rig, pipeline::LoopOptions& options)>;
  // The loop's rig and options from `config`, handed to `body`; released when it returns.
  std::function<Status(const ParamNode& config, const std::string& outDir, const RunBody& body)> withRun;
  // `imp recover-video` on an AVI: the video frames kept. Empty: no file display built.
  std::function<Result<std::size_t>(const std::string& path)> recoverAvi;
  // One MJPEG frame decoded into `out` (the camera's size): false when refused. Empty: no V4L2 driver.
  std::function<bool(const std::uint8_t* data, std::size_t bytes, cv::Mat& out)> decodeMjpeg;
};

}  // namespace imp::faults
