#pragma once
// The HMD's stereo camera pair. Shaped after V4L2 mmap streaming: a fixed pool of
// buffers is allocated at configure(), a frame is lent to the caller by acquire()
// (DQBUF) and goes back to the pool when the lease ends (QBUF) - nothing is
// allocated per frame. When the caller holds every buffer, new frames are dropped
// and counted, as a V4L2 driver does.
#include <Eigen/Geometry>
#include <cstdint>
#include <utility>
#include <vector>

#include "hal/clock.hpp"
#include "hal/device.hpp"
#include "hal/image.hpp"

namespace imp {

struct FrameTruth;  // hal/ground_truth.hpp: present on simulated frames only

struct CameraMode {
  int width = 0;
  int height = 0;
  double fps = 0;
  PixelFormat format = PixelFormat::Bgr8;
  bool operator==(const CameraMode&) const = default;
};

// OpenCV conventions: K = [fx 0 cx; 0 fy cy; 0 0 1], distortion (k1 k2 p1 p2 k3),
// pixel centres at integer coordinates, origin top-left.
struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 5, 1> distortion = Eigen::Matrix<double, 5, 1>::Zero();
};

// x_right = R * x_left + T (OpenCV stereoCalibrate), metres.
struct StereoCalibration {
  CameraIntrinsics left;
  CameraIntrinsics right;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T = Eigen::Vector3d::Zero();

  Eigen::Isometry3d T_camR_camL() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = R;
    t.translation() = T;
    return t;
  }
};

// One eye may be empty (data == nullptr) while its camera is gone and being reopened:
// the other eye's frames keep coming (the Fig. 3.1 switch to mono tracking). The empty
// eye's timestamp is then the present eye's. Never both empty.
struct StereoFrame {
  ImageView left;
  ImageView right;
  TimestampNs timestampLeft = 0;  // CLOCK_MONOTONIC, start of exposure
  TimestampNs timestampRight = 0;
  std::uint64_t sequence = 0;      // camera frame counter; gaps are dropped frames
  std::uint64_t droppedTotal = 0;  // frames dropped since start()
  std::uint64_t monoTotal = 0;     // frames delivered with one eye empty since start()
  const FrameTruth* truth = nullptr;
};

// Returns a lent buffer to its pool.
class FrameRecycler {
 public:
  virtual void recycle(int slot) = 0;

 protected:
  ~FrameRecycler() = default;
};

// A lent frame. Move-only; the buffer goes back to the camera when it is destroyed
// or release()d. Leases must end before their camera is destroyed.
class FrameLease {
 public:
  FrameLease() = default;
  FrameLease(FrameRecycler* owner, int slot, const StereoFrame* frame)
      : owner_(owner), slot_(slot), frame_(frame) {}
  FrameLease(FrameLease&& o) noexcept { *this = std::move(o); }
  FrameLease& operator=(FrameLease&& o) noexcept {
    if (this != &o) {
      release();
      owner_ = std::exchange(o.owner_, nullptr);
      slot_ = std::exchange(o.slot_, -1);
      frame_ = std::exchange(o.frame_, nullptr);
    }
    return *this;
  }
  FrameLease(const FrameLease&) = delete;
  FrameLease& operator=(const FrameLease&) = delete;
  ~FrameLease() { release(); }

  void release() {
    if (owner_ != nullptr) owner_->recycle(slot_);
    owner_ = nullptr;
    frame_ = nullptr;
    slot_ = -1;
  }
  explicit operator bool() const { return frame_ != nullptr; }
  const StereoFrame& operator*() const { return *frame_; }
  const StereoFrame* operator->() const { return frame_; }
  int slot() const { return slot_; }

 private:
  FrameRecycler* owner_ = nullptr;
  int slot_ = -1;
  const StereoFrame* frame_ = nullptr;
};

class StereoCamera : public Device {
 public:
  virtual std::vector<CameraMode> modes() const = 0;
  // Allowed while not running; (re)allocates the buffer pool.
  virtual Status configure(const CameraMode& mode) = 0;
  virtual CameraMode mode() const = 0;
  virtual int bufferCount() const = 0;
  virtual const StereoCalibration& calibration() const = 0;
  // Waits for the next frame (needs state running). Errors: Timeout, Disconnected
  // (the device may come back: keep calling), InvalidState.
  virtual Result<FrameLease> acquire(TimestampNs timeoutNs) = 0;
};

}  // namespace imp
