#include "runtime/haptics/coupling.hpp"

#include <numbers>

namespace imp::haptics {

Eigen::Vector3d couplingForce(const CouplingGains& gains, const Eigen::Vector3d& handle,
                              const Eigen::Vector3d& handleVelocity, const Eigen::Vector3d& tool,
                              const Eigen::Vector3d& toolVelocity) {
  return gains.stiffnessNPerM * (tool - handle) + gains.dampingNsPerM * (toolVelocity - handleVelocity);
}

Eigen::Vector3d clampToWorkspace(const Eigen::Vector3d& p, const HapticLimits& limits) {
  if (!(limits.workspaceMin.array() < limits.workspaceMax.array()).all()) return p;
  return p.cwiseMax(limits.workspaceMin).cwiseMin(limits.workspaceMax);
}

Eigen::Vector3d orientationTorque(const CouplingGains& gains, const Eigen::Matrix3d& R_handle,
                                  const Eigen::Matrix3d& R_tool, const Eigen::Vector3d& omega,
                                  const Eigen::Matrix3d& inertiaWorld) {
  const Eigen::AngleAxisd error(R_handle * R_tool.transpose());
  const Eigen::Vector3d theta = error.angle() * error.axis();
  const double wn = 2 * std::numbers::pi * gains.orientationHz;
  return inertiaWorld * (wn * wn * theta - 2 * gains.orientationDampingRatio * wn * omega);
}

}  // namespace imp::haptics
