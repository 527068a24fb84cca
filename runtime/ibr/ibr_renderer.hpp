#pragma once
// Image-based rendering of the background (dissertation §3.2) in OpenGL ES 3: the
// captured images in one texture array, the proxy's triangles drawn with view-dependent
// texture mapping (ibr_geometry.hpp, the §3.2.5 shader), only over a removal mask's
// IBR-subset and its one-triangle ring, faded into the live image across the ring
// (§6.6.3). The compositor calls draw() on its own framebuffer; previews, tests and
// benchmarks call render(), which draws offscreen and reads the pixels back.
#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "hal/gpu_surface.hpp"
#include "hal/image.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/ibr/ibr_geometry.hpp"
#include "runtime/ibr/scene_dataset.hpp"

namespace imp::ibr {

enum class IbrOutput {
  Background,  // the synthetic background
  BlendField,  // each source in its colour (Fig. 3.6, 6.1)
};

struct IbrView {
  int eye = 0;  // whose calibrated intrinsics the view has
  Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
  ImageView removalMask;  // Gray8 at the view's size; empty: the whole proxy, no ring
  ImageView live;         // Bgr8 drawn under the IBR; empty: draw() keeps the framebuffer, render() clears
  IbrOutput output = IbrOutput::Background;
};

struct IbrSettings {
  GeometrySettings geometry;
  double farM = 20;
};

class IbrRenderer {
 public:
  // `capacity`: the most captured images it will hold (the texture array's layers),
  // each of the calibration's size. The GL context must be current, now and for every call.
  static Result<std::unique_ptr<IbrRenderer>> create(const StereoCalibration& calibration, ProxyMesh proxy,
                                                     int capacity, const IbrSettings& settings = {});
  ~IbrRenderer();
  IbrRenderer(const IbrRenderer&) = delete;
  IbrRenderer& operator=(const IbrRenderer&) = delete;

  // A captured image (Bgr8) taken by `eye` from T_cam_board.
  Status addSource(const ImageView& bgr, int eye, const Eigen::Isometry3d& T_cam_board);
  // Every view of a capture dataset, decoded one at a time (an image that does not
  // decode is an error naming its file).
  Status addDataset(const SceneDataset& dataset);
  std::size_t sourceCount() const { return sources_.size(); }
  int capacity() const { return capacity_; }
  const std::vector<SourceView>& sources() const { return sources_; }

  // Into the bound framebuffer, viewport (x, y, w, h) of the view's size, flipY as the
  // compositor's (1: image row 0 at framebuffer row 0). Uses and clears the depth buffer
  // within the viewport; the colour is blended over what is there (or over `live`).
  Result<IbrStats> draw(const IbrView& view, int x, int y, bool flipY);
  // Into its own framebuffer and read back: RGBA, row 0 at the top; alpha is the IBR's
  // coverage (1 on the subset, fading over the ring, 0 where nothing was drawn).
  Result<cv::Mat> render(const IbrView& view, IbrStats* stats = nullptr);
  const IbrGeometry& geometry() const { return geometry_; }

 private:
  struct Gl;
  IbrRenderer(const StereoCalibration& calibration, ProxyMesh proxy, int capacity, const IbrSettings& settings);
  Status init();
  void setSourceUniforms();
  void setViewUniforms(const CameraIntrinsics& intr, const Eigen::Isometry3d& T_cam_board, bool flipY);
  Status drawLive(const ImageView& live, int x, int y, bool flipY);

  StereoCalibration calibration_;
  IbrSettings settings_;
  int capacity_;
  IbrGeometry geometry_;
  std::vector<SourceView> sources_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace imp::ibr
