#pragma once
// The Falcon's delta-robot kinematics (R. E. Stamper's parallel manipulator, as in
// libnifalcon's stamper kinematics): three arms at 105, -15 and -135 degrees about
// the device's z axis, each a motor-driven upper arm (angle theta) and a parallelogram.
// Units at this interface: metres and radians; internally millimetres.
//
// Frame ("falcon"): the kinematic origin of Stamper's model, z along the axis of
// symmetry pointing from the body towards the grip, x to the user's right.
#include <Eigen/Core>
#include <array>
#include <optional>

#include "hal/result.hpp"

namespace imp::drivers::falcon {

// libnifalcon's include/falcon/core/FalconGeometry.h (2009 values, in mm here). The
// older 14 / 37.2338 / -27.3309 for c, r, s and azimuths without the 15 degree offset
// put off-axis positions up to ~15 mm away from where libnifalcon (and Novint's
// traces) put them.
struct FalconGeometry {
  static constexpr double a = 60, b = 102.5, c = 14.43, d = 11.25, e = 11.25, f = -25;  // mm
  static constexpr double r = 40.0, s = -23.09;                                         // mm
  // Arm azimuths: phy = {pi/2, -pi/6, -5pi/6} + OFFSET_ANGLE (pi/12) in FalconGeometry.h,
  // each axis turned 15 degrees from the desk plane.
  static constexpr std::array<double, 3> phiDeg{105.0, -15.0, -135.0};
  // Encoder wheel: 320 slots x 4 edges per motor turn; capstan 14.25 mm drives an
  // arm drum of 110 mm; encoder 0 sits about 35 degrees up (FalconKinematic::getTheta).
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
