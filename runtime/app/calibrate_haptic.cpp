#include "runtime/app/calibrate_haptic.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

#include "runtime/pipeline/calibration_guide_feed.hpp"
#include "runtime/app/command.hpp"
#include "runtime/app/haptics_setup.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/haptics/haptic_calibration.hpp"
#include "sim_devices/sim_clock.hpp"

namespace imp::app {
namespace {

constexpr double kReadPeriodS = 0.001;

std::string describePoint(const haptics::CalibrationSession& session) {
  const haptics::CalibrationPoint* p = session.current();
  char line[200];
  std::snprintf(line, sizeof line,
                "point %zu/%zu: %s at board (%.4f, %.4f, %.4f) m - tip on it, button 1 samples, button 2 next/skip",
                session.currentIndex() + 1, session.points().size(), p->name.c_str(), p->board.x(), p->board.y(),
                p->board.z());
  return line;
}

// Reads the device once a millisecond (moving the simulated clock itself in fast pace).
// The HMD view, when there is one, is updated after each reading (it takes a frame only
// when one is due).
Status drive(HapticDevice& device, const std::shared_ptr<sim::SimClock>& fast, haptics::CalibrationSession& session,
             double timeoutS, pipeline::CalibrationGuideFeed* view, const std::function<void(const std::string&)>& say) {
  using E = haptics::CalibrationSession::Event;
  const double start = fast ? fast->now() : 0;
  const auto wallStart = std::chrono::steady_clock::now();
  say(describePoint(session));
  for (double t = 0; !session.done(); t += kReadPeriodS) {
    if (t > timeoutS)
      return fail(ErrorCode::Timeout, "calibrate haptic: " + std::to_string(session.points().size() - session.currentIndex()) +
                                          " points left after " + std::to_string(timeoutS) + " s (--timeout)");
    if (fast) fast->advanceTo(start + t);
    else std::this_thread::sleep_until(wallStart + std::chrono::duration<double>(t));
    auto state = device.readState();
    if (!state) return std::unexpected(state.error());
    const E e = session.update(*state);
    if (e == E::Sampled) say("  sample " + std::to_string(session.current()->samples.size()));
    if (e == E::Skipped) say("  skipped (no sample)");
    if ((e == E::Advanced || e == E::Skipped) && !session.done()) say(describePoint(session));
    if (view != nullptr)
      if (auto s = view->update(t, session); !s) return s;
  }
  return {};
}

std::string fitLine(const haptics::FitResult& f) {
  char line[200];
  std::snprintf(line, sizeof line, "#   %-10s rms %.3f mm, max %.3f mm, condition %.3g%s\n", f.method.c_str(), f.rmsMm,
                f.maxMm, f.condition, f.method == "similarity" ? (", scale " + std::to_string(f.scale)).c_str() : "");
  return line;
}

}  // namespace

Result<HapticCalibrationOutcome> runHapticCalibration(pipeline::Rig& rig, const product::Board& board,
                                                      const haptics::SessionSettings& settings, double timeoutS,
                                                      const std::function<void(const std::string&)>& say,
                                                      pipeline::CalibrationGuideFeed* view) {
  if (!rig.haptic || !(rig.haptic->limits().maxForceN > 0))
    return fail(ErrorCode::NotFound, "calibrate haptic: the rig has no haptic device (devices.haptic absent or null)");
  haptics::CalibrationSession session(haptics::boardCorners(board), settings);
  if (session.points().empty()) return fail(ErrorCode::InvalidArgument, "calibrate haptic: the board has no tags");
  if (auto s = rig.haptic->start(); !s) return std::unexpected(s.error());
  (void)rig.haptic->commandForce(Eigen::Vector3d::Zero());  // no force while the user is asked to move
  const Status driven = drive(*rig.haptic, fastSimClock(rig), session, timeoutS, view, say);
  (void)rig.haptic->stop();
  if (!driven) return std::unexpected(driven.error());
  auto fits = haptics::fitCalibration(session.pairs());
  if (!fits) return std::unexpected(fits.error());
  return HapticCalibrationOutcome{*fits, session.points()};
}

std::string calibrationFileText(const HapticCalibrationOutcome& o) {
  const haptics::FitResult& used = o.fits.chosen == "affine" ? o.fits.affine : o.fits.rigid;
  haptics::HapticCalibration c;
  c.T_board_base = o.fits.T_board_base;
  c.method = o.fits.chosen;
  c.rmsMm = used.rmsMm;
  c.points = static_cast<int>(used.residualMm.size());
  std::string text = haptics::formatHapticCalibration(c);
  text += "# Written by `imp calibrate haptic`. The fits (the better-conditioned of affine and rigid is used):\n";
  text += fitLine(o.fits.affine) + fitLine(o.fits.similarity) + fitLine(o.fits.rigid);
  text += "# Residual per point (" + o.fits.chosen + " fit), mm:\n";
  std::size_t k = 0;
  char line[160];
  for (const haptics::CalibrationPoint& p : o.points) {
    if (p.samples.empty()) {
      text += "#   " + p.name + ": skipped\n";
      continue;
    }
    std::snprintf(line, sizeof line, "#   %s: %.3f (%zu samples)\n", p.name.c_str(), used.residualMm[k++], p.samples.size());
    text += line;
  }
  return text;
}

namespace {

// Where the rig config sets the backend's gain, and its value: the falcon backend's
// counts_per_nm (its default, 10000, is drivers/falcon/falcon_device.hpp's). Other
// backends have no gain key; the ratio alone says how far their forces are off.
struct RigGain {
  std::string where;
  double value = 0;
  bool set = false;
};
std::optional<RigGain> rigGain(const ParamNode& config) {
  auto haptic = config.atPath({"rig", "devices", "haptic"});
  if (!haptic) return std::nullopt;
  auto backend = (*haptic)->getOr<std::string>("backend", "");
  if (!backend || *backend != "falcon") return std::nullopt;
  const ParamNode* key = (*haptic)->find("counts_per_nm");
  auto value = (*haptic)->getOr<double>("counts_per_nm", 10000);
  if (!value) return std::nullopt;
  return RigGain{key ? key->where() : (*haptic)->where() + ".counts_per_nm", *value, key != nullptr};
}

// Reads and commands once a millisecond until the session ends (moving the simulated
// clock itself in fast pace), saying when to put the load on.
Status driveForceGain(HapticDevice& device, const std::shared_ptr<sim::SimClock>& fast, haptics::ForceGainSession& session,
                      double timeoutS, const std::function<void(const std::string&)>& say) {
  using Phase = haptics::ForceGainSession::Phase;
  const double start = fast ? fast->now() : 0;
  const auto wallStart = std::chrono::steady_clock::now();
  say("force gain: hands off the grip, nothing on it: it is held where it is");
  for (double t = 0; !session.finished(); t += kReadPeriodS) {
    if (t > timeoutS) return fail(ErrorCode::Timeout, "calibrate haptic: force gain not done after " + std::to_string(timeoutS) + " s (--timeout)");
    if (fast) fast->advanceTo(start + t);
    else std::this_thread::sleep_until(wallStart + std::chrono::duration<double>(t));
    auto state = device.readState();
    if (!state) return std::unexpected(state.error());
    const Phase before = session.phase();
    if (auto applied = device.commandForce(session.update(*state, t)); !applied) return std::unexpected(applied.error());
    if (before != Phase::WaitForLoad && session.phase() == Phase::WaitForLoad)
      say("force gain: now hang the weight on the grip (or press straight down with the spring scale to its force), "
          "let it settle, then press button 1");
  }
  return {};
}

std::string forceGainText(const haptics::ForceGainResult& r, const std::optional<RigGain>& gain, const std::string& device) {
  char text[900];
  int n = std::snprintf(text, sizeof text,
                        "# Written by `imp calibrate haptic --force-gain-*` on %s.\n"
                        "force_gain:\n  ratio: %.4f  # newtons asked per newton made; a gain is right times this\n"
                        "  load_n: %.4f\n  unloaded_n: %.4f\n  loaded_n: %.4f\n  sag_mm: %.2f\n",
                        device.c_str(), r.ratio, r.loadN, r.unloadedN, r.loadedN, r.sagM * 1000);
  if (gain && n > 0 && n < static_cast<int>(sizeof text))
    std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n),
                  "# Measured: counts_per_nm: %.0f  (%s: %.0f%s)\n", haptics::correctedGain(gain->value, r),
                  gain->where.c_str(), gain->value, gain->set ? "" : ", the backend's unmeasured default");
  return text;
}

}  // namespace

Result<haptics::ForceGainResult> runForceGain(pipeline::Rig& rig, haptics::ForceGainSettings settings, double timeoutS,
                                              const std::function<void(const std::string&)>& say) {
  if (!rig.haptic || !(rig.haptic->limits().maxForceN > 0))
    return fail(ErrorCode::NotFound, "calibrate haptic: the rig has no haptic device (devices.haptic absent or null)");
  settings.maxForceN = rig.haptic->limits().maxForceN;
  haptics::ForceGainSession session(settings);
  if (auto s = rig.haptic->start(); !s) return std::unexpected(s.error());
  const Status driven = driveForceGain(*rig.haptic, fastSimClock(rig), session, timeoutS, say);
  (void)rig.haptic->commandForce(Eigen::Vector3d::Zero());
  (void)rig.haptic->stop();
  if (!driven) return std::unexpected(driven.error());
  if (!session.result()) return fail(ErrorCode::InvalidArgument, "calibrate haptic: " + session.failure());
  return *session.result();
}

int calibrateForceGain(const CalibrateHapticArgs& a, const ParamNode& config) {
  auto rig = buildRig(config, a.outDir);
  if (!rig) return reportError(rig.error(), exitCodeFor(rig.error()));
  haptics::ForceGainSettings settings;
  settings.loadN = a.forceGainKg > 0 ? a.forceGainKg * haptics::kStandardGravity : a.forceGainN;
  settings.stiffnessNpm = a.forceGainStiffness;
  auto result = runForceGain(*rig, settings, a.timeoutS, [](const std::string& s) { std::cerr << s << "\n"; });
  if (!result) return reportError(result.error(), exitCodeFor(result.error()));
  const std::string text = forceGainText(*result, rigGain(config), rig->haptic->describe());
  if (auto s = files::writeAtomically(a.out, text); !s) return reportError(s.error(), kExitFailure);
  std::cout << text << "calibrate haptic: force gain ratio " << result->ratio << " -> " << a.out << "\n";
  return kExitOk;
}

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
    auto opened = pipeline::CalibrationGuideFeed::open(*rig, *config, board, a.outDir + "/guide", fastSimClock(*rig) != nullptr);
    if (!opened) return reportError(opened.error(), exitCodeFor(opened.error()));
    view = std::move(*opened);
    std::cerr << "calibrate haptic: the HMD view goes to " << rig->display->describe() << "\n";
  }
  auto outcome = runHapticCalibration(*rig, board, settings, a.timeoutS, [](const std::string& s) { std::cerr << s << "\n"; },
                                      view.get());
  if (!outcome) return reportError(outcome.error(), exitCodeFor(outcome.error()));
  if (view)
    std::cerr << "calibrate haptic: HMD view " << view->framesShown() << " frames (board tracked in "
              << view->framesTracked() << "), a snapshot of each point in " << a.outDir << "/guide/\n";
  view.reset();
  const std::string text = calibrationFileText(*outcome);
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
