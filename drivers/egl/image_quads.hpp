#pragma once
// Shows CPU images on a GL display: a frame the compositor composited in memory
// (drawnOnSurface false) still has to reach the window or the HMD. Uploads each eye
// into a texture and draws it into its half of framebuffer 0 with a tiny GLES 3 shader.
#include <GLES3/gl3.h>

#include <memory>

#include "hal/gpu_surface.hpp"
#include "hal/image.hpp"
#include "runtime/core/gl_program.hpp"

namespace imp::drivers::egl {

class ImageQuads {
 public:
  // Compiles the shader; the display's context must be current.
  static Result<std::unique_ptr<ImageQuads>> create();
  ImageQuads(const ImageQuads&) = delete;
  ImageQuads& operator=(const ImageQuads&) = delete;
  ~ImageQuads();  // needs the same context current
  // For a context that cannot be made current any more: its GL objects go with it, and
  // the destructor must not delete names in whatever context is current instead.
  void forget();

  // Left eye into the left half of `target`, right eye into the right half, each
  // stretched to its half. Gray8, Rgb8, Bgr8 and Rgba8; any stride.
  Status draw(const ImageView& left, const ImageView& right, SurfaceSize target);

 private:
  ImageQuads() = default;
  struct Eye {
    GLuint texture = 0;
    int width = 0, height = 0;
    PixelFormat format = PixelFormat::Gray8;
    bool allocated = false;
  };
  Status upload(Eye& eye, const ImageView& image);

  GlProgram program_;
  GLuint vertexArray_ = 0;
  Eye eyes_[2];
};

}  // namespace imp::drivers::egl
