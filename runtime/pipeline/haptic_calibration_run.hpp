#pragma once
// `imp calibrate haptic` on a rig (dissertation §6.3.2): where the haptic device stands on
// the desk. The board's corners are asked for one by one; the user puts the stylus tip on
// each and presses the sample button (several times if liked), then the next button (which
// skips a point with no sample). The three least-squares fits (affine, similarity, rigid)
// come back with a residual per point; the better-conditioned one is the calibration.
//
// The force-gain step (runtime/haptics/force_gain.hpp) runs on the same device: how many
// newtons it makes per newton asked, and for a backend with a gain key (the Falcon's
// counts_per_nm) the value that makes the forces right.
//
// Both read the device once a millisecond: on the wall clock, or - where the device's time
// is a stepped clock (the simulated arm in fast pace) - by moving that clock themselves
// (hapticPace, haptic_setup.hpp).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"
#include "runtime/core/product/board.hpp"
#include "runtime/haptics/calibration_session.hpp"
#include "runtime/haptics/force_gain.hpp"
#include "runtime/pipeline/calibration_guide_feed.hpp"
#include "runtime/pipeline/haptic_setup.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::pipeline {

using Say = std::function<void(const std::string&)>;

struct HapticCalibrationOutcome {
  haptics::CalibrationFits fits;
  std::vector<haptics::CalibrationPoint> points;
};

// The session on the rig's haptic device (started here, stopped before returning) until
// every point is sampled or skipped, or `timeoutS` of device time passed. `say` gets one
// line per event (the point asked for, a sample taken); `view` (may be null) is updated
// after every reading.
Result<HapticCalibrationOutcome> runHapticCalibration(Rig& rig, const product::Board& board,
                                                      const haptics::SessionSettings& settings, double timeoutS,
                                                      const Say& say, CalibrationGuideFeed* view);

// The calibration file: T_board_base, the method and RMS, and as comments every fit and
// the residual of every point.
std::string calibrationFileText(const HapticCalibrationOutcome& outcome);

// The force-gain step on the rig's haptic device (started here, stopped before returning).
Result<haptics::ForceGainResult> runForceGain(Rig& rig, haptics::ForceGainSettings settings, double timeoutS,
                                              const Say& say);

// Its file: the ratio and what it was measured with, and - where the run config's haptic
// backend has a gain key (`runConfig`'s rig.devices.haptic) - the corrected gain.
std::string forceGainText(const haptics::ForceGainResult& result, const ParamNode& runConfig,
                          const std::string& device);

}  // namespace imp::pipeline
