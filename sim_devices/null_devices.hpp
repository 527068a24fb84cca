#pragma once
// Devices that are there but do nothing, so "no switch / knob / haptic device /
// display" is never a null pointer (CHAI3D's null haptic device). An optional
// peripheral that fails to open falls back to one of these. They take no params and
// ignore those of the device they stand in for; the lifecycle is enforced as usual.
#include <cstdint>
#include <string>
#include <vector>

#include "hal/display.hpp"
#include "hal/encoder.hpp"
#include "hal/haptic_device.hpp"
#include "hal/switch.hpp"

namespace imp::sim {

class NullSwitch : public Switch {
 public:
  explicit NullSwitch(std::string name) : lifecycle_(std::move(name)) {}
  DeviceState state() const override { return lifecycle_.state(); }
  Status start() override { return lifecycle_.toRunning(); }
  Status stop() override { return lifecycle_.toStopped(); }
  std::string describe() const override { return "null switch (never pressed)"; }
  SwitchInfo info() const override { return {}; }
  Result<std::size_t> poll(std::vector<SwitchEvent>& out) override;
  bool pressed() const override { return false; }

 private:
  Lifecycle lifecycle_;
};

class NullEncoder : public Encoder {
 public:
  explicit NullEncoder(std::string name, int countsPerRevolution = 96)
      : lifecycle_(std::move(name)), countsPerRevolution_(countsPerRevolution) {}
  DeviceState state() const override { return lifecycle_.state(); }
  Status start() override { return lifecycle_.toRunning(); }
  Status stop() override { return lifecycle_.toStopped(); }
  std::string describe() const override { return "null encoder (never turns)"; }
  EncoderInfo info() const override { return {countsPerRevolution_}; }
  Result<std::size_t> poll(std::vector<EncoderEvent>& out) override;
  std::int64_t count() const override { return 0; }

 private:
  Lifecycle lifecycle_;
  int countsPerRevolution_;
};

// Zero state, zero force: maxForceN is 0, so every command clamps to nothing.
class NullHaptic : public HapticDevice {
 public:
  explicit NullHaptic(std::string name);
  DeviceState state() const override { return lifecycle_.state(); }
  Status start() override { return lifecycle_.toRunning(); }
  Status stop() override { return lifecycle_.toStopped(); }
  std::string describe() const override { return "null haptic device (no force)"; }
  const HapticLimits& limits() const override { return limits_; }
  const KinematicChain& kinematics() const override { return chain_; }
  Result<HapticState> readState() override;
  Result<Eigen::Vector3d> commandForce(const Eigen::Vector3d& forceN) override;

 private:
  Lifecycle lifecycle_;
  HapticLimits limits_;
  KinematicChain chain_;
};

// Accepts every frame and only counts them (headless runs, benchmarks).
class NullDisplay : public Display {
 public:
  explicit NullDisplay(std::string name) : lifecycle_(std::move(name)) {}
  DeviceState state() const override { return lifecycle_.state(); }
  Status start() override { return lifecycle_.toRunning(); }
  Status stop() override { return lifecycle_.toStopped(); }
  std::string describe() const override;
  Status present(const CompositedFrame& frame) override;
  std::uint64_t framesPresented() const { return frames_; }

 private:
  Lifecycle lifecycle_;
  std::uint64_t frames_ = 0;
};

}  // namespace imp::sim
