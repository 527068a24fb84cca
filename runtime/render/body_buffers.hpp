#pragma once
// The GL buffers of the rigid bodies drawn beside the product - the haptic loop's
// virtual tool and objects (dissertation §6.7) - each mesh in its own frame, all in one
// vertex and index buffer, drawn one by one at the pose the frame gives it.
#include <cstddef>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/gl_program.hpp"
#include "runtime/render/mesh.hpp"

namespace imp::render {

class BodyBuffers {
 public:
  BodyBuffers() = default;
  ~BodyBuffers();
  BodyBuffers(const BodyBuffers&) = delete;
  BodyBuffers& operator=(const BodyBuffers&) = delete;

  // With the compositor's context current; the vertex layout is the product's.
  Status upload(const std::vector<Mesh>& meshes);
  std::size_t count() const { return ranges_.size(); }
  // With the product program in use and its projection set.
  void draw(std::size_t body) const;

 private:
  struct Range {
    std::size_t first = 0, count = 0;
  };
  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0;
  std::vector<Range> ranges_;
};

}  // namespace imp::render
