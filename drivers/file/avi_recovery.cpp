#include "drivers/file/avi_recovery.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "runtime/core/file_write.hpp"

namespace imp::drivers {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::uint32_t u32(const Bytes& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
         static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}
void put32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v >> (8 * k));
}
bool is(const Bytes& b, std::size_t at, const char* fourcc) {
  return at + 4 <= b.size() && std::memcmp(b.data() + at, fourcc, 4) == 0;
}
// The first chunk `fourcc` at or after `from` (chunks only, no lists), or 0.
std::size_t findChunk(const Bytes& b, std::size_t from, std::size_t end, const char* fourcc) {
  for (std::size_t at = from; at + 8 <= end; ++at)
    if (is(b, at, fourcc)) return at;
  return 0;
}

struct Layout {
  std::size_t movi = 0;   // offset of the 'movi' fourcc (after LIST + size)
  std::size_t avih = 0, strh = 0, dmlh = 0;  // their data, 0 when absent
};

Result<Layout> findLayout(const Bytes& b, const std::string& path) {
  if (b.size() < 12 || !is(b, 0, "RIFF") || !is(b, 8, "AVI "))
    return fail(ErrorCode::InvalidArgument, path + ": not an AVI file (no RIFF 'AVI ' header)");
  Layout l;
  for (std::size_t at = 12; at + 12 <= b.size(); at += 4) {
    if (is(b, at, "LIST") && is(b, at + 8, "movi")) {
      l.movi = at + 8;
      break;
    }
  }
  if (l.movi == 0) return fail(ErrorCode::InvalidArgument, path + ": no 'movi' list: no frame was written");
  if (const std::size_t a = findChunk(b, 12, l.movi, "avih")) l.avih = a + 8;
  if (const std::size_t s = findChunk(b, 12, l.movi, "strh")) l.strh = s + 8;
  if (const std::size_t d = findChunk(b, 12, l.movi, "dmlh")) l.dmlh = d + 8;
  return l;
}

}  // namespace

Result<AviRecovery> recoverAvi(const std::string& path) {
  // Reading a folder through a filebuf throws (ios_failure, "Is a directory") instead of
  // failing the stream; a FIFO would block: only a regular file is read (issue 30).
  std::error_code ec;
  const auto kind = std::filesystem::status(path, ec).type();
  if (kind == std::filesystem::file_type::not_found) return fail(ErrorCode::NotFound, path + ": no such file");
  if (kind != std::filesystem::file_type::regular)
    return fail(ErrorCode::InvalidArgument, path + ": not a regular file (an AVI file is expected)");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::NotFound, path + ": cannot open");
  Bytes b((std::istreambuf_iterator<char>(in)), {});
  auto layout = findLayout(b, path);
  if (!layout) return std::unexpected(layout.error());
  AviRecovery r;
  // Walk the frame chunks after 'movi' while they are whole.
  std::vector<std::pair<std::size_t, std::uint32_t>> chunks;  // offset of the chunk id, data size
  std::size_t at = layout->movi + 4;
  while (at + 8 <= b.size()) {
    if (is(b, at, "idx1")) return r.wasFinalized = true, r;  // closed properly: leave it
    const std::uint32_t size = u32(b, at + 4);
    const std::size_t next = at + 8 + size + (size & 1);
    if (next > b.size() || b[at + 2] != 'd') break;  // cut mid-chunk, or not a video chunk
    chunks.emplace_back(at, size);
    at = next;
  }
  r.frames = chunks.size();
  r.bytesCut = b.size() - at;
  b.resize(at);
  // idx1: per frame its id, keyframe flag (every MJPEG frame is one), offset from 'movi', size.
  Bytes index(8 + 16 * chunks.size());
  std::memcpy(index.data(), "idx1", 4);
  put32(index, 4, static_cast<std::uint32_t>(16 * chunks.size()));
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    std::memcpy(index.data() + 8 + 16 * k, b.data() + chunks[k].first, 4);
    put32(index, 8 + 16 * k + 4, 0x10);
    put32(index, 8 + 16 * k + 8, static_cast<std::uint32_t>(chunks[k].first - layout->movi));
    put32(index, 8 + 16 * k + 12, chunks[k].second);
  }
  put32(b, layout->movi - 4, static_cast<std::uint32_t>(b.size() - layout->movi));  // the 'movi' list
  b.insert(b.end(), index.begin(), index.end());
  put32(b, 4, static_cast<std::uint32_t>(b.size() - 8));  // RIFF
  const auto frames = static_cast<std::uint32_t>(chunks.size());
  if (layout->avih) put32(b, layout->avih + 16, frames);  // dwTotalFrames
  if (layout->strh) put32(b, layout->strh + 32, frames);  // dwLength
  if (layout->dmlh) put32(b, layout->dmlh, frames);
  if (auto s = files::writeAtomically(path, std::string_view(reinterpret_cast<const char*>(b.data()), b.size())); !s)
    return fail(ErrorCode::Io, path + ": cannot write the mended file: " + s.error().message);
  return r;
}

}  // namespace imp::drivers
