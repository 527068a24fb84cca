// A calibration file (OpenCV FileStorage YAML, stereo or single camera) as the rig reads it.
#include "runtime/core/calibration_io.hpp"
#include "tests/fuzz/fuzz_input.hpp"

IMP_FUZZ_ENTRY {
  static imp::fuzz::ScratchFile file(".yaml");
  const std::string& path = file.write(data, size);
  bool stereo = false;
  (void)imp::calibration::readStereoOrMono(path, &stereo);
  return 0;
}
