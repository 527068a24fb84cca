#include "runtime/render/body_buffers.hpp"

#include <cstddef>

namespace imp::render {

void enableVertexLayout() {
  const std::size_t offsets[5] = {offsetof(Vertex, pos), offsetof(Vertex, normal), offsetof(Vertex, uv),
                                  offsetof(Vertex, color), offsetof(Vertex, kind)};
  const GLint sizes[5] = {3, 3, 2, 3, 2};
  for (GLuint a = 0; a < 5; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsets[a]));
  }
}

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
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.vertices.size() * sizeof(Vertex)), all.vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &ibo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.indices.size() * 4), all.indices.data(),
               GL_STATIC_DRAW);
  enableVertexLayout();
  glBindVertexArray(0);
  return glCheck("compositor: uploading the haptic scene's bodies");
}

void BodyBuffers::draw(std::size_t body) const {
  if (vao_ == 0 || body >= ranges_.size() || ranges_[body].count == 0) return;
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(ranges_[body].count), GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(ranges_[body].first * 4));
}

}  // namespace imp::render
