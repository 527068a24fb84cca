#include "runtime/behavior/raw_codec.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace imp::behavior {

namespace {

bool swapNeeded(ByteOrder order) {
  return (order == ByteOrder::Little) != (std::endian::native == std::endian::little);
}

void put(std::uint8_t* out, const void* value, std::size_t n, bool swap) {
  std::memcpy(out, value, n);
  if (swap) std::reverse(out, out + n);
}

void take(const std::uint8_t* in, void* value, std::size_t n, bool swap) {
  std::uint8_t tmp[8];
  std::memcpy(tmp, in, n);
  if (swap) std::reverse(tmp, tmp + n);
  std::memcpy(value, tmp, n);
}

}  // namespace

void encodeFrame(const RawFormat& format, std::span<const double> values, std::uint8_t* out) {
  const bool swap = swapNeeded(format.order);
  const std::size_t size = elementSize(format.type);
  for (std::size_t k = 0; k < values.size(); ++k, out += size) {
    const double v = std::isfinite(values[k]) ? values[k] : 0.0;
    switch (format.type) {
      case ElementType::Double: put(out, &v, 8, swap); break;
      case ElementType::Single: {
        const float f = static_cast<float>(v);
        put(out, &f, 4, swap);
        break;
      }
      case ElementType::Int32: {
        const auto i = static_cast<std::int32_t>(std::clamp(std::round(v), -2147483648.0, 2147483647.0));
        put(out, &i, 4, swap);
        break;
      }
      case ElementType::Uint8: *out = static_cast<std::uint8_t>(std::clamp(std::round(v), 0.0, 255.0)); break;
    }
  }
}

Status decodeFrame(const RawFormat& format, const std::uint8_t* in, std::span<double> values) {
  const bool swap = swapNeeded(format.order);
  const std::size_t size = elementSize(format.type);
  for (std::size_t k = 0; k < values.size(); ++k, in += size) {
    switch (format.type) {
      case ElementType::Double: take(in, &values[k], 8, swap); break;
      case ElementType::Single: {
        float f = 0;
        take(in, &f, 4, swap);
        values[k] = f;
        break;
      }
      case ElementType::Int32: {
        std::int32_t i = 0;
        take(in, &i, 4, swap);
        values[k] = i;
        break;
      }
      case ElementType::Uint8: values[k] = *in; break;
    }
    if (!std::isfinite(values[k]))
      return fail(ErrorCode::InvalidArgument, "element " + std::to_string(k + 1) + " of " + std::to_string(values.size()) + " (counted from 1) is not a finite number");
  }
  return {};
}

std::uint64_t echoedSequence(double seq) {
  if (!(seq > 0)) return 0;  // NaN too
  if (seq >= 18446744073709551616.0) return UINT64_MAX;
  return static_cast<std::uint64_t>(seq);
}

}  // namespace imp::behavior
