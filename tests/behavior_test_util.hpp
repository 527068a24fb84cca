#pragma once
// Shared by the behaviour tests: the hot-mixer FMU the build packages, driven step by step.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "runtime/behavior/fmu_simulation.hpp"

namespace imp::test {

inline std::string hotMixerFmu() { return std::string(IMP_BINARY_DIR) + "/fmus/hot_mixer.fmu"; }
inline std::string ovenFmu() { return std::string(IMP_BINARY_DIR) + "/fmus/oven.fmu"; }

// A model FMU through the host, as fast as it goes: press() adds to a press counter as the
// FmuBehavior does for an `add` event.
class FmuRig {
 public:
  explicit FmuRig(const std::string& path, behavior::FmuOptions options = {}) {
    auto fmu = behavior::FmuSimulation::open(path, options);
    if (!fmu) {
      ADD_FAILURE() << fmu.error().message;
      return;
    }
    fmu_ = std::move(*fmu);
  }
  bool ok() const { return fmu_ != nullptr; }

  void press(const std::string& button, int times = 1) {
    const auto* var = *fmu_->variable(button);
    const double now = *fmu_->get(*var);
    ASSERT_TRUE(fmu_->set(*var, now + times));
    step();
  }
  void set(const std::string& name, double value) { ASSERT_TRUE(fmu_->set(**fmu_->variable(name), value)); }
  void step() { ASSERT_TRUE(fmu_->step(h)) << fmu_->lastMessage(); }
  void run(double seconds) {
    for (int k = 0, n = static_cast<int>(seconds / h + 0.5); k < n; ++k) step();
  }
  double get(const std::string& name) {
    auto v = fmu_->get(name);
    EXPECT_TRUE(v) << (v ? "" : v.error().message);
    return v ? *v : -999.0;
  }
  int geti(const std::string& name) { return static_cast<int>(get(name)); }
  behavior::FmuSimulation& fmu() { return *fmu_; }

  double h = 0.01;

 private:
  std::unique_ptr<behavior::FmuSimulation> fmu_;
};

class MixerRig : public FmuRig {
 public:
  explicit MixerRig(behavior::FmuOptions options = {}) : FmuRig(hotMixerFmu(), std::move(options)) {}
  // Power on and wait through TEST into ON.
  void powerOn() {
    press("power");
    run(1.6);
    ASSERT_EQ(geti("mode"), 2);
  }
};

}  // namespace imp::test
