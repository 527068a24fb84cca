#pragma once
// The devices of one station, as opened from the rig config. Optional peripherals
// that are absent are null devices, never null pointers.
#include <memory>

#include "hal/display.hpp"
#include "hal/encoder.hpp"
#include "hal/gpu_surface.hpp"
#include "hal/haptic_device.hpp"
#include "hal/registry.hpp"
#include "hal/stereo_camera.hpp"
#include "hal/switch.hpp"

namespace imp::pipeline {

struct Rig {
  RigContext context;  // declared first: shared resources outlive the devices
  std::unique_ptr<StereoCamera> camera;
  std::unique_ptr<Switch> glove;
  std::unique_ptr<Encoder> knob;
  std::unique_ptr<HapticDevice> haptic;
  std::unique_ptr<Display> display;
  // A headless GL context for the compositor when the display has no GPU surface of
  // its own (file and null displays); null when there is none. Released from the
  // thread that made it, so the frame loop's thread can take it.
  std::unique_ptr<GpuSurface> headlessGpu;

  // The surface the compositor draws on: the display's own, else the headless one.
  GpuSurface* gpu() const {
    GpuSurface* own = display ? display->gpuSurface() : nullptr;
    return own != nullptr ? own : headlessGpu.get();
  }
};

}  // namespace imp::pipeline
