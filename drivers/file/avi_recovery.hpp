#pragma once
// Mending a Motion-JPEG AVI that was not finalized (the run was killed: SIGKILL, a power
// cut). OpenCV writes the index (idx1) and the sizes of the RIFF and 'movi' lists only
// when the file is closed, so a killed run leaves frames no player can seek. This keeps the
// frame chunks that are whole (avi_chunks.hpp: past a damaged header too), and writes them
// with the index and the sizes and frame counts the header lacks. Pure file work: no codec.
//
// It never destroys what it cannot put back: only when all it cuts is the torn last chunk
// (what a kill leaves) does the mended file replace the original, atomically. When it had
// to skip damaged data, the mended file goes beside it as NAME.recovered.avi and the
// original stays as it was - the damaged stretch may hold what a better tool still reads,
// and a second run on the same file (or on a `.orig` backup we would have renamed away)
// then finds the same bytes as the first.
#include <cstddef>
#include <string>
#include <vector>

#include "drivers/file/avi_chunks.hpp"
#include "hal/result.hpp"

namespace imp::drivers {

struct AviRecovery {
  std::size_t frames = 0;                // complete frame chunks kept
  std::size_t bytesCut = 0;              // a partial chunk at the end, removed
  bool wasFinalized = false;             // it had an index already: nothing done
  std::vector<AviWalk::Damage> skipped;  // damaged stretches skipped (byte offset, length)
  bool unresynced = false;               // the last skipped stretch runs to the end of the file
  std::string writtenTo;                 // the mended file: the original's path, or NAME.recovered.avi; "" none
};

Result<AviRecovery> recoverAvi(const std::string& path);

// Where a mended file goes when the original is kept: "dir/NAME.recovered.avi".
std::string recoveredPath(const std::string& path);

}  // namespace imp::drivers
