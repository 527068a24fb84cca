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
// The sessions are runtime/pipeline/haptic_calibration_run.hpp's; this file is the command.
#include <CLI/CLI.hpp>
#include <string>


namespace imp::app {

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

}  // namespace imp::app
