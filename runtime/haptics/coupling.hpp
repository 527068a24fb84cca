#pragma once
// The virtual coupling (Colgate et al. 1995): a spring-damper between the device's
// handle and the simulated tool. The servo loop renders it from the latest tool state
// every tick and the physics loop applies the opposite of what the device applied to
// the tool (multirate, as Garre & Otaduy 2009): the user and the tool feel equal and
// opposite forces, and the contact stiffness the user feels is the coupling's, which
// the device can render stably whatever the contact in the simulation is.
#include <Eigen/Geometry>

#include "hal/haptic_device.hpp"

namespace imp::haptics {

struct CouplingGains {
  double stiffnessNPerM = 600;
  double dampingNsPerM = 4;
  // The tool's orientation follows the stylus (in the physics only: the device renders
  // no torque), as a second-order system of this natural frequency and damping ratio,
  // so that its stability does not depend on the tool's inertia.
  double orientationHz = 15;
  double orientationDampingRatio = 0.7;
};

// The force on the handle (the user's hand): towards the tool point, damped by the
// relative velocity. The tool gets its opposite.
Eigen::Vector3d couplingForce(const CouplingGains& gains, const Eigen::Vector3d& handle,
                              const Eigen::Vector3d& handleVelocity, const Eigen::Vector3d& tool,
                              const Eigen::Vector3d& toolVelocity);

// `p` (device base frame) moved into the device's workspace box, so the coupling never
// pulls the handle outside it. A device without a workspace (an empty box) clamps nothing.
Eigen::Vector3d clampToWorkspace(const Eigen::Vector3d& p, const HapticLimits& limits);

// The torque turning the tool (orientation R_tool, angular velocity omega) towards
// R_handle: inertia * (wn^2 * theta - 2 zeta wn * omega), theta the rotation vector
// from the tool to the handle. World frame.
Eigen::Vector3d orientationTorque(const CouplingGains& gains, const Eigen::Matrix3d& R_handle,
                                  const Eigen::Matrix3d& R_tool, const Eigen::Vector3d& omega,
                                  const Eigen::Matrix3d& inertiaWorld);

}  // namespace imp::haptics
