#include "sim_devices/null_devices.hpp"

namespace imp::sim {

Result<std::size_t> NullSwitch::poll(std::vector<SwitchEvent>& /*out*/) {
  if (auto s = lifecycle_.require(DeviceState::Running, "poll"); !s)
    return std::unexpected(s.error());
  return 0;
}

Result<std::size_t> NullEncoder::poll(std::vector<EncoderEvent>& /*out*/) {
  if (auto s = lifecycle_.require(DeviceState::Running, "poll"); !s)
    return std::unexpected(s.error());
  return 0;
}

NullHaptic::NullHaptic(std::string name) : lifecycle_(std::move(name)) {
  limits_.maxForceN = 0;
  limits_.nominalServoHz = 1000;
}

Result<HapticState> NullHaptic::readState() {
  if (auto s = lifecycle_.require(DeviceState::Running, "readState"); !s)
    return std::unexpected(s.error());
  HapticState state;
  state.timestamp = monotonicNowNs();
  return state;
}

Result<Eigen::Vector3d> NullHaptic::commandForce(const Eigen::Vector3d& /*forceN*/) {
  if (auto s = lifecycle_.require(DeviceState::Running, "commandForce"); !s)
    return std::unexpected(s.error());
  return Eigen::Vector3d::Zero();
}

std::string NullDisplay::describe() const {
  return "null display (" + std::to_string(frames_) + " frames presented)";
}

Status NullDisplay::present(const CompositedFrame& /*frame*/) {
  if (auto s = lifecycle_.require(DeviceState::Running, "present"); !s) return s;
  ++frames_;
  return {};
}

}  // namespace imp::sim
