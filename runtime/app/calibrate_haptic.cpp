#include "runtime/app/calibrate_haptic.hpp"

#include <iostream>

#include "runtime/app/command.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/pipeline/haptic_calibration_run.hpp"

namespace imp::app {
namespace {

void say(const std::string& line) { std::cerr << line << "\n"; }

int calibrateForceGain(const CalibrateHapticArgs& a, const ParamNode& config) {
  auto rig = buildRig(config, a.outDir);
  if (!rig) return reportError(rig.error(), exitCodeFor(rig.error()));
  haptics::ForceGainSettings settings;
  settings.loadN = a.forceGainKg > 0 ? a.forceGainKg * haptics::kStandardGravity : a.forceGainN;
  settings.stiffnessNpm = a.forceGainStiffness;
  auto result = pipeline::runForceGain(*rig, settings, a.timeoutS, say);
  if (!result) return reportError(result.error(), exitCodeFor(result.error()));
  const std::string text = pipeline::forceGainText(*result, config, rig->haptic->describe());
  if (auto s = files::writeAtomically(a.out, text); !s) return reportError(s.error(), kExitFailure);
  std::cout << text << "calibrate haptic: force gain ratio " << result->ratio << " -> " << a.out << "\n";
  return kExitOk;
}

}  // namespace

int calibrateHaptic(const CalibrateHapticArgs& a) {
  // Said before the 20 points are sampled, not after (issue 30).
  if (auto s = files::checkWritable(a.out); !s) return reportError(s.error(), kExitUsage);
  auto config = loadConfig(a.config);
  if (!config) return reportError(config.error(), kExitUsage);
  if (a.forceGainKg > 0 || a.forceGainN > 0) return calibrateForceGain(a, *config);
  auto product = product::ProductModel::parse(*config);
  if (!product) return reportError(product.error(), kExitUsage);
  if (!product->board) return reportError({ErrorCode::InvalidArgument, a.config + ": no `board:` to calibrate against"}, kExitUsage);
  const product::Board board = *product->board;
  auto rig = buildRig(*config, a.outDir);
  if (!rig) return reportError(rig.error(), exitCodeFor(rig.error()));
  haptics::SessionSettings settings;
  settings.samplesPerPoint = a.samplesPerPoint;
  std::unique_ptr<pipeline::CalibrationGuideFeed> view;
  if (!a.noGuide) {
    auto opened = pipeline::CalibrationGuideFeed::open(*rig, *config, board, a.outDir + "/guide", pipeline::steppedHapticClock(*rig) != nullptr);
    if (!opened) return reportError(opened.error(), exitCodeFor(opened.error()));
    view = std::move(*opened);
    std::cerr << "calibrate haptic: the HMD view goes to " << rig->display->describe() << "\n";
  }
  auto outcome = pipeline::runHapticCalibration(*rig, board, settings, a.timeoutS, say, view.get());
  if (!outcome) return reportError(outcome.error(), exitCodeFor(outcome.error()));
  if (view)
    std::cerr << "calibrate haptic: HMD view " << view->framesShown() << " frames (board tracked in "
              << view->framesTracked() << "), a snapshot of each point in " << a.outDir << "/guide/\n";
  view.reset();
  const std::string text = pipeline::calibrationFileText(*outcome);
  if (auto s = files::writeAtomically(a.out, text); !s) return reportError(s.error(), kExitFailure);
  std::cout << text << "calibrate haptic: " << outcome->fits.chosen << " fit -> " << a.out << "\n";
  return kExitOk;
}

CLI::App* addCalibrateHaptic(CLI::App& calibrate, CalibrateHapticArgs& a) {
  CLI::App* h = calibrate.add_subcommand("haptic", "Where the haptic device stands on the desk (stylus on board corners)");
  h->add_option("--config", a.config, "Run config with the rig (devices.haptic) and the board")->required();
  h->add_option("--out", a.out, "Calibration YAML to write (haptics.calibration names it)")->required();
  h->add_option("--samples", a.samplesPerPoint, "Move on by itself after this many samples of a point (0: only on button 2)")
      ->check(CLI::Range(0, 100));
  h->add_option("--timeout", a.timeoutS, "Give up after this many seconds")->check(finiteWithin(1, 86400));
  h->add_option("--out-dir", a.outDir, "Where the rig's file outputs and the guide's point snapshots go");
  h->add_flag("--no-guide", a.noGuide, "No HMD view (no camera needed): the corners are named on the console only");
  h->add_option("--force-gain-kg", a.forceGainKg, "Force-gain step instead: the mass (kg) of a weight to hang on the grip")
      ->check(finiteWithin(0.01, 5));
  h->add_option("--force-gain-n", a.forceGainN, "Force-gain step instead: press down with a spring scale to this many N")
      ->check(finiteWithin(0.1, 50))
      ->excludes("--force-gain-kg");
  h->add_option("--force-gain-stiffness", a.forceGainStiffness, "The spring (N/m) that holds the grip during the force-gain step")
      ->check(finiteWithin(50, 3000));
  return h;
}

}  // namespace imp::app
