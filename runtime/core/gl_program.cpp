#include "runtime/core/gl_program.hpp"

#include <vector>

namespace imp {
namespace {

const char* glErrorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "unknown GL error";
  }
}

Result<GLuint> compile(const std::string& name, GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  glDeleteShader(shader);
  return fail(ErrorCode::Internal, "shader '" + name + (type == GL_VERTEX_SHADER ? ".vert" : ".frag") +
                                       "' does not compile: " + log.data());
}

}  // namespace

Status glCheck(const std::string& what) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return {};
  while (glGetError() != GL_NO_ERROR) {
  }
  return fail(ErrorCode::Internal, what + ": " + glErrorName(e));
}

GlProgram& GlProgram::operator=(GlProgram&& other) noexcept {
  if (this != &other) {
    if (id_ != 0) glDeleteProgram(id_);
    id_ = other.id_;
    other.id_ = 0;
  }
  return *this;
}

GlProgram::~GlProgram() {
  if (id_ != 0) glDeleteProgram(id_);
}

Result<GlProgram> GlProgram::build(const std::string& name, const char* vertexSource, const char* fragmentSource) {
  auto vs = compile(name, GL_VERTEX_SHADER, vertexSource);
  if (!vs) return std::unexpected(vs.error());
  auto fs = compile(name, GL_FRAGMENT_SHADER, fragmentSource);
  if (!fs) {
    glDeleteShader(*vs);
    return std::unexpected(fs.error());
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, *vs);
  glAttachShader(program, *fs);
  glLinkProgram(program);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == GL_TRUE) return GlProgram(program);
  char log[1024] = {};
  glGetProgramInfoLog(program, sizeof log, nullptr, log);
  glDeleteProgram(program);
  return fail(ErrorCode::Internal, "program '" + name + "' does not link: " + log);
}

}  // namespace imp
