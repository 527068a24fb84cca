#pragma once
// A run config's sections as the frame loop's settings: what every command that runs the
// loop (`imp run`, the daemon, `imp replay`, the benchmarks) and the tests read from it the
// same way - the sections it may have, the product model (board + prototype) parsed once,
// the stages' settings (`tracking`, `vision`, `render`, `run.budget_hz`), the device
// erasing of `vhmr:`, and the product's behaviour model started.
#include <memory>

#include "hal/param_tree.hpp"
#include "runtime/behavior/behavior.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::pipeline {

// The sections a run config may have (rig, board, prototype, scenario, vision, run,
// render, tracking, haptics, ibr, vhmr, session, daemon, video), each a map: a typo at the
// top of a run config is an error naming it, not a section silently left out.
Status checkRunConfig(const ParamNode& config);

// A run config's product model (board + prototype), parsed once and shared by the
// stages and - through the rig's context - the simulated devices.
Result<std::shared_ptr<const product::ProductModel>> loadProduct(const ParamNode& config);

// The stages' settings of a run config: `tracking`, `vision` (hand interaction, needs a
// prototype), `render` and `run.budget_hz`. `options.product` is set to `product`.
Status configureStages(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                       LoopOptions& options);

// Every check a run config gets before a run opens its devices: the sections, the product
// model, the stages' settings. What the daemon's reload and load-prototype ask of a config
// before they give the running pipeline up for it (the devices stay with the running one).
Status validateRunConfig(const ParamNode& config);

// `vhmr:` (issue 14) with a `dataset`: the device erased, modelled on the rig's haptic
// device's kinematic chain (a rig without one is an error). Without a dataset the
// section is only the bench's: a warning, and the run shows plain video.
Status configureVhmr(const ParamNode& config, const Rig& rig, LoopOptions& options);

// The prototype's behaviour model (null without one), started: one that does not start
// (a bad mapping, a missing, truncated or broken FMU, a port in use) is an error.
Result<std::shared_ptr<behavior::Behavior>> startBehavior(const product::ProductModel& product);

}  // namespace imp::pipeline
