#pragma once
// The simulated stereo HMD camera: renders both eyes of the scene from the scripted
// head trajectory, attaches ground truth to every frame, and injects faults
// (dropped frames, disconnect/reconnect) on request.
#include <memory>
#include <random>

#include "hal/registry.hpp"
#include "sim_devices/eye_renderer.hpp"
#include "runtime/core/frame_pool.hpp"
#include "sim_devices/sim_arm.hpp"
#include "sim_devices/sim_clock.hpp"

namespace imp::sim {

struct CameraFaults {
  int dropEvery = 0;             // drop every Nth frame (0 = never)
  double dropProbability = 0;    // and/or each frame with this probability
  double disconnectAt = -1;      // sim seconds; < 0 = never
  double reconnectAt = -1;       // < 0 = stays disconnected
  int dropEye = -1;              // 0 left, 1 right: the disconnect takes only this eye (frames go on mono)
  std::uint64_t seed = 1;
};

class SimCamera final : public StereoCamera {
 public:
  static Result<std::unique_ptr<StereoCamera>> create(const DeviceRequest& request);

  DeviceState state() const override { return life_.state(); }
  Status start() override;
  Status stop() override;
  std::string describe() const override;
  std::vector<CameraMode> modes() const override;
  Status configure(const CameraMode& mode) override;
  CameraMode mode() const override { return mode_; }
  int bufferCount() const override { return pool_.size(); }
  const StereoCalibration& calibration() const override { return calib_; }
  Result<FrameLease> acquire(TimestampNs timeoutNs) override;

  const Scene& scene() const { return scene_; }

 private:
  SimCamera(std::string name, Scene scene, StereoCalibration calib, RenderSettings render,
            CameraFaults faults, int buffers, std::shared_ptr<SimClock> clock);
  bool dropThisFrame(std::uint64_t index);
  bool disconnectedAt(double t) const;
  void renderInto(FramePool::Slot& slot, std::uint64_t index, double t);
  void renderEyes(FramePool::Slot& slot, double t);
  void dropEyeIfGone(FramePool::Slot& slot, double t);

  Lifecycle life_;
  Scene scene_;
  StereoCalibration calib_;
  RenderSettings render_;
  CameraFaults faults_;
  int buffers_;
  std::shared_ptr<SimClock> clock_;
  CameraMode mode_;
  TimestampNs stereoSkewNs_ = 0;
  std::unique_ptr<EyeRenderer> leftEye_, rightEye_;
  FramePool pool_;
  // The arm both the camera and the sim haptic device see (null: no arm on the desk).
  std::shared_ptr<SimArm> arm_;
  bool truthBackground_ = false;  // also render each view without the device
  // Per pool slot, per eye: the device silhouette and the no-device view, which the
  // frame's truth points into (FramePool's slots carry only the hand masks).
  struct DeviceTruth {
    cv::Mat mask[2], background[2];
  };
  std::vector<DeviceTruth> deviceTruth_;
  std::uint64_t nextIndex_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t mono_ = 0;
  std::mt19937_64 faultRng_;
  cv::RNG noiseRng_;

};

}  // namespace imp::sim
