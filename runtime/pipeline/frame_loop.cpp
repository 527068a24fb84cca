#include "runtime/pipeline/frame_loop.hpp"

#include "runtime/pipeline/loop_run.hpp"

namespace imp::pipeline {

Result<RunStats> FrameLoop::run() {
  LoopRun run(rig_, options_);
  return run.run();
}

}  // namespace imp::pipeline
