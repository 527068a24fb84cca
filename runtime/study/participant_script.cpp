#include "runtime/study/participant_script.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace imp::study {
namespace {

// The fingertip's path, as the hand-written scenarios have it (config/sim/scenarios): it
// hovers 2 cm above a button, descends until it touches the panel (2 mm: the finger's
// surface on the button), the switch closes a frame after it arrives - the hand stage has
// seen it over the button by then - holds, and lifts back.
constexpr double kHoverM = 0.020;
constexpr double kTouchM = 0.002;
constexpr double kDescendS = 0.20, kCloseAfterS = 0.04, kHoldS = 0.18, kLiftS = 0.25;
// A knob is gripped, not poked: the fingertip waits beside it, off every control.
constexpr double kBesideKnobM = 0.035, kAboveKnobM = 0.030;
constexpr double kGripS = 0.15, kNoticeOvershootS = 0.40;
// Between tasks: the hand goes back to rest, the LCD settles, the operator reads the result.
constexpr double kLetGoS = 0.8, kSettleS = 2.0, kGapS = 1.0;
// The session starts with the tracker locking on; an operator types one answer in this long.
constexpr double kLeadInS = 1.0, kAnswerS = 0.6, kTailS = 1.0;
constexpr double kHeadKeyEveryS = 3.0;

// The glove and camera of config/sim/scenarios (the green glove of config/vision).
constexpr const char* kHandYaml =
    "  color_rgb: [40, 170, 70]\n  finger_radius: 0.008\n  finger_length: 0.075\n  palm_radius: 0.028\n"
    "  pointing: [-0.50, 0.75, -0.40]\n";

// Normal samples from mt19937_64 by Box-Muller: the standard fixes the engine's sequence
// but not std::normal_distribution's, and a plan must be the same on every machine.
class Sampler {
 public:
  explicit Sampler(std::uint64_t seed) : rng_(seed) {}
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double normal(const Spread& s, double lo, double hi) {
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    return std::clamp(s.mean + s.sd * z, lo, hi);
  }
  bool chance(double p) { return uniform() < p; }
  std::size_t pick(std::size_t n) { return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n))); }

 private:
  std::mt19937_64 rng_;
};

struct Keyframe {
  double t;
  Eigen::Vector3d p;
};

class PlanBuilder {
 public:
  PlanBuilder(const Study& study, const product::Prototype& prototype, const Skill& skill, std::uint64_t seed)
      : study_(study), prototype_(prototype), skill_(skill), seed_(seed), rng_(seed), headRng_(seed ^ 0x9e3779b97f4a7c15ull) {}
  Result<ParticipantPlan> build();

 private:
  void holdUntil(double t);
  void moveTo(const Eigen::Vector3d& p, double durationS);
  void press(const product::Control& button, const std::string& task, bool slip);
  void turn(const product::Control& knob, int detents, const std::string& task);
  Status doTask(const Task& task);
  void maybeSlip(const Task& task);
  void answer(Questionnaire::When when);
  void act(OperatorAction a) {
    a.atS = t_;
    plan_.operatorActions.push_back(std::move(a));
  }
  std::string headYaml();
  std::string scenarioYaml();

  const Study& study_;
  const product::Prototype& prototype_;
  const Skill& skill_;
  std::uint64_t seed_;
  Sampler rng_, headRng_;  // the head's sway apart, so it never shifts the hand's plan
  double t_ = 0;
  std::vector<Keyframe> tip_;
  std::vector<std::pair<double, double>> presses_;  // at, hold
  struct Turn {
    double at, duration;
    int counts;
  };
  std::vector<Turn> turns_;
  ParticipantPlan plan_;
};

// The rest pose: in front of the panel's near edge, right of centre, above every control.
Eigen::Vector3d restPosition() { return {0.100, -0.160, 0.080}; }

void PlanBuilder::holdUntil(double t) {
  if (t > tip_.back().t + 0.005) tip_.push_back({t, tip_.back().p});
  t_ = std::max(t_, t);
}

void PlanBuilder::moveTo(const Eigen::Vector3d& p, double durationS) {
  holdUntil(t_);
  t_ += std::max(durationS, 0.05);
  tip_.push_back({t_, p});
}

void PlanBuilder::press(const product::Control& button, const std::string& task, bool slip) {
  const Eigen::Vector3d hover = button.center + button.normal * kHoverM;
  moveTo(hover, rng_.normal(skill_.stepS, 0.3, 10.0));
  moveTo(button.center + button.normal * kTouchM, kDescendS);
  const double close = t_ + kCloseAfterS;
  presses_.emplace_back(close, kHoldS);
  plan_.inputs.push_back({close, task, button.id, 0, slip});
  if (slip) {
    t_ = close;
    act({0, "mark", task, "scripted slip: pressed " + button.id, "", "", 0});
  }
  holdUntil(close + kHoldS + 0.02);
  moveTo(hover, kLiftS);
}

void PlanBuilder::turn(const product::Control& knob, int detents, const std::string& task) {
  const Eigen::Vector3d beside = knob.center + knob.u * kBesideKnobM - knob.v * (kBesideKnobM / 2) + knob.normal * kAboveKnobM;
  moveTo(beside, rng_.normal(skill_.stepS, 0.3, 10.0));
  const int overshoot = static_cast<int>(std::lround(rng_.normal(skill_.knobOvershootDetents, 0, 20)));
  const int direction = detents > 0 ? 1 : -1;
  const double rate = skill_.knobDetentsPerS;
  const double at = t_ + kGripS;
  const double duration = (std::abs(detents) + overshoot) / rate;
  turns_.push_back({at, duration, (detents + direction * overshoot) * knob.countsPerDetent});
  plan_.inputs.push_back({at, task, knob.id, detents, false});
  double end = at + duration;
  if (overshoot > 0) {  // sees the display past the value, and turns back
    const double back = end + kNoticeOvershootS;
    turns_.push_back({back, overshoot / rate, -direction * overshoot * knob.countsPerDetent});
    end = back + overshoot / rate;
  }
  holdUntil(end + kGripS);
}

void PlanBuilder::maybeSlip(const Task& task) {
  if (task.slips.empty() || !rng_.chance(skill_.slipP)) return;
  const std::string& id = task.slips[rng_.pick(task.slips.size())];
  if (const product::Control* c = prototype_.find(id)) press(*c, task.id, true);
}

Status PlanBuilder::doTask(const Task& task) {
  act({0, "next-task", task.id, "", "", "", 0});
  holdUntil(t_ + rng_.normal(skill_.readS, 0.5, 60.0));
  if (task.script.empty()) {  // nothing to do but wait for the time limit
    holdUntil(t_ + task.timeLimitS + kGapS);
    return {};
  }
  for (const ScriptStep& step : task.script) {
    const product::Control* c = prototype_.find(step.control);
    if (c == nullptr)
      return fail(ErrorCode::InvalidArgument, task.where + ": no control '" + step.control + "' in prototype '" + prototype_.name + "'");
    maybeSlip(task);
    if (step.kind == ScriptStep::Kind::Turn) turn(*c, step.detents, task.id);
    else press(*c, task.id, false);
  }
  moveTo(restPosition(), kLetGoS);
  holdUntil(t_ + kSettleS + kGapS);
  return {};
}

// Answers sampled from the skill; an item the skill does not know (a profile question)
// around the middle of the scale. Rounded and clamped to the scale, as on paper.
void PlanBuilder::answer(Questionnaire::When when) {
  for (const Questionnaire& q : study_.questionnaires) {
    if (q.when != when) continue;
    for (const QuestionItem& item : q.items) {
      const auto known = skill_.answers.find(item.id);
      const Spread s = known != skill_.answers.end() ? known->second
                                                      : Spread{(q.scaleMin + q.scaleMax) / 2, (q.scaleMax - q.scaleMin) / 4};
      const double value = std::clamp(std::round(rng_.normal(s, -1e9, 1e9)), q.scaleMin, q.scaleMax);
      act({0, "answer", "", "", q.id, item.id, value});
      t_ += kAnswerS;
    }
  }
}

std::string format(const char* fmt, double a, double b, double c, double d = 0) {
  char line[160];
  std::snprintf(line, sizeof line, fmt, a, b, c, d);
  return line;
}

// The head sways a little around a pose that looks at the panel from the participant's seat.
std::string PlanBuilder::headYaml() {
  const Eigen::Vector3d target = prototype_.T_board_prototype * Eigen::Vector3d(0, -0.01, -0.02);
  const Eigen::Vector3d seat = target + Eigen::Vector3d(0, -0.43, 0.42);
  std::string out = "head:\n  keyframes:\n";
  const Spread sway{0, 0.012}, gaze{0, 0.004};
  for (double t = 0;; t += kHeadKeyEveryS) {
    const double at = std::min(t, plan_.durationS);
    Eigen::Vector3d p = seat, q = target;
    for (int i = 0; i < 3; ++i) {
      p[i] += headRng_.normal(sway, -0.03, 0.03);
      q[i] += headRng_.normal(gaze, -0.01, 0.01);
    }
    out += format("    - {t: %.3f, position: [%.4f, %.4f, %.4f], ", at, p.x(), p.y(), p.z()) +
           format("look_at: [%.4f, %.4f, %.4f]}\n", q.x(), q.y(), q.z());
    if (at >= plan_.durationS) break;
  }
  return out;
}

std::string PlanBuilder::scenarioYaml() {
  std::string out = "# A scripted participant of study '" + study_.name + "' (seed " + std::to_string(seed_) +
                    "), made by planParticipant.\npace: realtime\nseed: " + std::to_string(seed_ % 1000000007ull) +
                    "\ndesk_color_rgb: [96, 84, 72]\n" + headYaml() + "hand:\n" + kHandYaml + "  fingertip:\n";
  for (const Keyframe& k : tip_) out += format("    - {t: %.3f, position: [%.4f, %.4f, %.4f]}\n", k.t, k.p.x(), k.p.y(), k.p.z());
  out += presses_.empty() ? "switch:\n  presses: []\n" : "switch:\n  presses:\n";
  for (const auto& [at, hold] : presses_) out += format("    - {at: %.3f, hold: %.3f}\n", at, hold, 0);
  out += turns_.empty() ? "encoder:\n  turns: []\n" : "encoder:\n  turns:\n";
  for (const Turn& turn : turns_) {
    char line[96];
    std::snprintf(line, sizeof line, "    - {at: %.3f, duration: %.3f, counts: %d}\n", turn.at, turn.duration, turn.counts);
    out += line;
  }
  return out;
}

Result<ParticipantPlan> PlanBuilder::build() {
  tip_.push_back({0.0, restPosition()});
  t_ = kLeadInS;
  answer(Questionnaire::When::Before);
  for (const Task& task : study_.tasks)
    if (auto s = doTask(task); !s) return std::unexpected(s.error());
  answer(Questionnaire::When::After);
  act({0, "stop-session", "", "", "", "", 0});
  holdUntil(t_ + kTailS);
  plan_.durationS = t_;
  plan_.scenarioYaml = scenarioYaml();
  return std::move(plan_);
}

}  // namespace

Result<ParticipantPlan> planParticipant(const Study& study, const product::Prototype& prototype, const Skill& skill,
                                        std::uint64_t seed) {
  if (study.tasks.empty()) return fail(ErrorCode::InvalidArgument, study.file + ": a study without tasks has nothing to plan");
  PlanBuilder builder(study, prototype, skill, seed);
  return builder.build();
}

}  // namespace imp::study
