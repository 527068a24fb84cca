#pragma once
// A Mesh into a vertex array with the product program's attribute layout: the product's
// body and the virtual tool are drawn by the same program, so they share this.
#include <GLES3/gl3.h>

#include <cstddef>

#include "runtime/render/mesh.hpp"

namespace imp::render {

inline void uploadMeshBuffers(const Mesh& mesh, GLuint& vao, GLuint& vbo, GLuint& ibo) {
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)), mesh.vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * 4), mesh.indices.data(),
               GL_STATIC_DRAW);
  const std::size_t offsets[5] = {offsetof(Vertex, pos), offsetof(Vertex, normal), offsetof(Vertex, uv),
                                  offsetof(Vertex, color), offsetof(Vertex, kind)};
  const GLint sizes[5] = {3, 3, 2, 3, 2};
  for (GLuint a = 0; a < 5; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsets[a]));
  }
  glBindVertexArray(0);
}

}  // namespace imp::render
