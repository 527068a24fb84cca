// An .fmu file (a zip: libzip, then modelDescription.xml, then the binary's place) opened as
// the behaviour stage opens it - unpacked into a temp folder that must be gone afterwards.
#include <filesystem>

#include "runtime/behavior/fmu_archive.hpp"
#include "tests/fuzz/fuzz_input.hpp"

IMP_FUZZ_ENTRY {
  static imp::fuzz::ScratchFile file(".fmu");
  auto fmu = imp::behavior::FmuArchive::open(file.write(data, size));
  if (!fmu) return 0;
  const std::string dir = (*fmu)->unpackDir();
  (void)(*fmu)->resourceUri();
  fmu->reset();
  // A temp folder left per input would fill /tmp during a long fuzz run (issue 17).
  if (std::filesystem::exists(dir)) std::abort();
  return 0;
}
