#pragma once
// Mask D of dissertation 6.5.1: the haptic device's approximate geometric model - the
// links of its KinematicChain as capsules and its base block - posed by the joint angles,
// placed on the desk by the haptic calibration (T_board_base) and projected through the
// eye's lens into a Gray8 mask. The model is inflated by a margin (in metres on every
// radius, then in pixels on every projected outline) so that calibration and tracking error still leave no device
// pixel outside it: "one can slightly increase the size of the virtual model".
//
//   vhmr:
//     device:
//       base: {position: [x, y, z], rpy_deg: [r, p, y]}   # T_board_base, the haptic calibration
//       base_block: [0.15, 0.17, 0.035]                    # the heavy foot, centred under joint 0
//       inflate_m: 0.004                                   # added to every radius and the block
//       inflate_px: 2                                      # then every outline grown this much
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "hal/haptic_device.hpp"
#include "hal/param_tree.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/vhmr/haptic_sample.hpp"

namespace imp::vhmr {

struct DeviceModel {
  KinematicChain chain;  // the device's own (HapticDevice::kinematics())
  Eigen::Isometry3d T_board_base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d baseBlock = Eigen::Vector3d::Zero();  // zero: no block
  double inflateM = 0.004;
  int inflatePx = 2;
};

// The `vhmr.device` section; the chain comes from the device.
Result<DeviceModel> parseDeviceModel(const ParamNode& node, KinematicChain chain);

class DeviceMasker {
 public:
  explicit DeviceMasker(DeviceModel model) : model_(std::move(model)) {}

  // D for one eye at T_cam_board: 255 on the inflated device, 0 elsewhere; `out` is
  // (re)allocated to the eye's size. An invalid sample clears it.
  void render(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_cam_board, const HapticSample& sample,
              cv::Mat& out);
  // D stamped into `mask` (the eye's size, 0 wherever the caller wants 0: it only adds
  // 255s); returns the rectangle that holds them (empty: none, or an invalid sample).
  cv::Rect stamp(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_cam_board, const HapticSample& sample,
                 cv::Mat& mask) const;
  const DeviceModel& model() const { return model_; }

 private:
  DeviceModel model_;
};

}  // namespace imp::vhmr
