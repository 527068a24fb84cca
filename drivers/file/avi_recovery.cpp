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

void put32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v >> (8 * k));
}
void append32(Bytes& b, std::uint32_t v) {
  b.resize(b.size() + 4);
  put32(b, b.size() - 4, v);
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

Result<Bytes> readRegularFile(const std::string& path) {
  // Reading a folder through a filebuf throws (ios_failure, "Is a directory") instead of
  // failing the stream; a FIFO would block: only a regular file is read (issue 30).
  std::error_code ec;
  const auto kind = std::filesystem::status(path, ec).type();
  if (kind == std::filesystem::file_type::not_found) return fail(ErrorCode::NotFound, path + ": no such file");
  if (kind != std::filesystem::file_type::regular)
    return fail(ErrorCode::InvalidArgument, path + ": not a regular file (an AVI file is expected)");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::NotFound, path + ": cannot open");
  return Bytes((std::istreambuf_iterator<char>(in)), {});
}

// The header as it was, then the kept chunks one after another, then their index; the
// sizes and frame counts the header lacks filled in.
Bytes rebuilt(const Bytes& b, const Layout& layout, const AviWalk& walk) {
  Bytes out(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(layout.movi + 4));
  Bytes index;
  for (const AviChunk& c : walk.chunks) {
    // idx1: per frame its id, keyframe flag (every MJPEG frame is one), offset from 'movi', size.
    index.insert(index.end(), c.id, c.id + 4);
    append32(index, 0x10);
    append32(index, static_cast<std::uint32_t>(out.size() - layout.movi));
    append32(index, c.size);
    out.insert(out.end(), c.id, c.id + 4);
    append32(out, c.size);
    out.insert(out.end(), b.begin() + static_cast<std::ptrdiff_t>(c.data),
               b.begin() + static_cast<std::ptrdiff_t>(c.data + c.size));
    if (c.size & 1) out.push_back(0);
  }
  put32(out, layout.movi - 4, static_cast<std::uint32_t>(out.size() - layout.movi));  // the 'movi' list
  out.insert(out.end(), {'i', 'd', 'x', '1'});
  append32(out, static_cast<std::uint32_t>(index.size()));
  out.insert(out.end(), index.begin(), index.end());
  put32(out, 4, static_cast<std::uint32_t>(out.size() - 8));  // RIFF
  const auto frames = static_cast<std::uint32_t>(walk.chunks.size());
  if (layout.avih) put32(out, layout.avih + 16, frames);  // dwTotalFrames
  if (layout.strh) put32(out, layout.strh + 32, frames);  // dwLength
  if (layout.dmlh) put32(out, layout.dmlh, frames);
  return out;
}

}  // namespace

std::string recoveredPath(const std::string& path) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + ".recovered.avi")).string();
}

Result<AviRecovery> recoverAvi(const std::string& path) {
  auto b = readRegularFile(path);
  if (!b) return std::unexpected(b.error());
  auto layout = findLayout(*b, path);
  if (!layout) return std::unexpected(layout.error());
  const AviWalk walk = walkAviChunks(*b, layout->movi + 4);
  AviRecovery r;
  r.wasFinalized = walk.finalized;
  if (walk.finalized) return r;  // closed properly: leave it
  r.frames = walk.chunks.size();
  r.bytesCut = walk.tornBytes;
  r.skipped = walk.skipped;
  r.unresynced = walk.unresynced;
  if (r.frames == 0 && !r.skipped.empty()) return r;  // nothing to keep, the original as it was
  r.writtenTo = r.skipped.empty() ? path : recoveredPath(path);
  const Bytes out = rebuilt(*b, *layout, walk);
  if (auto s = files::writeAtomically(r.writtenTo, std::string_view(reinterpret_cast<const char*>(out.data()), out.size()));
      !s)
    return fail(ErrorCode::Io, r.writtenTo + ": cannot write the mended file: " + s.error().message);
  return r;
}

}  // namespace imp::drivers
