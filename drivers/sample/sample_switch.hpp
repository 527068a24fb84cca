#pragma once
// drivers/sample: a complete, minimal backend to copy (as Monado's drivers/sample).
// It is a glove Switch whose presses are lines read from a FIFO or stdin ("press" /
// "1" and "release" / "0"), debounced by the HAL's shared rule: handy on a desk with
// no glove, and small enough to read in one go.
//
// To make a backend of your own from it (README "Extending" has the whole recipe):
//   1. cp -r drivers/sample drivers/<name>; rename the files, the namespace
//      imp::drivers::sample, the CMake target imp_driver_sample and the backend name
//      "sample" in register.hpp.
//   2. Add one line to drivers/CMakeLists.txt: imp_driver(<name>), or
//      imp_driver(<name> <FOUND_VARIABLE>) after a find_package/pkg_check_modules for
//      its library.
// That is all: the composition root calls imp::drivers::<name>::registerBackends()
// for every driver built in (runtime/app/registered_drivers.cmake), and a rig config
// selects it with `backend: <name>`. Include hal/ and runtime/core/ only; link your
// library PRIVATE in your folder's CMakeLists.txt, nowhere else.
#include <memory>
#include <string>

#include "hal/param_tree.hpp"
#include "hal/switch.hpp"

namespace imp::drivers::sample {

// The device's part of a rig config: `{backend: sample, path: /tmp/imp-glove, debounce_ms: 5}`.
// `path` "-" reads stdin; anything else must be a FIFO (mkfifo) or a regular file.
struct SampleSwitchConfig {
  std::string path = "-";
  TimestampNs debounceNs = 5'000'000;
};
Result<SampleSwitchConfig> parseSampleSwitchConfig(const ParamNode& params);

// Opens `config.path` without blocking (a FIFO with no writer yet is fine: presses come
// when one opens it); errors name the path.
Result<std::unique_ptr<Switch>> openSampleSwitch(const std::string& name, const SampleSwitchConfig& config);

}  // namespace imp::drivers::sample
