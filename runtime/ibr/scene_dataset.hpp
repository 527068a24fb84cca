#pragma once
// The scene capture dataset (dissertation §6.3.1, §6.4.1's static data): images of the
// background taken with the device off the desk, each with the camera pose the tracker
// gave, the calibration they were taken with and the geometric proxy. On disk:
//
//   DIR/manifest.yaml     format, image count and size, the files below, what it came from
//   DIR/calibration.yaml  the stereo calibration (OpenCV FileStorage)
//   DIR/poses.csv         index,file,eye,timestamp_ns,tracking,rms_px,tx,ty,tz,qw,qx,qy,qz
//                         (T_cam_board of the image's eye: board -> camera, metres)
//   DIR/proxy.yaml        the sampled proxy mesh (proxy_mesh.hpp)
//   DIR/images/NNNNNN.png the images, lossless
//
// The manifest is written last: a folder without one is an unfinished capture.
#include <Eigen/Geometry>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/image.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/ibr/proxy_mesh.hpp"

namespace imp::ibr {

struct CapturedView {
  std::string file;  // relative to the dataset folder
  int eye = 0;       // 0 left, 1 right
  TimestampNs timestamp = 0;
  std::string tracking;  // the tracking mode the pose came from: stereo, mono-left, mono-right
  double rmsPx = 0;      // the tracker's corner residual
  Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
};

struct SceneDataset {
  std::string dir;
  StereoCalibration calibration;
  ProxyMesh proxy;
  std::vector<CapturedView> views;
  std::string source;

  // Reads and checks everything but the pixels: the manifest, the calibration, the
  // proxy, every pose, and that every image is there, is a PNG and has the right size.
  // Errors name the file (and line or key).
  static Result<SceneDataset> load(const std::string& dir);
  // The image of view i, BGR; a file that does not decode is an error naming it.
  Result<cv::Mat> image(std::size_t i) const;
};

class DatasetWriter {
 public:
  // Refuses a folder that already holds a finished dataset (nothing is overwritten).
  static Result<DatasetWriter> create(const std::string& dir, const StereoCalibration& calibration,
                                      const ProxyMesh& proxy, std::string source);
  // Stores the image and its pose; `view.file` is chosen here.
  Status add(CapturedView view, const ImageView& bgr);
  // poses.csv, then the manifest.
  Status finish();
  std::size_t count() const { return views_.size(); }
  const std::vector<CapturedView>& views() const { return views_; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_, source_;
  cv::Size size_;
  std::vector<CapturedView> views_;
};

}  // namespace imp::ibr
