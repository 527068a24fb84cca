#pragma once
// The compositor's visuo-haptic passes (dissertation 6.6): per eye, the background with
// the device erased - the image-based background drawn by runtime/ibr over the repaint
// mask B and faded into the live image across its one-triangle ring - and the virtual
// tool at the virtual tool pose. The compositor then draws the product and, last, the
// corrected hand (shifted by S, in front of the tool only over its handle). An eye
// without a VhmrEye is drawn as before: plain video, the degraded mode.
#include <Eigen/Geometry>
#include <memory>

#include "hal/image.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/core/gl_program.hpp"
#include "runtime/ibr/ibr_renderer.hpp"
#include "runtime/vhmr/eye_masks.hpp"
#include "runtime/vhmr/tool_model.hpp"

namespace imp::render {

struct VhmrEye {
  Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
  ImageView repaint;    // B, Gray8 at the eye's size: where the IBR rebuilds the background (required)
  ImageView handFront;  // the corrected hand to draw in front (already shifted); empty: none
  int handShiftPx[2] = {0, 0};  // its pixels come from the camera at p - shift
  bool toolVisible = false;
  Eigen::Isometry3d T_cam_tool = Eigen::Isometry3d::Identity();  // the virtual tool
};

// What the compositor draws from one eye's masks (views of them: they must outlive the frame).
VhmrEye vhmrEyeFrom(const vhmr::EyeMasks& masks, const Eigen::Isometry3d& T_cam_board, bool toolVisible);

class VhmrPass {
 public:
  // `ibr` stays owned by the caller and must outlive the pass; the GL context current.
  static Result<std::unique_ptr<VhmrPass>> create(ibr::IbrRenderer& ibr, const vhmr::ToolModel& tool);
  ~VhmrPass();
  VhmrPass(const VhmrPass&) = delete;
  VhmrPass& operator=(const VhmrPass&) = delete;

  // The live image with the IBR over B, into the viewport at (x, y); leaves the depth
  // buffer cleared there for the virtual graphics.
  Result<ibr::IbrStats> background(int eye, const VhmrEye& v, const ImageView& camera, int x, int y, bool flipY);
  // The virtual tool with the product program, whose lens uniforms are already the eye's.
  void tool(const GlProgram& product, const VhmrEye& v);

 private:
  VhmrPass(ibr::IbrRenderer& ibr) : ibr_(ibr) {}
  void uploadTool(const vhmr::ToolModel& tool);

  ibr::IbrRenderer& ibr_;
  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0;
  std::size_t toolIndices_ = 0;
};

}  // namespace imp::render
