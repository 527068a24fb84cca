#include "runtime/render/vhmr_pass.hpp"

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "runtime/core/image_mat.hpp"
#include "runtime/render/mesh_buffers.hpp"
#include "runtime/vhmr/hand_shift.hpp"

namespace imp::render {
namespace {

// A capsule's body as a closed cylinder: at desk distances the end caps' rounding is
// under a pixel, and the hand covers the handle's end anyway.
void appendCapsule(MeshBuilder& b, const vhmr::ToolCapsule& c, const PartTag& tag) {
  const Eigen::Vector3d axis = c.to - c.from;
  if (axis.norm() < 1e-6) return;
  b.cylinder(c.from, axis.normalized(), c.radius, axis.norm(), tag, 24);
}

}  // namespace

VhmrEye vhmrEyeFrom(const vhmr::EyeMasks& m, const Eigen::Isometry3d& T_cam_board, bool toolVisible) {
  VhmrEye v;
  v.T_cam_board = T_cam_board;
  // ImageView is a non-owning view; the masks' data is not written through it.
  v.repaint = toView(const_cast<cv::Mat&>(m.repaint), PixelFormat::Gray8);
  v.handFront = m.handFront.empty() ? ImageView{} : toView(const_cast<cv::Mat&>(m.handFront), PixelFormat::Gray8);
  const cv::Point shift = vhmr::wholePixels(m.shiftPx);
  v.handShiftPx[0] = shift.x;
  v.handShiftPx[1] = shift.y;
  v.toolVisible = toolVisible;
  v.T_cam_tool = m.T_cam_tool;
  return v;
}

Result<std::unique_ptr<VhmrPass>> VhmrPass::create(ibr::IbrRenderer& ibr, const vhmr::ToolModel& tool) {
  std::unique_ptr<VhmrPass> pass(new VhmrPass(ibr));
  pass->uploadTool(tool);
  if (auto s = glCheck("vhmr: uploading the virtual tool"); !s) return std::unexpected(s.error());
  return pass;
}

VhmrPass::~VhmrPass() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &vbo_);
  glDeleteBuffers(1, &ibo_);
}

void VhmrPass::uploadTool(const vhmr::ToolModel& tool) {
  if (!tool.present) return;
  Mesh mesh;
  MeshBuilder builder(mesh);
  const Eigen::Vector3f rgb(tool.rgb[0] / 255.0f, tool.rgb[1] / 255.0f, tool.rgb[2] / 255.0f);
  appendCapsule(builder, tool.handle, {PartKind::Plain, 0, rgb * 0.8f});
  appendCapsule(builder, tool.shaft, {PartKind::Plain, 0, rgb});
  toolIndices_ = mesh.indices.size();
  uploadMeshBuffers(mesh, vao_, vbo_, ibo_);
}

Result<ibr::IbrStats> VhmrPass::background(int eye, const VhmrEye& v, const ImageView& camera, int x, int y,
                                           bool flipY) {
  ibr::IbrView view;
  view.eye = eye;
  view.T_cam_board = v.T_cam_board;
  view.removalMask = v.repaint;
  view.live = camera;
  auto stats = ibr_.draw(view, x, y, flipY);
  // The proxy's depth must not hide the product or the tool: they are in front of the room.
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, camera.width, camera.height);
  glClearDepthf(1.0f);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  return stats;
}

void VhmrPass::tool(const GlProgram& product, const VhmrEye& v) {
  if (!v.toolVisible || toolIndices_ == 0) return;
  glm::mat4 m(1.0f);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(v.T_cam_tool.matrix()(r, c));
  glUseProgram(product.id());
  glUniformMatrix4fv(product.uniform("uCamFromProto"), 1, GL_FALSE, glm::value_ptr(m));
  glUniform1i(product.uniform("uHovered"), -1);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(toolIndices_), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace imp::render
