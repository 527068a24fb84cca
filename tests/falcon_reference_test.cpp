// The Falcon's kinematics against reference vectors computed independently from
// libnifalcon's published geometry and equations, not from imp's code:
// tests/falcon_reference/kinematics_vectors.py (python3, no imports beyond math)
// re-states include/falcon/core/FalconGeometry.h (a..f, r, s, the arm azimuths with
// the pi/12 offset), FalconKinematicStamper.cpp's IK (theta3 = acos((v+f)/b), the
// "-" root of the tan(theta1/2) quadratic) and FalconKinematic.h's getTheta(), and
// solves forward kinematics by Newton on that IK. Its output is pasted below.
#include <gtest/gtest.h>

#include <numbers>

#include "drivers/falcon/falcon_kinematics.hpp"

namespace imp {
namespace {

using namespace drivers::falcon;

struct AngleVector {
  Angles theta;
  Eigen::Vector3d p;
};
struct EncoderVector {
  std::array<std::int16_t, 3> counts;
  Eigen::Vector3d p;
};

// {theta0, theta1, theta2 (rad)}, {x, y, z (m)}: libnifalcon's IK at a 3x3x3 grid
// (x, y in {-40, 0, 40} mm, z in {90, 130, 170} mm), the positions out of reach left out.
const AngleVector kGrid[] = {
    {{0.675285965962, 0.712910615386, -0.593795590259}, {-0.040000, -0.040000, 0.090000}},
    {{1.064359495564, 1.100273338962, 0.138664343382}, {-0.040000, -0.040000, 0.130000}},
    {{-0.019684951754, 0.648396402832, -0.292404286374}, {-0.040000, 0.000000, 0.090000}},
    {{0.561575443938, 1.014619646989, 0.373736191990}, {-0.040000, 0.000000, 0.130000}},
    {{1.247340255013, 1.691832934647, 1.064502975513}, {-0.040000, 0.000000, 0.170000}},
    {{-0.482867164166, 0.869978028660, 0.363579668187}, {-0.040000, 0.040000, 0.090000}},
    {{0.228734194794, 1.199095641193, 0.856206390418}, {-0.040000, 0.040000, 0.130000}},
    {{0.641116478669, 0.014143839376, -0.317932078772}, {0.000000, -0.040000, 0.090000}},
    {{1.008100111346, 0.587496717908, 0.355376515520}, {0.000000, -0.040000, 0.130000}},
    {{1.673871166493, 1.294326192382, 1.037551460470}, {0.000000, -0.040000, 0.170000}},
    {{-0.018412730304, -0.018412730304, -0.018412730304}, {0.000000, 0.000000, 0.090000}},
    {{0.549680580366, 0.549680580366, 0.549680580366}, {0.000000, 0.000000, 0.130000}},
    {{1.165114462540, 1.165114462540, 1.165114462540}, {0.000000, 0.000000, 0.170000}},
    {{-0.477514679103, 0.295440890386, 0.546509728058}, {0.000000, 0.040000, 0.090000}},
    {{0.239863958486, 0.773919086808, 0.947315594288}, {0.000000, 0.040000, 0.130000}},
    {{0.924427401779, 1.463428222636, 1.659360232169}, {0.000000, 0.040000, 0.170000}},
    {{0.889244488131, -0.458513250846, 0.314850150173}, {0.040000, -0.040000, 0.090000}},
    {{1.218201962720, 0.247043561232, 0.813370353004}, {0.040000, -0.040000, 0.130000}},
    {{0.326918392436, -0.486892406086, 0.525417885906}, {0.040000, 0.000000, 0.090000}},
    {{0.799878478503, 0.233339359784, 0.928927120215}, {0.040000, 0.000000, 0.130000}},
    {{1.525856033185, 0.915736855080, 1.607988621284}, {0.040000, 0.000000, 0.170000}},
    {{-0.096644419983, -0.140116104491, 0.934272542675}, {0.040000, 0.040000, 0.090000}},
    {{0.523597397628, 0.488902885286, 1.245108395525}, {0.040000, 0.040000, 0.130000}},
};

// {encoder counts}, {x, y, z (m)}: getTheta() then forward kinematics.
const EncoderVector kEncoders[] = {
    {{0, 0, 0}, {-0.000000000, 0.000000000, 0.134602428}},
    {{500, -300, 200}, {0.023458866, -0.018421445, 0.136707392}},
    {{-800, 400, 1200}, {0.021342304, 0.069245910, 0.120327119}},
    {{1000, 1000, 1000}, {0.000000000, -0.000000000, 0.173603247}},
    {{-1000, -1000, -1000}, {-0.000000000, 0.000000000, 0.089610598}},
    {{1100, -600, 0}, {0.034020368, -0.058598322, 0.119854142}},
    {{-400, 900, -700}, {-0.063244564, 0.007318375, 0.111217075}},
};

constexpr double kTolM = 1e-4;  // the target: within 0.1 mm of libnifalcon's geometry

TEST(FalconReference, ForwardKinematicsMatchesLibnifalconsGeometry) {
  double worst = 0;
  for (const AngleVector& v : kGrid) {
    auto p = forwardKinematics(v.theta);
    ASSERT_TRUE(p) << v.p.transpose() << ": " << p.error().message;
    worst = std::max(worst, (*p - v.p).norm());
    EXPECT_LT((*p - v.p).norm(), kTolM) << "at " << v.p.transpose() << " got " << p->transpose();
  }
  for (const EncoderVector& v : kEncoders) {
    const Angles theta{encoderToAngle(v.counts[0]), encoderToAngle(v.counts[1]), encoderToAngle(v.counts[2])};
    auto p = forwardKinematics(theta);
    ASSERT_TRUE(p) << v.p.transpose() << ": " << p.error().message;
    worst = std::max(worst, (*p - v.p).norm());
    EXPECT_LT((*p - v.p).norm(), kTolM) << "encoders " << v.counts[0] << " " << v.counts[1] << " " << v.counts[2]
                                        << " got " << p->transpose();
  }
  EXPECT_EQ(std::size(kGrid), 23u);
  RecordProperty("worst_mm", std::to_string(worst * 1000));
}

TEST(FalconReference, InverseKinematicsMatchesLibnifalconsAngles) {
  for (const AngleVector& v : kGrid) {
    auto theta = inverseKinematics(v.p);
    ASSERT_TRUE(theta) << v.p.transpose();
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR((*theta)[i], v.theta[i], 1e-6) << v.p.transpose() << " arm " << i;
  }
}

TEST(FalconReference, HomeIsOnTheAxisAt134Point6Millimetres) {
  // Encoders 0: every arm at getTheta(0) = 35 degrees.
  EXPECT_NEAR(encoderToAngle(0), 35 * std::numbers::pi / 180, 1e-12);
  auto home = forwardKinematics({encoderToAngle(0), encoderToAngle(0), encoderToAngle(0)});
  ASSERT_TRUE(home);
  EXPECT_LT((*home - kEncoders[0].p).norm(), 1e-6);
}

}  // namespace
}  // namespace imp
