#pragma once
// The frame chunks of an AVI's 'movi' list, found even where a chunk header is damaged.
// A killed run leaves one torn chunk at the end, which is cut; a header whose size is wrong
// (a flipped bit, a disk error) would hide every frame after it, so the walk scans forward
// for the next chunk that is whole and plausible and goes on from there (issue 30: one bad
// size field made `imp recover-video` keep 0 of 2 complete frames).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace imp::drivers {

struct AviChunk {
  char id[4];              // "00dc", ...
  std::size_t data = 0;    // offset of its data in the file
  std::uint32_t size = 0;  // bytes of data (a pad byte follows an odd size)
};

struct AviWalk {
  std::vector<AviChunk> chunks;  // in file order; a frame whose header was damaged is rebuilt
  bool finalized = false;        // it ends in an index (idx1) and nothing was damaged
  std::size_t end = 0;           // where the kept part of the list ends (an index, a torn chunk)
  std::size_t tornBytes = 0;     // a chunk cut short by the end of the file: the last write
  struct Damage {
    std::size_t offset = 0, bytes = 0;
  };
  std::vector<Damage> skipped;   // damaged stretches a whole chunk came after
  bool unresynced = false;       // the last of `skipped` runs to the end: no chunk after it
};

// Walks the chunks from `first` (just after 'movi') to the end of `file`.
AviWalk walkAviChunks(const std::vector<std::uint8_t>& file, std::size_t first);

}  // namespace imp::drivers
