#include "runtime/app/bench_vision.hpp"
#include "runtime/app/command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "hal/ground_truth.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/bench/truth_pose_source.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/interaction/hand_stage.hpp"
#include "runtime/interaction/interaction.hpp"

namespace imp::app {
namespace {

constexpr int kNaiveEvery = 10;  // the formula costs ~100x the table: time it on every 10th frame
constexpr int kTipRepeats = 20;  // one search takes microseconds: repeat for the clock's sake

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

TimestampNs threadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<TimestampNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Wall time, and this thread's CPU time beside it: on a shared machine the wall
// clock also counts the time other processes held the core.
struct Sample {
  std::vector<double> wall, cpu;
};

// Repeated timings (the microsecond ones) start with one untimed call, so each
// figure is the warm-cache cost whichever step ran before it: otherwise the first
// step timed after segment() also paid for the mask's trip into the cache.
template <class F>
double timeMs(F&& f, int repeats = 1, Sample* sample = nullptr) {
  if (repeats > 1) f();
  const TimestampNs c0 = threadCpuNs(), t0 = monotonicNowNs();
  for (int i = 0; i < repeats; ++i) f();
  const double wall = nsToSeconds(monotonicNowNs() - t0) * 1e3 / repeats;
  if (sample != nullptr) {
    sample->wall.push_back(wall);
    sample->cpu.push_back(nsToSeconds(threadCpuNs() - c0) * 1e3 / repeats);
  }
  return wall;
}

// The usual alternative: OpenCV's HSV and a box in it around the key colour, as wide
// as the Gaussian's threshold allows on each axis alone.
struct OpenCvBaseline {
  cv::Scalar lo, hi;
  cv::Mat hsv, mask;
  explicit OpenCvBaseline(const vision::KeyColorParams& p) {
    const double r = -std::log(p.threshold);
    const double dh = std::sqrt(p.kh * r) * 180, ds = std::sqrt(p.ks * r) * 255, di = std::sqrt(p.ki * r) * 255;
    const double h = p.hue * 180;
    lo = cv::Scalar(std::max(0.0, h - dh), std::max(0.0, p.saturation * 255 - ds), std::max(0.0, p.intensity * 255 - di));
    hi = cv::Scalar(std::min(180.0, h + dh), std::min(255.0, p.saturation * 255 + ds), std::min(255.0, p.intensity * 255 * 1.5 + di));
  }
  void run(const ImageView& img) {
    const cv::Mat bgr(img.height, img.width, CV_8UC3, img.data, img.stride);
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, lo, hi, mask);
  }
};

// The run config in fast pace: the bench times the stages, not the camera's rate.
Result<ParamNode> load(const std::string& path) {
  auto config = loadConfig(path);
  if (config) setPace(*config, "fast");
  return config;
}

struct Figures {
  Sample segLut, segNaive, segOpenCv;
  std::vector<double> tipWindow, tipFull, tipErr;        // the search alone, microseconds; error, pixels
  std::vector<double> tipRefine, tipWindowStep, tipFullStep;  // refinement; search + refinement
  bool bitEqual = true;
  int presses = 0, correct = 0, spurious = 0, framesRun = 0;
};

// The figures for --json: times in milliseconds (segmentation) and microseconds
// (fingertip), medians over the frames; ratios are full-frame (or naive) over ours.
std::string figuresJson(const Figures& fig, int w, int h) {
  using json::fixed;
  const double lutMs = median(fig.segLut.wall), naiveMs = median(fig.segNaive.wall), cvMs = median(fig.segOpenCv.wall);
  const double windowUs = median(fig.tipWindow), fullUs = median(fig.tipFull);
  const double windowStepUs = median(fig.tipWindowStep), fullStepUs = median(fig.tipFullStep);
  const json::Json j = {
      {"frames", fig.framesRun},
      {"image", {w, h}},
      {"seg_ms", {{"lut", fixed(lutMs, 4)}, {"naive", fixed(naiveMs, 3)}, {"opencv", fixed(cvMs, 4)}}},
      {"seg_cpu_ms", {{"lut", fixed(median(fig.segLut.cpu), 4)}, {"naive", fixed(median(fig.segNaive.cpu), 3)},
                      {"opencv", fixed(median(fig.segOpenCv.cpu), 4)}}},
      {"seg_speedup_vs_naive", fixed(lutMs > 0 ? naiveMs / lutMs : 0, 1)},
      {"seg_bit_equal", fig.bitEqual},
      {"tip_us", {{"window", fixed(windowUs, 2)}, {"full", fixed(fullUs, 2)}}},
      {"tip_speedup", fixed(windowUs > 0 ? fullUs / windowUs : 0, 2)},
      {"tip_refine_us", fixed(median(fig.tipRefine), 2)},
      {"tip_step_us", {{"window", fixed(windowStepUs, 2)}, {"full", fixed(fullStepUs, 2)}}},
      {"tip_step_speedup", fixed(windowStepUs > 0 ? fullStepUs / windowStepUs : 0, 2)},
      {"tip_err_px_p95", fixed(quantile(fig.tipErr, 0.95), 2)},
      {"presses", fig.presses},
      {"correct_events", fig.correct},
      {"spurious_events", fig.spurious}};
  return json::formatJson(j, json::Layout::Block);
}

}  // namespace

CLI::App* addBenchVision(CLI::App& bench, BenchVisionArgs& args) {
  CLI::App* cmd = bench.add_subcommand("vision", "Segmentation, fingertip and press figures on the simulated rig");
  args.config = config::kDefaultConfig;
  cmd->add_option("--config", args.config, "Run config YAML with a sim camera, `vision` and `prototype`")
      ->capture_default_str();
  cmd->add_option("--frames", args.frames, "Frames of the scenario (default: the config's run.frames)");
  cmd->add_flag("--json", args.json, "Print machine-readable figures");
  return cmd;
}

int benchVision(const BenchVisionArgs& args) {
  auto config = load(args.config);
  if (!config) return std::cerr << "imp: " << config.error().message << "\n", 2;
  auto visionNode = config->at("vision");
  if (!visionNode) return std::cerr << "imp: " << visionNode.error().message << "\n", 2;
  auto settings = interaction::HandSettings::parse(**visionNode);
  if (!settings) return std::cerr << "imp: " << settings.error().message << "\n", 2;
  std::uint64_t frames = args.frames;
  if (frames == 0) {
    const ParamNode* run = config->find("run");
    frames = static_cast<std::uint64_t>(run ? run->getOr<std::int64_t>("frames", 150).value_or(150) : 150);
  }
  auto rig = buildRig(*config, (std::filesystem::temp_directory_path() / "imp-bench").string());
  if (!rig) return std::cerr << "imp: " << rig.error().message << "\n", isConfigError(rig.error()) ? 2 : 1;
  const auto* product = rig->context.find<product::ProductModel>(product::kRigContextKey);
  if (product == nullptr || !product->prototype)
    return std::cerr << "imp: " << config->at("prototype").error().message << "\n", 2;
  const product::Prototype* model = &*product->prototype;
  for (Device* d : std::initializer_list<Device*>{rig->glove.get(), rig->knob.get(), rig->camera.get()})
    if (auto s = d->start(); !s) return std::cerr << "imp: " << s.error().message << "\n", 1;

  cv::setNumThreads(1);  // the targets are per core; OpenCV would otherwise use them all
  bench::TruthPoseSource poses;
  std::fprintf(stderr, "imp bench vision: building the RGB table...\n");
  interaction::HandStage hand(*settings, *model, rig->camera->calibration(), poses);
  interaction::Interaction events(*model, rig->knob->info().countsPerRevolution);
  const vision::HsiSegmenter& seg = hand.segmenter();
  OpenCvBaseline opencv(settings->segmentation);
  vision::FingertipFinder tracked(settings->fingertip);
  Figures fig;
  std::vector<std::uint8_t> lutMask, refMask;
  std::vector<SwitchEvent> switchEvents;
  std::vector<EncoderEvent> encoderEvents;
  std::string expectedPress;  // what the truth pointed at when the switch closed
  for (std::uint64_t i = 0; i < frames; ++i) {
    auto lease = rig->camera->acquire(1'000'000'000);
    if (!lease) {
      if (lease.error().code == ErrorCode::NotFound) break;
      return std::cerr << "imp: " << lease.error().message << "\n", 1;
    }
    const StereoFrame& f = **lease;
    const ImageView& img = f.left;
    lutMask.resize(static_cast<std::size_t>(img.width) * img.height);
    refMask.resize(lutMask.size());
    const ImageView lut{img.width, img.height, static_cast<std::size_t>(img.width), PixelFormat::Gray8, lutMask.data()};
    const ImageView ref{img.width, img.height, static_cast<std::size_t>(img.width), PixelFormat::Gray8, refMask.data()};
    timeMs([&] { (void)seg.segment(img, lut); }, 1, &fig.segLut);
    // Fingertip. The search proper (4.2.5's row scan for the first run of k) in the
    // tracker's window and over the whole frame from the top-left, on the same mask;
    // then the refinement along the finger that both share, and the whole step each
    // way (search + refinement) as the frame loop pays it.
    if (f.truth != nullptr)  // k from the distance, as the hand stage derives it
      tracked.setRunPx(settings->fingertip.runPxAt(rig->camera->calibration().left.K(0, 0),
                                                   f.truth->left.T_cam_prototype.translation().z()));
    vision::Fingertip tip;
    const vision::FingertipFinder before = tracked;
    const int k = tracked.params().runPx;
    const double stepMs = timeMs([&] {
      vision::FingertipFinder probe = before;
      tip = probe.process(lut);
    }, kTipRepeats);
    if (const auto win = before.window(); win && tip.found && tip.fromWindow) {
      vision::RunHit hit;
      fig.tipWindow.push_back(timeMs([&] {
        hit = vision::findFirstRun(lut, k, win->x0, win->y0, win->x1, win->y1);
      }, kTipRepeats) * 1e3);
      fig.tipWindowStep.push_back(stepMs * 1e3);
      fig.tipRefine.push_back(timeMs([&] {
        (void)vision::extremeAlong(lut, hit, tracked.params().tipDirection, win->x0, win->x1, tracked.reachRows());
      }, kTipRepeats) * 1e3);
    }
    tracked.process(lut);
    fig.tipFull.push_back(timeMs([&] { (void)vision::findFirstRun(lut, k, 0, 0, lut.width, lut.height); }, kTipRepeats) * 1e3);
    fig.tipFullStep.push_back(timeMs([&] { (void)tracked.searchFull(lut); }, kTipRepeats) * 1e3);
    // The baselines of the segmentation last: their buffers would push the mask out
    // of the cache it sits in when the frame loop searches it, right after segment().
    timeMs([&] { opencv.run(img); }, 1, &fig.segOpenCv);
    if (i % kNaiveEvery == 0) {
      timeMs([&] { (void)seg.segmentReference(img, ref); }, 1, &fig.segNaive);
      fig.bitEqual = fig.bitEqual && lutMask == refMask;
    }
    if (f.truth != nullptr && f.truth->left.fingertipInView && tip.found)
      fig.tipErr.push_back((tip.px - f.truth->left.fingertipPx).norm());

    // The whole stage and the events, as the frame loop runs them.
    auto out = hand.process(f);
    if (!out) return std::cerr << "imp: " << out.error().message << "\n", 1;
    events.setHovered(out->get().hit.control);
    switchEvents.clear();
    encoderEvents.clear();
    (void)rig->glove->poll(switchEvents);
    (void)rig->knob->poll(encoderEvents);
    for (const SwitchEvent& e : switchEvents) {
      if (e.pressed) {
        ++fig.presses;
        expectedPress = f.truth ? f.truth->hoveredControl : "";
      }
      events.onSwitch(e);
    }
    for (const EncoderEvent& e : encoderEvents) events.onEncoder(e);
    interaction::InteractionEvent ev;
    while (events.events().tryPop(ev)) {
      if (ev.type == interaction::InteractionEvent::Type::KnobRotated) continue;
      const bool right = !expectedPress.empty() && ev.id() == expectedPress;
      if (ev.type == interaction::InteractionEvent::Type::ButtonPressed && right) ++fig.correct;
      else if (!right) ++fig.spurious;
    }
    ++fig.framesRun;
    if (fig.framesRun % 30 == 0) std::fprintf(stderr, "\rimp bench vision: %d/%llu frames", fig.framesRun, static_cast<unsigned long long>(frames));
  }
  std::fprintf(stderr, "\n");
  const double lutMs = median(fig.segLut.wall), naiveMs = median(fig.segNaive.wall), cvMs = median(fig.segOpenCv.wall);
  const double lutCpu = median(fig.segLut.cpu), naiveCpu = median(fig.segNaive.cpu), cvCpu = median(fig.segOpenCv.cpu);
  const double windowUs = median(fig.tipWindow), fullUs = median(fig.tipFull), refineUs = median(fig.tipRefine);
  const double windowStepUs = median(fig.tipWindowStep), fullStepUs = median(fig.tipFullStep);
  const double p95 = quantile(fig.tipErr, 0.95);
  const int w = rig->camera->mode().width, h = rig->camera->mode().height;
  if (args.json) {
    std::printf("%s\n", figuresJson(fig, w, h).c_str());
  } else {
    std::printf("imp bench vision: %d frames %dx%d, left eye, one core (medians)\n", fig.framesRun, w, h);
    std::printf("  segmentation  table %8.3f ms   naive formula %8.3f ms (%.0fx)   OpenCV HSV+inRange %8.3f ms   mask %s\n",
                lutMs, naiveMs, lutMs > 0 ? naiveMs / lutMs : 0, cvMs, fig.bitEqual ? "bit-equal" : "DIFFERS");
    std::printf("    (CPU time)  table %8.3f ms   naive formula %8.3f ms         OpenCV HSV+inRange %8.3f ms\n", lutCpu,
                naiveCpu, cvCpu);
    std::printf("  fingertip     search: window %7.2f us   full frame %7.2f us (%.1fx)   error p95 %.2f px over %zu frames\n",
                windowUs, fullUs, windowUs > 0 ? fullUs / windowUs : 0, p95, fig.tipErr.size());
    std::printf("                + refinement %.2f us: window %.2f us   full frame %.2f us (%.1fx)\n", refineUs, windowStepUs,
                fullStepUs, windowStepUs > 0 ? fullStepUs / windowStepUs : 0);
    std::printf("  presses       %d scripted, %d right button events, %d spurious\n", fig.presses, fig.correct,
                fig.spurious);
    std::printf("  targets: table <= 0.7 ms and >= 10x naive; window search <= 30 us and >= 6.25x full; p95 <= 3 px\n");
  }
  return 0;
}

}  // namespace imp::app
