#include "runtime/core/raw_format.hpp"

namespace imp::behavior {

Result<ElementType> parseElementType(const std::string& text) {
  if (text == "double") return ElementType::Double;
  if (text == "single") return ElementType::Single;
  if (text == "int32") return ElementType::Int32;
  if (text == "uint8") return ElementType::Uint8;
  return fail(ErrorCode::InvalidArgument, "unknown element type '" + text + "' (double, single, int32, uint8)");
}

Result<ByteOrder> parseByteOrder(const std::string& text) {
  if (text == "little") return ByteOrder::Little;
  if (text == "big") return ByteOrder::Big;
  return fail(ErrorCode::InvalidArgument, "unknown byte order '" + text + "' (little, big)");
}

std::size_t elementSize(ElementType type) {
  switch (type) {
    case ElementType::Double: return 8;
    case ElementType::Single:
    case ElementType::Int32: return 4;
    case ElementType::Uint8: return 1;
  }
  return 8;
}

}  // namespace imp::behavior
