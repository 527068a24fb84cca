#pragma once
// The fixture of the GL pixel tests (compositor, IBR, VHMR passes): a headless EGL
// context on Mesa's llvmpipe and the simulated rig's stereo calibration.
#include <gtest/gtest.h>

#include <memory>

#include "drivers/egl/egl_headless.hpp"
#include "runtime/core/calibration_io.hpp"
#include "test_config.hpp"

namespace imp::test {

class HeadlessGlTest : public ::testing::Test {
 protected:
  // Derived fixtures call this first and return on HasFatalFailure().
  void SetUp() override {
    auto surface = drivers::createHeadlessSurface();
    ASSERT_TRUE(surface) << surface.error().message;
    surface_ = std::move(*surface);
    auto calibration = calibration::readStereo(configPath("calibration/sim-stereo.yaml"));
    ASSERT_TRUE(calibration) << calibration.error().message;
    calibration_ = *calibration;
  }

  std::unique_ptr<GpuSurface> surface_;
  StereoCalibration calibration_;
};

}  // namespace imp::test
