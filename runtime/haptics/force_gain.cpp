#include "runtime/haptics/force_gain.hpp"

#include <cmath>
#include <cstdio>

namespace imp::haptics {
namespace {

// A ratio outside this range is a set-up error (no load hung, the wrong button, the
// wrong `up`), not a gain: libnifalcon's gain and Novint's traces differ by 2-4x.
constexpr double kMinRatio = 0.1, kMaxRatio = 10;

}  // namespace

ForceGainSession::ForceGainSession(ForceGainSettings settings) : settings_(std::move(settings)) {
  settings_.up.normalize();
}

// Averages over [start + settle, start + settle + measure]; true once the window is full.
bool ForceGainSession::measure(Window& w, const HapticState& s, double t, double sag) {
  if (t < w.start + settings_.settleS) return false;
  w.force += s.appliedForce.dot(settings_.up);
  w.sag += sag;
  ++w.n;
  if (t < w.start + settings_.settleS + settings_.measureS) return false;
  w.force /= w.n, w.sag /= w.n;
  return true;
}

void ForceGainSession::finish() {
  ForceGainResult r;
  r.unloadedN = unloaded_.force, r.loadedN = loaded_.force, r.loadN = settings_.loadN;
  r.ratio = (loaded_.force - unloaded_.force) / settings_.loadN;
  r.sagM = loaded_.sag - unloaded_.sag;
  if (!(r.ratio > kMinRatio && r.ratio < kMaxRatio)) {
    char text[240];
    std::snprintf(text, sizeof text,
                  "force gain: the load changed the holding force by %.3g N for a %.3g N load (ratio %.3g, outside "
                  "[%.1f, %.0f]): was the load hung on the grip before the button, straight down?",
                  r.loadedN - r.unloadedN, r.loadN, r.ratio, kMinRatio, kMaxRatio);
    failure_ = text;
    phase_ = Phase::Failed;
    return;
  }
  result_ = r;
  phase_ = Phase::Done;
}

Eigen::Vector3d ForceGainSession::update(const HapticState& s, double t) {
  if (finished()) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d p = s.T_base_tip.translation();
  if (!started_) started_ = true, anchor_ = p, unloaded_.start = t;
  const bool pressed = (s.buttons & settings_.loadedButton) && !(lastButtons_ & settings_.loadedButton);
  lastButtons_ = s.buttons;
  const double sag = (anchor_ - p).dot(settings_.up);
  if (phase_ == Phase::HoldUnloaded && measure(unloaded_, s, t, sag)) phase_ = Phase::WaitForLoad;
  else if (phase_ == Phase::WaitForLoad && pressed) phase_ = Phase::HoldLoaded, loaded_.start = t;
  else if (phase_ == Phase::HoldLoaded && measure(loaded_, s, t, sag)) finish();
  if (finished()) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d f = settings_.stiffnessNpm * (anchor_ - p) - settings_.dampingNspm * s.tipVelocity;
  // Past the limit the device clamps, which is harmless while the load swings in but
  // makes a measurement meaningless: only a window that saturates fails.
  const Window& w = phase_ == Phase::HoldLoaded ? loaded_ : unloaded_;
  const bool measuring = phase_ != Phase::WaitForLoad && t >= w.start + settings_.settleS;
  if (measuring && settings_.maxForceN > 0 && f.norm() > settings_.maxForceN) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "force gain: holding the grip takes more than the device's %.3g N (a lighter load, or a stiffer "
                  "--force-gain-stiffness for less sag)", settings_.maxForceN);
    failure_ = text;
    phase_ = Phase::Failed;
    return Eigen::Vector3d::Zero();
  }
  return f;
}

double correctedGain(double current, const ForceGainResult& r) { return current * r.ratio; }

}  // namespace imp::haptics
