#include "runtime/render/body_buffers.hpp"

#include <cstddef>

#include "runtime/render/mesh_buffers.hpp"

namespace imp::render {

BodyBuffers::~BodyBuffers() {
  if (vao_ == 0) return;
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &vbo_);
  glDeleteBuffers(1, &ibo_);
}

Status BodyBuffers::upload(const std::vector<Mesh>& meshes) {
  if (vao_ != 0) return fail(ErrorCode::InvalidState, "compositor: the bodies are uploaded once");
  Mesh all;
  for (const Mesh& m : meshes) {
    ranges_.push_back({all.indices.size(), m.indices.size()});
    all.append(m);
  }
  if (all.indices.empty()) return {};
  uploadMeshBuffers(all, vao_, vbo_, ibo_);  // the product program's vertex layout
  return glCheck("compositor: uploading the haptic scene's bodies");
}

void BodyBuffers::draw(std::size_t body) const {
  if (vao_ == 0 || body >= ranges_.size() || ranges_[body].count == 0) return;
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(ranges_[body].count), GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(ranges_[body].first * 4));
}

}  // namespace imp::render
