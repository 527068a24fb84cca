#pragma once
// Mending a Motion-JPEG AVI that was not finalized (the run was killed: SIGKILL, a power
// cut). OpenCV writes the index (idx1) and the sizes of the RIFF and 'movi' lists only
// when the file is closed, so a killed run leaves frames no player can seek. This walks
// the frame chunks that are complete, cuts what follows, and writes the index and the
// sizes and frame counts the header lacks. Pure file work: no codec.
#include <cstddef>
#include <string>

#include "hal/result.hpp"

namespace imp::drivers {

struct AviRecovery {
  std::size_t frames = 0;          // complete frame chunks kept
  std::size_t bytesCut = 0;        // a partial chunk at the end, removed
  bool wasFinalized = false;       // it had an index already: nothing done
};

Result<AviRecovery> recoverAvi(const std::string& path);

}  // namespace imp::drivers
