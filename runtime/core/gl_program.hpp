#pragma once
// GLSL ES 3.00 programs and GL error checks, for whatever draws with OpenGL ES: the
// compositor and the egl displays. A program that does not compile reports the
// driver's log with the shader's name; nothing throws. (Target imp_core_gl: only what
// draws links GLES.)
#include <GLES3/gl3.h>

#include <string>

#include "hal/result.hpp"

namespace imp {

// The first pending GL error after `what`, as an Error; ok when there is none.
Status glCheck(const std::string& what);

class GlProgram {
 public:
  GlProgram() = default;
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;
  GlProgram(GlProgram&& other) noexcept : id_(other.id_) { other.id_ = 0; }
  GlProgram& operator=(GlProgram&& other) noexcept;
  ~GlProgram();

  static Result<GlProgram> build(const std::string& name, const char* vertexSource, const char* fragmentSource);
  GLuint id() const { return id_; }
  // For a context that is gone: forgets the program without deleting it (its name
  // would otherwise be deleted in whatever context is current).
  void forget() { id_ = 0; }
  // -1 when the program has no such active uniform (GL then ignores the set).
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  explicit GlProgram(GLuint id) : id_(id) {}
  GLuint id_ = 0;
};

}  // namespace imp
