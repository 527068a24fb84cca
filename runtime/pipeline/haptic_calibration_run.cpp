#include "runtime/pipeline/haptic_calibration_run.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

#include "runtime/haptics/calibration_fit.hpp"
#include "runtime/haptics/haptic_calibration.hpp"

namespace imp::pipeline {
namespace {

constexpr double kReadPeriodS = 0.001;

// The next read `t` seconds after the start: the simulated clock moved there, or the wall
// clock waited for.
void waitUntil(const PaceTo& pace, std::chrono::steady_clock::time_point wallStart, double t) {
  if (pace) pace(t);
  else std::this_thread::sleep_until(wallStart + std::chrono::duration<double>(t));
}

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
Status drive(HapticDevice& device, const PaceTo& pace, haptics::CalibrationSession& session, double timeoutS,
             CalibrationGuideFeed* view, const Say& say) {
  using E = haptics::CalibrationSession::Event;
  const auto wallStart = std::chrono::steady_clock::now();
  say(describePoint(session));
  for (double t = 0; !session.done(); t += kReadPeriodS) {
    if (t > timeoutS)
      return fail(ErrorCode::Timeout, "calibrate haptic: " + std::to_string(session.points().size() - session.currentIndex()) +
                                          " points left after " + std::to_string(timeoutS) + " s (--timeout)");
    waitUntil(pace, wallStart, t);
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
Status driveForceGain(HapticDevice& device, const PaceTo& pace, haptics::ForceGainSession& session, double timeoutS,
                      const Say& say) {
  using Phase = haptics::ForceGainSession::Phase;
  const auto wallStart = std::chrono::steady_clock::now();
  say("force gain: hands off the grip, nothing on it: it is held where it is");
  for (double t = 0; !session.finished(); t += kReadPeriodS) {
    if (t > timeoutS) return fail(ErrorCode::Timeout, "calibrate haptic: force gain not done after " + std::to_string(timeoutS) + " s (--timeout)");
    waitUntil(pace, wallStart, t);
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

}  // namespace

Result<HapticCalibrationOutcome> runHapticCalibration(Rig& rig, const product::Board& board,
                                                      const haptics::SessionSettings& settings, double timeoutS,
                                                      const Say& say, CalibrationGuideFeed* view) {
  if (!rig.haptic || !(rig.haptic->limits().maxForceN > 0))
    return fail(ErrorCode::NotFound, "calibrate haptic: the rig has no haptic device (devices.haptic absent or null)");
  haptics::CalibrationSession session(haptics::boardCorners(board), settings);
  if (session.points().empty()) return fail(ErrorCode::InvalidArgument, "calibrate haptic: the board has no tags");
  if (auto s = rig.haptic->start(); !s) return std::unexpected(s.error());
  (void)rig.haptic->commandForce(Eigen::Vector3d::Zero());  // no force while the user is asked to move
  const Status driven = drive(*rig.haptic, hapticPace(rig), session, timeoutS, view, say);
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

Result<haptics::ForceGainResult> runForceGain(Rig& rig, haptics::ForceGainSettings settings, double timeoutS,
                                              const Say& say) {
  if (!rig.haptic || !(rig.haptic->limits().maxForceN > 0))
    return fail(ErrorCode::NotFound, "calibrate haptic: the rig has no haptic device (devices.haptic absent or null)");
  settings.maxForceN = rig.haptic->limits().maxForceN;
  haptics::ForceGainSession session(settings);
  if (auto s = rig.haptic->start(); !s) return std::unexpected(s.error());
  const Status driven = driveForceGain(*rig.haptic, hapticPace(rig), session, timeoutS, say);
  (void)rig.haptic->commandForce(Eigen::Vector3d::Zero());
  (void)rig.haptic->stop();
  if (!driven) return std::unexpected(driven.error());
  if (!session.result()) return fail(ErrorCode::InvalidArgument, "calibrate haptic: " + session.failure());
  return *session.result();
}

std::string forceGainText(const haptics::ForceGainResult& r, const ParamNode& runConfig, const std::string& device) {
  const std::optional<RigGain> gain = rigGain(runConfig);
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

}  // namespace imp::pipeline
