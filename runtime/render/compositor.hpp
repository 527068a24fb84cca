#pragma once
// The compositor (dissertation 4.2.3): per eye, the camera image as background, the
// virtual product registered by the tracked pose with its display, LEDs and knob driven
// by the model's state and the hovered control lit, then the hand region in front
// where the hand mask is set (4.2.4). All compositing is done in shaders, on whatever
// GL context the surface gives: a window or the HMD (drawn in place, then swapped), or
// a headless one (drawn into a framebuffer object and read back for file/null displays).
#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hal/display.hpp"
#include "hal/gpu_surface.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/core/product/prototype.hpp"
#include "runtime/render/frame_readback.hpp"
#include "runtime/render/mesh.hpp"
#include "runtime/render/output_state.hpp"
#include "runtime/render/vhmr_pass.hpp"

namespace imp::render {

struct CompositorSettings {
  double nearM = 0.02, farM = 20.0;
  bool highlightHovered = true;
  bool handInFront = true;            // the occlusion pass; off shows the product over the hand
  std::string modelFile;              // a glTF body instead of the parametric box; empty = box
  Eigen::Isometry3d T_prototype_model = Eigen::Isometry3d::Identity();  // the glTF's frame
};

class BodyBuffers;

// A rigid body drawn beside the product: the haptic loop's virtual tool or a virtual
// object (6.7), one of the meshes given to setBodies(), at its pose in this eye.
struct BodyPose {
  int body = 0;
  Eigen::Isometry3d T_cam_body = Eigen::Isometry3d::Identity();
};

struct EyeScene {
  ImageView camera;        // Bgr8, the calibrated eye's size; empty (camera gone) = the eye drawn black
  ImageView handMask;      // Gray8 (255 = hand), same size; empty = nothing in front
  bool productVisible = false;
  Eigen::Isometry3d T_cam_prototype = Eigen::Isometry3d::Identity();
  std::span<const BodyPose> bodies;  // drawn whether or not the product is
  // The device erased, the tool and the corrected hand (vhmr_pass.hpp); null, or the
  // compositor without enableVhmr(): plain video - the degraded mode.
  const VhmrEye* vhmr = nullptr;
};

struct SceneState {
  EyeScene eyes[2];
  const OutputState* outputs = nullptr;  // null = all off
  int hoveredControl = -1;               // index into product::Prototype::controls
};

class Compositor {
 public:
  // `onScreen`: draw into the surface's default framebuffer (a window/KMS display);
  // else into an offscreen framebuffer whose pixels process() reads back. The surface
  // must be current on the calling thread, now and for every process().
  static Result<std::unique_ptr<Compositor>> create(GpuSurface& surface, bool onScreen,
                                                    const StereoCalibration& calibration,
                                                    const product::Prototype& model,
                                                    const CompositorSettings& settings);
  ~Compositor();
  Compositor(const Compositor&) = delete;
  Compositor& operator=(const Compositor&) = delete;

  // Draws both eyes. Read back: the frame's views are valid until the next process()
  // (RGBA, row 0 at the top). On screen: the frame says drawnOnSurface.
  Result<CompositedFrame> process(const SceneState& scene, TimestampNs captureTimestamp, std::uint64_t sequence);
  std::size_t triangleCount() const { return indexCount_ / 3; }
  // The bodies' meshes (each in its own frame), uploaded once; EyeScene::bodies says
  // which to draw where. Makes the surface current.
  Status setBodies(const std::vector<Mesh>& meshes);
  // The visuo-haptic passes (dissertation 6.6) from now on, for eyes whose scene has a
  // VhmrEye; `ibr` must outlive the compositor. Offscreen, or on a surface whose eye halves
  // are the camera's size (the IBR draws one camera pixel per framebuffer pixel).
  Status enableVhmr(ibr::IbrRenderer& ibr, const vhmr::ToolModel& tool);
  // On screen: from now on each process() can be followed by readBackDrawn(), which
  // queues the asynchronous copy of the frame it drew (FrameReadback, at `scale` of the
  // calibrated eye size). Offscreen frames are read back by process() itself.
  Status enableReadback(double scale);
  // Queues the copy of the frame the last process() drew on screen; `meta` travels with it.
  Status readBackDrawn(const PresentedFrame& meta);
  // Null unless enableReadback() was called: where finished copies are collected.
  FrameReadback* readback() { return readbackAsync_.get(); }
  // What the last process() drew with the IBR, per eye (zero where it did not run).
  const ibr::IbrStats& lastIbrStats(int eye) const { return ibrStats_[eye]; }

 private:
  struct Gl;
  Compositor(GpuSurface& surface, bool onScreen, const StereoCalibration& calibration,
             const CompositorSettings& settings);
  Status init(const product::Prototype& model);
  Status uploadMesh(const product::Prototype& model);
  void createTextures();
  Status createOffscreen();
  void setUniforms();
  Status upload(int eye, const EyeScene& scene);
  void drawEye(int eye, const SceneState& scene, int x, int y, int w, int h);
  void drawProduct(int eye, const SceneState& scene);
  void setLens(const CameraIntrinsics& intr);
  bool vhmrOn(int eye, const EyeScene& s, int w, int h) const;
  void drawBodies(const EyeScene& scene);

  GpuSurface& surface_;
  bool onScreen_;
  StereoCalibration calibration_;
  CompositorSettings settings_;
  std::unique_ptr<Gl> gl_;
  std::size_t indexCount_ = 0;
  int knobIndex_ = -1;
  Eigen::Vector3d knobCenter_ = Eigen::Vector3d::Zero(), knobAxis_ = Eigen::Vector3d::UnitZ();
  std::vector<std::uint8_t> readback_;
  std::unique_ptr<FrameReadback> readbackAsync_;
  bool hasMask_[2] = {false, false};
  std::unique_ptr<BodyBuffers> bodies_;
  std::unique_ptr<VhmrPass> vhmr_;
  ibr::IbrStats ibrStats_[2];
  Status drawStatus_;  // a VHMR pass that failed inside drawEye()
};

}  // namespace imp::render
