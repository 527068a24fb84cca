#pragma once
// The element type and byte order of the "raw" wire format (Simulink's Instrument
// Control TCP/IP Send/Receive blocks), as a prototype's behaviour section names them.
// The codec itself is the behaviour stage's (runtime/behavior/raw_codec.hpp).
#include <cstddef>
#include <string>

#include "hal/result.hpp"

namespace imp::behavior {

enum class ElementType { Double, Single, Int32, Uint8 };
enum class ByteOrder { Little, Big };

Result<ElementType> parseElementType(const std::string& text);
Result<ByteOrder> parseByteOrder(const std::string& text);
std::size_t elementSize(ElementType type);

struct RawFormat {
  ElementType type = ElementType::Double;
  ByteOrder order = ByteOrder::Big;  // the Simulink blocks' default; a config must say it anyway
  std::size_t frameBytes(std::size_t elements) const { return elements * elementSize(type); }
};

}  // namespace imp::behavior
