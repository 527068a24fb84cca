#pragma once
// The force-gain step of `imp calibrate haptic` (--force-gain-kg / --force-gain-n):
// how many newtons the device makes per newton it is asked for. A backend's gain
// (the Falcon's counts_per_nm) may be a value nobody measured on this device; this
// measures it with a known load, through the HAL only.
//
// The grip is held where it is by a virtual spring (with damping). First unloaded:
// the spring's steady force is what holds the grip's own weight. Then the user hangs
// the known weight on the grip (or presses straight down with a spring scale until it
// reads the known force) and presses the button: the spring's steady force grows by
// what the load needs. If the device made exactly the force it was asked for, that
// growth would be the load (m g); its ratio to the load is the gain error:
//     ratio = (F_loaded - F_unloaded) . up / load_N
// and a gain in counts per N m is right once multiplied by it (counts_new =
// counts_old * ratio: a device that makes too little force needs more counts).
// The forces are what the device reports applied (HapticState::appliedForce), and a
// load the device cannot hold within its force limit while measuring is an error,
// not a result.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "hal/haptic_device.hpp"

namespace imp::haptics {

constexpr double kStandardGravity = 9.80665;  // m/s^2

struct ForceGainSettings {
  double loadN = 0;                  // the weight's m g, or the spring scale's reading
  double stiffnessNpm = 300;         // the holding spring; the sag is load / stiffness
  double dampingNspm = 3;
  double settleS = 1.5, measureS = 1.0;
  // Against gravity, device base frame: y in both the falcon frame (x right, z towards
  // the user) and the HD frame (x right, y up) of a device standing on the desk.
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  std::uint32_t loadedButton = 1u << 0;           // pressed once the load hangs still
  double maxForceN = 0;                            // the device's limit (limits().maxForceN)
};

struct ForceGainResult {
  double unloadedN = 0, loadedN = 0;  // the spring's mean force along `up`, commanded
  double loadN = 0;
  double ratio = 0;  // commanded newtons per newton of load
  double sagM = 0;   // how far the load pulled the grip down, held
};

class ForceGainSession {
 public:
  enum class Phase { HoldUnloaded, WaitForLoad, HoldLoaded, Done, Failed };
  explicit ForceGainSession(ForceGainSettings settings);

  // One device reading, `t` seconds after the first; returns the force to command next.
  Eigen::Vector3d update(const HapticState& state, double t);
  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::Done || phase_ == Phase::Failed; }
  const std::optional<ForceGainResult>& result() const { return result_; }
  const std::string& failure() const { return failure_; }

 private:
  struct Window {
    double start = 0, force = 0, sag = 0;
    int n = 0;
  };
  bool measure(Window& w, const HapticState& s, double t, double sag);
  void finish();

  ForceGainSettings settings_;
  Phase phase_ = Phase::HoldUnloaded;
  bool started_ = false;
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Zero();
  Window unloaded_, loaded_;
  std::uint32_t lastButtons_ = 0;
  std::optional<ForceGainResult> result_;
  std::string failure_;
};

// The gain that makes the device's force what is asked: `current` * ratio.
double correctedGain(double current, const ForceGainResult& r);

}  // namespace imp::haptics
