#pragma once
// Images cross stage boundaries as views over pooled memory: no allocation per frame.
#include <cstddef>
#include <cstdint>

namespace imp {

enum class PixelFormat : std::uint8_t { Gray8, Rgb8, Bgr8, Rgba8, Yuyv };

constexpr int bytesPerPixel(PixelFormat f) {
  switch (f) {
    case PixelFormat::Gray8: return 1;
    case PixelFormat::Rgb8:
    case PixelFormat::Bgr8: return 3;
    case PixelFormat::Rgba8: return 4;
    case PixelFormat::Yuyv: return 2;
  }
  return 0;
}

const char* toString(PixelFormat f);

struct ImageView {
  int width = 0;
  int height = 0;
  std::size_t stride = 0;  // bytes per row
  PixelFormat format = PixelFormat::Gray8;
  std::uint8_t* data = nullptr;

  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
  std::uint8_t* row(int y) const { return data + static_cast<std::size_t>(y) * stride; }
  std::size_t sizeBytes() const { return stride * static_cast<std::size_t>(height); }
};

}  // namespace imp
