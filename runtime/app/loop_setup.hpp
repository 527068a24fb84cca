#pragma once
// What a run config says about the stages of the frame loop - the board to track
// and its `tracking:` settings, and, with a `vision:` section, hand interaction on
// the prototype - turned into LoopOptions. Shared by `imp run` and `imp daemon`.
#include <optional>

#include "hal/param_tree.hpp"
#include "runtime/interaction/hand_stage.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/rig.hpp"
#include "runtime/render/render_config.hpp"

namespace imp::app {

// Objects the loop options point to; they must outlive the loop.
struct LoopResources {
  std::optional<interaction::PrototypeModel> prototype;
  std::optional<interaction::HandSettings> hand;
  interaction::TruthPoseSource truthPoses;  // only without a board to track
  std::optional<render::RenderConfig> render;
  std::unique_ptr<GpuSurface> headlessGpu;  // when the display has no GPU surface of its own
};

// `rig`: its display decides whether the compositor needs a headless GL context.
Status configureLoop(const ParamNode& config, pipeline::Rig& rig, LoopResources& resources,
                     pipeline::LoopOptions& options);

}  // namespace imp::app
