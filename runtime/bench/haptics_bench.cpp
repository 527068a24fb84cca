#include "runtime/bench/haptics_bench.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <random>
#include <thread>

#include "runtime/bench/plot.hpp"
#include "runtime/bench/timer_floor.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/haptics/haptic_stats.hpp"
#include "runtime/haptics/timer_probe.hpp"
#include "runtime/pipeline/haptic_setup.hpp"

namespace imp::bench {
namespace {

using json::Json;

constexpr double kStallMs = 20;  // how long an injected stall lasts

// The run config in real time, the null display, and the hand pulling the stylus to a
// new random place every 0.3..1 s (base frame: around the workspace, below the desk,
// into the hot mixer's side) for `seconds`.
Status randomizedRun(ParamNode& config, double seconds, unsigned seed) {
  config::setPace(config, "realtime");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-0.09, 0.09), y(-0.30, -0.10), z(-0.05, 0.10), dwell(0.3, 1.0);
  std::string targets = "[{t: 0, position: [0, -0.17, 0.06]}";
  char item[128];
  for (double t = 1.0; t < seconds; t += dwell(rng)) {
    std::snprintf(item, sizeof item, ", {t: %.3f, position: [%.4f, %.4f, %.4f]}", t, x(rng), y(rng), z(rng));
    targets += item;
  }
  auto hand = config::parseYaml("{stiffness: 200, damping: 5, targets: " + targets + "]}", "bench:scenario.haptic.hand");
  if (!hand) return std::unexpected(hand.error());
  auto found = config.at("scenario");
  if (!found) return std::unexpected(found.error());
  ParamNode scenario = **found;
  // The scenario's own haptic keys (e.g. the motors' rated_force_n) stay; the hand is the bench's.
  const ParamNode* own = scenario.find("haptic");
  ParamNode haptic = own != nullptr && own->isMap() ? *own : ParamNode::map("bench", 0, "scenario.haptic");
  haptic.set("hand", *hand);
  scenario.set("haptic", haptic);
  config.set("scenario", scenario);
  return config::useNullDisplay(config);
}

// Stalls injected through the loop's seams: every `everyTicks` servo ticks (from 1 s on)
// the servo or - alternately - the physics sleeps in its tick for kStallMs.
struct StallInjector {
  int wanted = 0;
  std::atomic<int> done{0};
  std::atomic<bool> physicsTurn{false};
  std::array<TimestampNs, 64> started{};

  void stall() {
    const int i = done.load();
    if (i >= wanted || i >= static_cast<int>(started.size())) return;
    started[static_cast<std::size_t>(i)] = monotonicNowNs();
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(kStallMs));
    done.store(i + 1);
    physicsTurn.store(!physicsTurn.load());
  }
  haptics::LoopSeams seams() {
    haptics::LoopSeams s;
    s.servoAfterRead = [this](std::uint64_t tick) {
      if (tick >= 1000 && tick % 700 == 0 && !physicsTurn.load()) stall();
    };
    s.physicsAfterStep = [this](std::uint64_t step) {
      if (step >= 1000 && step % 700 == 350 && physicsTurn.load()) stall();
    };
    return s;
  }
};

struct RunResult {
  pipeline::RunStats frames;
  haptics::HapticStats haptics;
};

// The frame loop prepared from `config` for `seconds` of camera frames; `eachFrame` (if set)
// hears every frame done, as the progress line does.
Result<pipeline::RunStats> runFrames(pipeline::Rig& rig, pipeline::LoopOptions& options, double seconds,
                                     const std::function<void(std::uint64_t, std::uint64_t)>& eachFrame = {}) {
  const double fps = rig.camera->mode().fps > 0 ? rig.camera->mode().fps : 30;
  options.limits.frames = static_cast<std::uint64_t>(std::ceil(seconds * fps));
  options.hooks.progress = [seconds, eachFrame](std::uint64_t done, std::uint64_t total) {
    if (eachFrame) eachFrame(done, total);
    if (done % 30 == 0 || done == total)
      std::fprintf(stderr, "\rimp bench haptics: %.0f/%.0f s%s", seconds * static_cast<double>(done) / static_cast<double>(total),
                   seconds, done == total ? "\n" : "");
  };
  pipeline::FrameLoop loop(rig, options);
  return loop.run();
}

// The frames with the haptic loop: its statistics.
Result<RunResult> runLoop(pipeline::Rig& rig, pipeline::LoopOptions& options, double seconds) {
  if (!options.haptics) return fail(ErrorCode::InvalidArgument, "bench haptics: the config runs no haptic loop (no `haptics:` or no haptic device)");
  auto stats = runFrames(rig, options, seconds);
  if (!stats) return std::unexpected(stats.error());
  if (!stats->haptics) return fail(ErrorCode::Internal, "bench haptics: the run reported no haptic statistics");
  return RunResult{*stats, *stats->haptics};
}

// A probe phase of the timer floor (timer_floor.hpp): the same frames with a bare timer thread
// in the haptic loop's place, at its servo rate and real-time settings, from the first frame
// to the last.
Status runProbePhase(pipeline::Rig& rig, pipeline::LoopOptions& options, double seconds, TimerFloorPhases& into) {
  if (!options.haptics) return fail(ErrorCode::InvalidArgument, "bench haptics: the config runs no haptic loop (no `haptics:` or no haptic device)");
  const double hz = options.haptics->servoHz();
  const haptics::RealtimeSettings realtime = options.haptics->config().realtime;
  options.haptics = nullptr;
  haptics::TimerProbe probe;
  haptics::TimerProbeResult measured;
  auto frames = runFrames(rig, options, seconds, [&](std::uint64_t done, std::uint64_t total) {
    if (done == 1) probe.start(hz, realtime, static_cast<std::size_t>(seconds * hz * 2) + 1000);
    if (done == total) measured = probe.stop();
  });
  if (measured.periodsUs.empty()) measured = probe.stop();  // a run that ended early
  if (!frames) return std::unexpected(frames.error());
  into.probeUs.push_back(std::move(measured.periodsUs));
  into.realtime = measured.realtime;
  into.detail = measured.detail;
  return {};
}

// One run of the config: with the haptic loop (built with the stall seams when `stalls` is
// given), or - `probeInto` given - as a probe phase of the timer floor.
Result<RunResult> runBeside(const Composition& c, const ParamNode& config, const std::string& out, double seconds,
                            StallInjector* stalls, TimerFloorPhases* probeInto = nullptr) {
  Result<RunResult> result = fail(ErrorCode::Internal, "bench haptics: the run was not prepared");
  auto run = c.withRun(config, out, [&](pipeline::Rig& rig, pipeline::LoopOptions& options) -> Status {
    if (probeInto != nullptr) {
      if (auto s = runProbePhase(rig, options, seconds, *probeInto); !s) return s;
      result = RunResult{};
      return {};
    }
    if (stalls != nullptr) {  // the same loop, with the seams
      auto loop = pipeline::makeHapticLoop(config, rig, stalls->seams());
      if (!loop) return std::unexpected(loop.error());
      options.haptics = std::move(*loop);
    }
    result = runLoop(rig, options, seconds);
    return {};
  });
  if (!run) return std::unexpected(run.error());
  return result;
}

// The timer floor's phases (timer_floor.hpp): 3 of each, a sixth of the run's seconds each
// (1 to 5 s).
Result<TimerFloorPhases> floorPhases(const Composition& c, const ParamNode& config, const HapticsBenchOptions& args) {
  const double seconds = std::clamp(args.durationS / 6, 1.0, 5.0);
  FloorPhaseRunners run;
  run.probe = [&](TimerFloorPhases& into) -> Status {
    auto r = runBeside(c, config, args.out, seconds, nullptr, &into);
    return r ? Status{} : std::unexpected(r.error());
  };
  run.servo = [&](TimerFloorPhases& into) -> Status {
    auto r = runBeside(c, config, args.out, seconds, nullptr);
    if (!r) return std::unexpected(r.error());
    into.servoUs.push_back(r->haptics.servoPeriodUs);
    return {};
  };
  return alternateFloorPhases(3, run);
}

// Per injected stall: from the watchdog's onset of it (when the stalled tick began) to
// the zero force command; null for a stall the watchdog did not catch.
Json stallLatencies(const haptics::HapticStats& s, const StallInjector& injected) {
  Json latencies = Json::array();
  double worst = 0;
  int caught = 0;
  for (int i = 0; i < injected.done.load(); ++i) {
    const TimestampNs at = injected.started[static_cast<std::size_t>(i)];
    // The stalled tick began just before the seam was called, and the watchdog zeroed
    // the force while the seam still slept.
    const haptics::StallRecord* match = nullptr;
    for (const auto& r : s.stalls)
      if (r.onset <= at && r.onset >= at - 2'000'000 && r.forceZeroed >= at) match = &r;
    if (match == nullptr || match->forceZeroed > at + static_cast<TimestampNs>(kStallMs * 1e6)) {
      latencies.push_back(nullptr);
      continue;
    }
    const double ms = nsToSeconds(match->forceZeroed - match->onset) * 1e3;
    latencies.push_back(json::fixed(ms, 3));
    worst = std::max(worst, ms);
    ++caught;
  }
  return {{"max", caught > 0 ? json::fixed(worst, 3) : Json(nullptr)}, {"caught", caught},
          {"injected", injected.done.load()}, {"each", latencies}};
}

// {p50, p99, p999, max} of `samples`, to 4 significant digits.
Json quantilesJson(const std::vector<double>& samples) {
  const haptics::Quantiles q = haptics::quantiles(samples);
  auto n = [](double x) { return json::significant(x, 4); };
  return {{"p50", n(q.p50)}, {"p99", n(q.p99)}, {"p999", n(q.p999)}, {"max", n(q.max)}};
}

Json figures(const RunResult& main, const RunResult& stalled, const Json& stalls, double seconds,
             const HapticCalibrationScore& calibration, const TimerFloorPhases& floor) {
  const haptics::HapticStats& h = main.haptics;
  const haptics::Quantiles step = haptics::quantiles(h.physicsStepMs);
  const double nominalUs = 1e6 / h.servoHz;
  auto n = [](double x) { return json::significant(x, 4); };
  Json j = {{"device", "sim"}, {"duration_s", seconds}, {"servo_hz", n(h.servoHz)}};
  j["rt_scheduling"] = h.realtime.scheduling;
  j["memory_locked"] = h.realtime.memoryLocked;
  if (!h.realtime.detail.empty()) j["rt_detail"] = h.realtime.detail;
  j["servo_period_us"] = quantilesJson(h.servoPeriodUs);
  j["servo_jitter_us_p999"] = n(haptics::deviationQuantile(h.servoPeriodUs, nominalUs, 0.999));
  // Where long periods come from: waking late (the scheduler) or a long tick (its work).
  j["servo_wake_late_us"] = quantilesJson(h.servoWakeLateUs);
  j["servo_tick_us"] = quantilesJson(h.servoTickUs);
  // The baseline: a bare thread at the servo's rate and priority in its place, phases alternating.
  j["timer_floor"] = timerFloorJson(floor, nominalUs);
  j["physics_step_ms"] = {{"p50", n(step.p50)}, {"p99", n(step.p99)}};
  j["physics_hz"] = n(h.physicsMeasuredHz);
  // Counted by the device on what it was told, in both runs (null if it cannot see its output).
  const auto& audit = h.forceAudit;
  const auto& stalledAudit = stalled.haptics.forceAudit;
  j["force_limit_violations"] = audit && stalledAudit ? Json(audit->overRating + stalledAudit->overRating) : Json(nullptr);
  j["force_audit"] = {{"run", haptics::forceAuditJson(audit)}, {"stalled_run", haptics::forceAuditJson(stalledAudit)}};
  j["saturated_ticks"] = h.saturatedTicks;
  j["stall_to_zero_force_ms"] = stalls["max"];
  j["stalls"] = stalls;
  j["unexpected_stalls"] = h.servoStalls + h.physicsStalls;  // in the run without injections
  j["coupling_max_penetration_mm"] = n(h.maxPenetrationMm);  // into the desk and the box
  // Not the coupling's: a virtual object squeezed between the tool and the desk.
  j["penetration_into_virtual_objects_mm"] = n(h.maxObjectPenetrationMm);
  j["calibration_err_mm"] = json::fixed(calibration.mm, 3);
  j["calibration_err_deg"] = json::fixed(calibration.deg, 4);
  j["calibration"] = {{"points", calibration.points}, {"samples_per_point", 3}, {"tip_noise_mm", 0.5},
                      {"method", calibration.method}};
  j["frames"] = main.frames.frames;
  j["fps"] = n(main.frames.durationS > 0 ? static_cast<double>(main.frames.frames) / main.frames.durationS : 0);
  j["renderer"] = main.frames.renderer;
  const double jitter = j["servo_jitter_us_p999"].get<double>();
  const bool stallMet = !stalls["max"].is_null() && stalls["max"].get<double>() <= 1.0 &&
                        stalls["caught"].get<int>() == stalls["injected"].get<int>();
  j["targets"] = {{"servo_jitter_p999_le_50us", jitter <= 50},
                  {"physics_ge_500hz_step_p99_le_1ms", h.physicsMeasuredHz >= 500 && step.p99 <= 1.0},
                  {"no_force_limit_violations", j["force_limit_violations"] == 0},
                  {"force_zero_le_1ms_after_stall", stallMet},
                  {"penetration_le_2mm", h.maxPenetrationMm <= 2.0},
                  {"calibration_le_1mm_0p3deg", calibration.mm <= 1.0 && calibration.deg <= 0.3}};
  return j;
}

Status writeHistogram(const haptics::HapticStats& h, const std::string& path) {
  if (h.servoPeriodUs.empty()) return {};
  constexpr double kBinUs = 5;
  const double nominal = 1e6 / h.servoHz;
  const double lo = std::floor(std::max(0.0, nominal - 250) / kBinUs) * kBinUs, hi = nominal + 250;
  PlotSpec plot;
  plot.title = "Servo period (" + std::to_string(h.servoPeriodUs.size()) + " ticks; outside the plot: pooled at its edges)";
  plot.xLabel = "period [us]";
  plot.yLabel = "ticks";
  plot.logY = true;
  const std::size_t bins = static_cast<std::size_t>((hi - lo) / kBinUs) + 1;
  std::vector<double> counts(bins, 0);
  for (double p : h.servoPeriodUs)
    counts[static_cast<std::size_t>(std::clamp((p - lo) / kBinUs, 0.0, static_cast<double>(bins - 1)))] += 1;
  for (std::size_t i = 0; i < bins; ++i) {
    plot.x.push_back(lo + kBinUs * static_cast<double>(i));
    if (counts[i] == 0) counts[i] = std::nan("");
  }
  plot.series.push_back({"ticks per 5 us", counts, 0x2060ff});
  return writePlots(path, {plot});
}

std::string table(const Json& j) {
  std::string t = "imp bench haptics: sim arm, " + j["duration_s"].dump() + " s randomized, frame loop beside (" +
                  j["renderer"].get<std::string>() + ", " + j["fps"].dump() + " fps)\n";
  t += "  real-time scheduling: " + std::string(j["rt_scheduling"].get<bool>() ? "granted" : "refused") +
       (j.contains("rt_detail") ? " (" + j["rt_detail"].get<std::string>() + ")" : "") + "\n";
  t += "  servo_period_us       " + j["servo_period_us"].dump() + "\n";
  t += "  servo_jitter_us_p999  " + j["servo_jitter_us_p999"].dump() + "  (target <= 50)\n";
  t += "  servo_wake_late_us    " + j["servo_wake_late_us"].dump() + "\n";
  t += "  servo_tick_us         " + j["servo_tick_us"].dump() + "\n";
  if (!j["timer_floor"].is_null())
    t += "  timer floor (" + j["timer_floor"]["phases"].dump() +
         " phases each, alternating: a bare thread at the servo's rate and priority in its place, then the servo):\n"
         "    bare timer jitter_us_p999 " + j["timer_floor"]["probe_alone"]["jitter_us_p999"].dump() + ", period_us " +
         j["timer_floor"]["probe_alone"]["period_us"].dump() + "\n    servo      jitter_us_p999 " +
         j["timer_floor"]["servo_alone"]["jitter_us_p999"].dump() + ", period_us " +
         j["timer_floor"]["servo_alone"]["period_us"].dump() + "\n    servo/floor " +
         j["timer_floor"]["servo_jitter_over_floor"].dump() + "\n";
  t += "  physics_step_ms       " + j["physics_step_ms"].dump() + "  physics_hz " + j["physics_hz"].dump() +
       "  (target >= 500 Hz, p99 <= 1 ms)\n";
  t += "  force_limit_violations " + j["force_limit_violations"].dump() + "  (target 0)\n";
  t += "  stall_to_zero_force_ms " + j["stall_to_zero_force_ms"].dump() + "  (" + j["stalls"]["caught"].dump() + " of " +
       j["stalls"]["injected"].dump() + " stalls caught; target <= 1)\n";
  t += "  coupling_max_penetration_mm " + j["coupling_max_penetration_mm"].dump() +
       "  (into the desk and the box; target <= 2)\n";
  t += "  penetration_into_virtual_objects_mm " + j["penetration_into_virtual_objects_mm"].dump() + "\n";
  t += "  calibration_err_mm " + j["calibration_err_mm"].dump() + ", _deg " + j["calibration_err_deg"].dump() +
       "  (sim, " + j["calibration"]["points"].dump() + " points x 3 samples, 0.5 mm noise; target <= 1 mm, 0.3 deg)\n";
  t += "  over " + j["repeats"]["runs"].dump() + " randomized runs (min/median/max): penetration_mm " +
       j["repeats"]["coupling_max_penetration_mm"].dump() + ", unexpected_stalls " + j["repeats"]["unexpected_stalls"].dump() +
       "; load " + j["repeats"]["load_average_1min"].dump() + "\n";
  t += "  targets " + j["targets"].dump() + "\n";
  return t;
}

// The randomized run again, `repeats` times in all (the first is `first`): the spread of the
// figures that swing with the machine's load, with the load average before and after.
Result<Json> repeatedFigures(const Composition& c, const ParamNode& config, const HapticsBenchOptions& args,
                             const RunResult& first) {
  std::vector<double> penetration, stalls, jitter;
  double load[2] = {0, 0};
  (void)getloadavg(load, 1);
  for (int i = 0; i < args.repeats; ++i) {
    auto again = i == 0 ? Result<RunResult>(first) : runBeside(c, config, args.out, args.durationS, nullptr);
    if (!again) return std::unexpected(again.error());
    const haptics::HapticStats& h = again->haptics;
    penetration.push_back(h.maxPenetrationMm);
    stalls.push_back(static_cast<double>(h.servoStalls + h.physicsStalls));
    jitter.push_back(haptics::deviationQuantile(h.servoPeriodUs, 1e6 / h.servoHz, 0.999));
  }
  (void)getloadavg(load + 1, 1);
  return Json{{"runs", args.repeats}, {"coupling_max_penetration_mm", haptics::spreadJson(penetration)},
              {"unexpected_stalls", haptics::spreadJson(stalls)}, {"servo_jitter_us_p999", haptics::spreadJson(jitter)},
              {"load_average_1min", {{"before", json::significant(load[0], 3)}, {"after", json::significant(load[1], 3)}}}};
}

}  // namespace

Status runHapticsBench(const HapticsBenchOptions& args, const Composition& c) {
  auto config = config::loadRunConfig(args.config);
  if (!config) return std::unexpected(config.error());
  if (!(args.durationS >= 1)) return fail(ErrorCode::InvalidArgument, "bench haptics: --duration must be >= 1 s");
  if (auto s = randomizedRun(*config, args.durationS, args.seed); !s) return s;
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) return fail(ErrorCode::Io, args.out + ": cannot create: " + ec.message());
  auto main = runBeside(c, *config, args.out, args.durationS, nullptr);
  if (!main) return std::unexpected(main.error());
  auto floor = floorPhases(c, *config, args);
  if (!floor) return std::unexpected(floor.error());
  StallInjector injector;
  injector.wanted = std::clamp(args.stalls, 0, 64);
  const double stallSeconds = 1.5 + 0.7 * injector.wanted;
  auto stalled = runBeside(c, *config, args.out, stallSeconds, &injector);
  if (!stalled) return std::unexpected(stalled.error());
  auto calibration = c.scoreHapticCalibration(args.out);
  if (!calibration) return std::unexpected(calibration.error());
  Json j = figures(*main, *stalled, stallLatencies(stalled->haptics, injector), args.durationS, *calibration, *floor);
  auto repeats = repeatedFigures(c, *config, args, *main);
  if (!repeats) return std::unexpected(repeats.error());
  j["repeats"] = *repeats;
  const std::string png = args.out + "/haptics_servo_period.png";
  if (auto s = writeHistogram(main->haptics, png); !s) return s;
  std::cout << (args.json ? json::formatJson(j, json::Layout::Block) + "\n" : table(j) + "plot: " + png + "\n");
  return {};
}

}  // namespace imp::bench
