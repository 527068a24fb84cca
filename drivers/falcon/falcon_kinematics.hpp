#pragma once
// The Falcon's delta-robot kinematics (R. E. Stamper's parallel manipulator, as in
// libnifalcon's stamper kinematics): three arms at 90, -30 and -150 degrees about the
// device's z axis, each a motor-driven upper arm (angle theta) and a parallelogram.
// Units at this interface: metres and radians; internally millimetres, as the
// geometry is published.
//
// Frame ("falcon"): the kinematic origin of Stamper's model, z along the axis of
// symmetry pointing from the body towards the grip, x to the user's right.
#include <Eigen/Core>
#include <array>
#include <optional>

#include "hal/result.hpp"

namespace imp::drivers::falcon {

struct FalconGeometry {
  static constexpr double a = 60, b = 102.5, c = 14, d = 11.25, e = 11.25, f = -25;  // mm
  static constexpr double r = 37.233758, s = -27.330909;                              // mm
  // Arm azimuths. libnifalcon's comment says {90, -30, 150} but its value is -5pi/6:
  // only -150 gives three arms 120 degrees apart, which a delta robot needs.
  static constexpr std::array<double, 3> phiDeg{90.0, -30.0, -150.0};
  // Encoder wheel: 320 slots x 4 edges per motor turn; capstan 14.25 mm drives an
  // arm drum of 110 mm; encoder 0 sits about 35 degrees up.
  static constexpr double kCountsPerMotorTurn = 1280, kShaftMm = 14.25, kDrumMm = 110, kZeroDeg = 35;
};

using Angles = std::array<double, 3>;  // theta of arm 0..2, radians

double encoderToAngle(std::int16_t count);

// The upper-arm angles that put the grip at `p`; nothing where an arm cannot reach.
std::optional<Angles> inverseKinematics(const Eigen::Vector3d& p);
// The grip position for the angles (Newton on the three closure equations, from
// `guess` or the workspace centre); fails if it does not converge.
Result<Eigen::Vector3d> forwardKinematics(const Angles& theta, const Eigen::Vector3d* guess = nullptr);
// dp/dtheta at the angles (m/rad): J = -G_p^-1 G_theta, the implicit-function
// derivative of the closure equations G(p, theta) = 0. Motor torques are J^T F.
Result<Eigen::Matrix3d> jacobian(const Angles& theta, const Eigen::Vector3d& p);

// Roughly the middle of the reachable volume (metres), the Newton start.
Eigen::Vector3d workspaceCentre();

}  // namespace imp::drivers::falcon
