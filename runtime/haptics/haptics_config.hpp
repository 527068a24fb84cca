#pragma once
// A run config's `haptics:` section: the haptic loop beside the frame loop.
//
//   haptics:
//     scene: ../scenes/wrench-demo.yaml        # the physics scene (tool, real counterparts, objects)
//     calibration: ../calibration/sim-haptic.yaml   # T_board_base of the device
//     servo_hz: 1000                # 0 or absent: the device's nominal rate
//     physics_hz: 1000
//     coupling: {stiffness_n_per_m: 600, damping_ns_per_m: 4,
//                orientation: {frequency_hz: 15, damping_ratio: 0.7}}
//     ramp_s: 0.5                   # forces ramp up over this at the start and after a stall
//     watchdog: {servo_stall_ms: 0.5, physics_stall_ms: 0.75}
//     realtime: {enabled: true, priority: 80, lock_memory: true}
//     history_s: 120                # timing samples kept for the statistics
//
// Paths are relative to the file that names them.
#include <string>

#include "hal/param_tree.hpp"
#include "runtime/haptics/coupling.hpp"
#include "runtime/haptics/haptic_calibration.hpp"
#include "runtime/haptics/realtime.hpp"
#include "runtime/haptics/scene.hpp"

namespace imp::haptics {

struct WatchdogSettings {
  // A tick still running this long after it began, or a loop whose next tick is this
  // late, is a stall: the force is zeroed and ramps up again once both loops tick.
  double servoStallMs = 0.5;
  double physicsStallMs = 0.75;
};

struct HapticsConfig {
  Scene scene;
  HapticCalibration calibration;
  double servoHz = 0;  // 0: the device's nominal rate
  double physicsHz = 1000;
  CouplingGains coupling;
  double rampS = 0.5;
  WatchdogSettings watchdog;
  RealtimeSettings realtime;
  double historyS = 120;
};

// Reads the scene and calibration files the section names; errors name file, line, key.
Result<HapticsConfig> parseHapticsConfig(const ParamNode& section);

}  // namespace imp::haptics
