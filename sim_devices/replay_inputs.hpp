#pragma once
// The glove switch and the knob of a recording (`imp run --record DIR`, a study
// session's raw/ folder): DIR/inputs.csv holds every event with the camera frame it
// was read in; here each comes back when the replay camera hands out that frame
// (ReplayCursor), with its recorded timestamp, so a replayed run presses the same
// controls in the same frames.
#include <memory>
#include <string>
#include <vector>

#include "hal/encoder.hpp"
#include "hal/registry.hpp"
#include "hal/switch.hpp"
#include "sim_devices/replay_cursor.hpp"

namespace imp::sim {

struct RecordedInput {
  std::uint64_t frame = 0;
  bool isSwitch = true;
  SwitchEvent press;
  EncoderEvent turn;
};

// DIR/inputs.csv; errors name the file and line. A recording without the file (made
// before inputs were recorded) has no inputs.
Result<std::vector<RecordedInput>> readRecordedInputs(const std::string& dir);

Result<std::unique_ptr<Switch>> makeReplaySwitch(const DeviceRequest& request);
Result<std::unique_ptr<Encoder>> makeReplayEncoder(const DeviceRequest& request);

}  // namespace imp::sim
