#pragma once
// `imp calibrate haptic`: where the haptic device stands on the desk (dissertation
// §6.3.2). The board's corners are asked for one by one; the user puts the stylus tip
// on each and presses the sample button (several times if liked), then the next button
// (which skips a point with no sample). The three least-squares fits (affine,
// similarity, rigid) are reported with a residual per point; the better-conditioned is
// written as the YAML a run config's `haptics.calibration` names.
//
// The AR guidance: in the HMD view the asked-for corner flashes as a red ring
// (CalibrationGuideFeed); the console names it too, and alone with --no-guide.
//
// With --force-gain-kg M (a known weight hung on the grip) or --force-gain-n F (a
// spring scale pressed straight down to F), the force-gain step runs instead
// (runtime/haptics/force_gain.hpp): it measures how many newtons the device makes per
// newton asked and writes the ratio, and for a backend with a gain key (the Falcon's
// counts_per_nm) the value that makes the forces right. Until that is run on a
// device, its gain is the backend's default, unmeasured.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "runtime/core/product/board.hpp"
#include "runtime/haptics/calibration_session.hpp"
#include "runtime/haptics/force_gain.hpp"
#include "runtime/pipeline/calibration_guide_feed.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::app {

struct HapticCalibrationOutcome {
  haptics::CalibrationFits fits;
  std::vector<haptics::CalibrationPoint> points;
};

// The session on the rig's haptic device (started here, stopped before returning)
// until every point is sampled or skipped, or `timeoutS` of device time passed. On the
// simulated rig in fast pace it moves the simulated clock itself, a millisecond a
// reading. `say` gets one line per event (the point asked for, a sample taken); `view`
// (may be null) is updated after every reading.
Result<HapticCalibrationOutcome> runHapticCalibration(pipeline::Rig& rig, const product::Board& board,
                                                      const haptics::SessionSettings& settings, double timeoutS,
                                                      const std::function<void(const std::string&)>& say,
                                                      pipeline::CalibrationGuideFeed* view = nullptr);

// The calibration file: T_board_base, the method and RMS, and as comments every fit and
// the residual of every point.
std::string calibrationFileText(const HapticCalibrationOutcome& outcome);

struct CalibrateHapticArgs {
  std::string config, out;
  std::string outDir = "out/calibrate-haptic";
  int samplesPerPoint = 0;
  double timeoutS = 600;
  bool noGuide = false;
  double forceGainKg = 0, forceGainN = 0, forceGainStiffness = 300;
};
CLI::App* addCalibrateHaptic(CLI::App& calibrate, CalibrateHapticArgs& args);
int calibrateHaptic(const CalibrateHapticArgs& args);

// The force-gain step on the rig's haptic device (started here, stopped before
// returning), a reading a millisecond as runHapticCalibration does.
Result<haptics::ForceGainResult> runForceGain(pipeline::Rig& rig, haptics::ForceGainSettings settings, double timeoutS,
                                              const std::function<void(const std::string&)>& say);
int calibrateForceGain(const CalibrateHapticArgs& args, const ParamNode& config);

}  // namespace imp::app
