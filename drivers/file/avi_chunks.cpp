#include "drivers/file/avi_chunks.hpp"

#include <cstring>

namespace imp::drivers {
namespace {

using Bytes = std::vector<std::uint8_t>;

// A Motion-JPEG frame is far below this (a 2 x 4K side-by-side frame at high quality is
// ~10 MB); a size above it is a damaged header, not a frame.
constexpr std::uint32_t kMaxChunkBytes = 64u << 20;

std::uint32_t u32(const Bytes& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
         static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}
bool digit(std::uint8_t c) { return c >= '0' && c <= '9'; }

// A stream chunk's id: two digits (the stream) and dc/db (video) or wb (audio).
bool streamId(const Bytes& b, std::size_t at) {
  if (at + 4 > b.size() || !digit(b[at]) || !digit(b[at + 1])) return false;
  return (b[at + 2] == 'd' && (b[at + 3] == 'c' || b[at + 3] == 'b')) || (b[at + 2] == 'w' && b[at + 3] == 'b');
}
bool startsJpeg(const Bytes& b, std::size_t data, std::size_t size) {
  return size < 2 || data + 2 > b.size() || (b[data] == 0xFF && b[data + 1] == 0xD8);
}
bool isIndex(const Bytes& b, std::size_t at) { return at + 8 <= b.size() && std::memcmp(b.data() + at, "idx1", 4) == 0; }

// A chunk at `at` that lies whole in the file, of a plausible size, a compressed frame
// starting as JPEG does.
bool wholeChunk(const Bytes& b, std::size_t at) {
  if (at + 8 > b.size() || !streamId(b, at)) return false;
  const std::uint32_t size = u32(b, at + 4);
  if (size > kMaxChunkBytes || at + 8 + size > b.size()) return false;
  return b[at + 3] != 'c' || startsJpeg(b, at + 8, size);
}

// The last write of a killed run: a plausible header whose data the end of the file cut.
bool tornChunk(const Bytes& b, std::size_t at) {
  if (at + 8 > b.size()) return true;  // not even a whole header
  return streamId(b, at) && u32(b, at + 4) <= kMaxChunkBytes && (b[at + 3] != 'c' || startsJpeg(b, at + 8, 2));
}

// The next whole chunk or index after damage at `from`, or b.size().
std::size_t resync(const Bytes& b, std::size_t from) {
  for (std::size_t at = from; at + 8 <= b.size(); ++at)
    if (wholeChunk(b, at) || isIndex(b, at)) return at;
  return b.size();
}

// The frame a damaged header stood before, when [data, end) is one whole JPEG (SOI ... EOI,
// then the writer's zero padding): its size, else 0.
std::uint32_t salvagedJpeg(const Bytes& b, std::size_t data, std::size_t end) {
  if (end < data + 4 || end - data > kMaxChunkBytes || b[data] != 0xFF || b[data + 1] != 0xD8) return 0;
  std::size_t last = end;
  while (last > data && b[last - 1] == 0) --last;
  if (last < data + 4 || b[last - 2] != 0xFF || b[last - 1] != 0xD9) return 0;
  return static_cast<std::uint32_t>(last - data);
}

}  // namespace

AviWalk walkAviChunks(const Bytes& b, std::size_t first) {
  AviWalk w;
  std::size_t at = first;
  while (at < b.size()) {
    if (isIndex(b, at)) {
      w.finalized = w.skipped.empty();
      break;
    }
    if (wholeChunk(b, at)) {
      const std::uint32_t size = u32(b, at + 4);
      AviChunk c{{}, at + 8, size};
      std::memcpy(c.id, b.data() + at, 4);
      w.chunks.push_back(c);
      at += 8 + size + (size & 1);
      continue;
    }
    const std::size_t next = resync(b, at + 1);
    if (next == b.size() && tornChunk(b, at)) {
      w.tornBytes = b.size() - at;
      break;
    }
    w.skipped.push_back({at, next - at});
    if (const std::uint32_t size = streamId(b, at) ? salvagedJpeg(b, at + 8, next) : 0) {
      AviChunk c{{}, at + 8, size};
      std::memcpy(c.id, b.data() + at, 4);
      w.chunks.push_back(c);
    }
    w.unresynced = next == b.size();
    at = next;
  }
  w.end = at;
  return w;
}

}  // namespace imp::drivers
