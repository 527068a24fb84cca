#include "runtime/bench/vision_bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <span>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "hal/ground_truth.hpp"
#include "runtime/bench/truth_pose_source.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/sample_series.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/interaction/hand_stage.hpp"
#include "runtime/interaction/interaction.hpp"
#include "runtime/pipeline/frame_source.hpp"
#include "runtime/pipeline/rig.hpp"
#include "runtime/pipeline/tracked_pose_source.hpp"
#include "runtime/tracking/detect_stage.hpp"
#include "runtime/tracking/pose_stage.hpp"
#include "runtime/tracking/tracking_config.hpp"

namespace imp::bench {
namespace {

constexpr int kNaiveEvery = 10;  // the formula costs ~100x the table: time it on every 10th frame
constexpr int kTipRepeats = 20;  // one search takes microseconds: repeat for the clock's sake

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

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
  auto config = config::loadRunConfig(path);
  if (config) config::setPace(*config, "fast");
  return config;
}

// Presses scored on one pose source: each switch press against the control the
// simulator says the fingertip was over (scoring only).
struct PressScore {
  int presses = 0, correct = 0, spurious = 0;
  std::string expected;
};

struct VisionFigures {
  Sample segLut, segNaive, segOpenCv;
  // Fingertip, microseconds: the search alone, window and full frame timed on the same
  // frames (those the window found the tip in); the refinement; search + refinement.
  std::vector<double> tipWindow, tipFull, tipRefine, tipWindowStep, tipFullStep;
  std::vector<double> tipErr;  // pixels, against the true tip
  int windowFrames = 0, fallbacks = 0;  // window searched; it missed and the full frame was searched
  bool bitEqual = true;
  PressScore tracked, truth;
  int framesRun = 0, framesTracked = 0;
};

// The figures for --json: times in milliseconds (segmentation) and microseconds
// (fingertip), medians over the frames; ratios are full-frame (or naive) over ours.
std::string figuresJson(const VisionFigures& fig, int w, int h) {
  using json::fixed;
  const double lutMs = median(fig.segLut.wall), naiveMs = median(fig.segNaive.wall), cvMs = median(fig.segOpenCv.wall);
  const double windowUs = median(fig.tipWindow), fullUs = median(fig.tipFull);
  const double windowStepUs = median(fig.tipWindowStep), fullStepUs = median(fig.tipFullStep);
  const json::Json j = {
      {"frames", fig.framesRun},
      {"frames_tracked", fig.framesTracked},
      {"image", {w, h}},
      {"seg_ms", {{"lut", fixed(lutMs, 4)}, {"naive", fixed(naiveMs, 3)}, {"opencv", fixed(cvMs, 4)}}},
      {"seg_cpu_ms", {{"lut", fixed(median(fig.segLut.cpu), 4)}, {"naive", fixed(median(fig.segNaive.cpu), 3)},
                      {"opencv", fixed(median(fig.segOpenCv.cpu), 4)}}},
      {"seg_speedup_vs_naive", fixed(lutMs > 0 ? naiveMs / lutMs : 0, 1)},
      {"seg_bit_equal", fig.bitEqual},
      {"tip_timing", "median of the same frames; each figure after one untimed warm-up call, then mean of 20 repeats"},
      {"tip_us", {{"window", fixed(windowUs, 2)}, {"full", fixed(fullUs, 2)}}},
      {"tip_speedup", fixed(windowUs > 0 ? fullUs / windowUs : 0, 2)},
      {"tip_window_frames", fig.windowFrames},
      {"tip_fallbacks", fig.fallbacks},
      {"tip_refine_us", fixed(median(fig.tipRefine), 2)},
      {"tip_step_us", {{"window", fixed(windowStepUs, 2)}, {"full", fixed(fullStepUs, 2)}}},
      {"tip_step_speedup", fixed(windowStepUs > 0 ? fullStepUs / windowStepUs : 0, 2)},
      {"tip_err_px_p95", fixed(quantile(fig.tipErr, 0.95), 2)},
      {"presses", fig.tracked.presses},
      {"correct_events", fig.tracked.correct},
      {"spurious_events", fig.tracked.spurious},
      {"truth_pose", {{"note", "the same presses with the simulator's true pose instead of tracking: a reference, "
                               "not the pipeline's figure"},
                      {"correct_events", fig.truth.correct},
                      {"spurious_events", fig.truth.spurious}}}};
  return json::formatJson(j, json::Layout::Block);
}

void printTable(const VisionFigures& fig, int w, int h) {
  const double lutMs = median(fig.segLut.wall), naiveMs = median(fig.segNaive.wall), cvMs = median(fig.segOpenCv.wall);
  const double windowUs = median(fig.tipWindow), fullUs = median(fig.tipFull), refineUs = median(fig.tipRefine);
  const double windowStepUs = median(fig.tipWindowStep), fullStepUs = median(fig.tipFullStep);
  std::printf("imp bench vision: %d frames %dx%d (%d tracked), left eye, one core (medians)\n", fig.framesRun, w, h,
              fig.framesTracked);
  std::printf("  segmentation  table %8.3f ms   naive formula %8.3f ms (%.0fx)   OpenCV HSV+inRange %8.3f ms   mask %s\n",
              lutMs, naiveMs, lutMs > 0 ? naiveMs / lutMs : 0, cvMs, fig.bitEqual ? "bit-equal" : "DIFFERS");
  std::printf("    (CPU time)  table %8.3f ms   naive formula %8.3f ms         OpenCV HSV+inRange %8.3f ms\n",
              median(fig.segLut.cpu), median(fig.segNaive.cpu), median(fig.segOpenCv.cpu));
  std::printf("  fingertip     search: window %7.2f us   full frame %7.2f us (%.1fx) on the same %d frames; %d fallbacks\n",
              windowUs, fullUs, windowUs > 0 ? fullUs / windowUs : 0, fig.windowFrames, fig.fallbacks);
  std::printf("                + refinement %.2f us: window %.2f us   full frame %.2f us (%.1fx)\n", refineUs, windowStepUs,
              fullStepUs, windowStepUs > 0 ? fullStepUs / windowStepUs : 0);
  std::printf("                (each after one untimed warm-up call, mean of %d repeats)\n", kTipRepeats);
  std::printf("  tip error     p95 %.2f px over %zu frames (k from the tracked depth)\n", quantile(fig.tipErr, 0.95),
              fig.tipErr.size());
  std::printf("  presses       %d scripted, tracked pose: %d right button events, %d spurious\n", fig.tracked.presses,
              fig.tracked.correct, fig.tracked.spurious);
  std::printf("                (reference, true pose: %d right, %d spurious)\n", fig.truth.correct, fig.truth.spurious);
  std::printf("  targets: table <= 0.7 ms and >= 10x naive; window search <= 30 us and >= 6.25x full; p95 <= 3 px\n");
}

void score(PressScore& s, std::span<const interaction::InteractionEvent> events) {
  for (const interaction::InteractionEvent& ev : events) {
    if (ev.type == interaction::InteractionEvent::Type::KnobRotated) continue;
    const bool right = !s.expected.empty() && ev.id() == s.expected;
    if (ev.type == interaction::InteractionEvent::Type::ButtonPressed && right) ++s.correct;
    else if (!right) ++s.spurious;
  }
}

// One run of the bench: the hand pipeline as the frame loop runs it (board tracked,
// hand stage on the tracked pose, events), the timings of its parts on the same frames,
// and a second hand stage on the true pose as a labelled reference.
class VisionBench {
 public:
  VisionBench(pipeline::Rig& rig, const product::ProductModel& product, const interaction::HandSettings& settings,
              tracking::DetectStage detect, const tracking::TrackingConfig& tracking);
  Status frame(const StereoFrame& f);
  const VisionFigures& figures() const { return fig_; }

 private:
  void timeSegmentation(const ImageView& img);
  void timeFingertip(const StereoFrame& f);
  void track(const StereoFrame& f);
  Status interact(const StereoFrame& f);

  pipeline::Rig& rig_;
  const product::Prototype& model_;
  const interaction::HandSettings& settings_;
  tracking::DetectStage detect_;
  tracking::PoseStage pose_;
  std::optional<tracking::PoseOutput> poseOut_;
  pipeline::TrackedPoseSource trackedPoses_;
  TruthPoseSource truthPoses_;
  interaction::HandStage hand_, truthHand_;
  interaction::Interaction events_, truthEvents_;
  OpenCvBaseline opencv_;
  vision::FingertipFinder finder_;
  std::vector<std::uint8_t> lutMask_, refMask_;
  std::vector<SwitchEvent> switchEvents_;
  std::vector<EncoderEvent> encoderEvents_;
  VisionFigures fig_;
};

VisionBench::VisionBench(pipeline::Rig& rig, const product::ProductModel& product,
                         const interaction::HandSettings& settings, tracking::DetectStage detect,
                         const tracking::TrackingConfig& tracking)
    : rig_(rig), model_(*product.prototype), settings_(settings), detect_(std::move(detect)),
      pose_(*product.board, rig.camera->calibration(), tracking),
      trackedPoses_(model_.T_board_prototype, rig.camera->calibration().T_camR_camL()),
      hand_(settings, model_, rig.camera->calibration(), trackedPoses_),
      truthHand_(settings, model_, rig.camera->calibration(), truthPoses_),
      events_(model_, rig.knob->info().countsPerRevolution), truthEvents_(model_, rig.knob->info().countsPerRevolution),
      opencv_(settings.segmentation), finder_(settings.fingertip) {}

// The board's pose as the frame loop tracks it, for the hand stage and for k.
void VisionBench::track(const StereoFrame& f) {
  tracking::DetectInput in{f, true, static_cast<std::uint64_t>(fig_.framesRun), {nullptr, nullptr}};
  if (poseOut_) in.expected[0] = poseOut_->expected[0], in.expected[1] = poseOut_->expected[1];
  const tracking::DetectOutput d = detect_.process(in);
  poseOut_ = pose_.process({{d.tags[0], d.tags[1]}, f.timestampLeft});
  trackedPoses_.update(poseOut_->result);
  fig_.framesTracked += !poseOut_->result->lost;
}

void VisionBench::timeSegmentation(const ImageView& img) {
  lutMask_.resize(static_cast<std::size_t>(img.width) * img.height);
  const ImageView lut{img.width, img.height, static_cast<std::size_t>(img.width), PixelFormat::Gray8, lutMask_.data()};
  timeMs([&] { (void)hand_.segmenter().segment(img, lut); }, 1, &fig_.segLut);
}

// The search proper (4.2.5's row scan for the first run of k) in the tracker's window
// and over the whole frame, on the same mask and only on frames the window found the
// tip in; then the refinement both share, and each whole step as the frame loop pays it.
void VisionBench::timeFingertip(const StereoFrame& f) {
  const ImageView& img = f.left;
  const ImageView lut{img.width, img.height, static_cast<std::size_t>(img.width), PixelFormat::Gray8, lutMask_.data()};
  if (poseOut_ && !poseOut_->result->lost) {  // k from the tracked depth, as the hand stage derives it
    const double z = (poseOut_->result->T_camL_board * model_.T_board_prototype).translation().z();
    finder_.setRunPx(settings_.fingertip.runPxAt(rig_.camera->calibration().left.K(0, 0), z));
  }
  const vision::FingertipFinder before = finder_;
  const int k = finder_.params().runPx;
  vision::Fingertip tip;
  const double stepMs = timeMs([&] {
    vision::FingertipFinder probe = before;
    tip = probe.process(lut);
  }, kTipRepeats);
  if (const auto win = before.window()) {
    ++fig_.windowFrames;
    if (!tip.fromWindow) {
      ++fig_.fallbacks;  // the window missed: the step searched the full frame
    } else {
      vision::RunHit hit;
      fig_.tipWindow.push_back(
          timeMs([&] { hit = vision::findFirstRun(lut, k, win->x0, win->y0, win->x1, win->y1); }, kTipRepeats) * 1e3);
      fig_.tipFull.push_back(
          timeMs([&] { (void)vision::findFirstRun(lut, k, 0, 0, lut.width, lut.height); }, kTipRepeats) * 1e3);
      fig_.tipWindowStep.push_back(stepMs * 1e3);
      fig_.tipFullStep.push_back(timeMs([&] { (void)before.searchFull(lut); }, kTipRepeats) * 1e3);
      fig_.tipRefine.push_back(timeMs([&] {
        (void)vision::extremeAlong(lut, hit, finder_.params().tipDirection, win->x0, win->x1, finder_.reachRows());
      }, kTipRepeats) * 1e3);
    }
  }
  finder_.process(lut);
  if (f.truth != nullptr && f.truth->left.fingertipInView && tip.found)  // scoring only
    fig_.tipErr.push_back((tip.px - f.truth->left.fingertipPx).norm());
}

// The whole hand stage and the events on the tracked pose, as the frame loop runs them,
// and the same on the true pose for reference; both scored on the simulator's truth.
Status VisionBench::interact(const StereoFrame& f) {
  auto tracked = hand_.process(f);
  if (!tracked) return std::unexpected(tracked.error());
  const product::Control* hovered = tracked->get().hit.control;
  auto truth = truthHand_.process(f);
  if (!truth) return std::unexpected(truth.error());
  const product::Control* truthHovered = truth->get().hit.control;
  switchEvents_.clear();
  encoderEvents_.clear();
  (void)rig_.glove->poll(switchEvents_);
  (void)rig_.knob->poll(encoderEvents_);
  for (const SwitchEvent& e : switchEvents_)
    if (e.pressed) {
      ++fig_.tracked.presses, ++fig_.truth.presses;
      fig_.tracked.expected = fig_.truth.expected = f.truth ? f.truth->hoveredControl : "";
    }
  score(fig_.tracked, events_.process({hovered, switchEvents_, encoderEvents_}));
  score(fig_.truth, truthEvents_.process({truthHovered, switchEvents_, encoderEvents_}));
  return {};
}

Status VisionBench::frame(const StereoFrame& f) {
  track(f);
  timeSegmentation(f.left);
  timeFingertip(f);
  // The baselines of the segmentation last: their buffers would push the mask out of
  // the cache it sits in when the frame loop searches it, right after segment().
  timeMs([&] { opencv_.run(f.left); }, 1, &fig_.segOpenCv);
  if (fig_.framesRun % kNaiveEvery == 0) {
    refMask_.resize(lutMask_.size());
    const ImageView& img = f.left;
    const ImageView ref{img.width, img.height, static_cast<std::size_t>(img.width), PixelFormat::Gray8, refMask_.data()};
    timeMs([&] { (void)hand_.segmenter().segmentReference(img, ref); }, 1, &fig_.segNaive);
    fig_.bitEqual = fig_.bitEqual && lutMask_ == refMask_;
  }
  if (auto s = interact(f); !s) return s;
  ++fig_.framesRun;
  return {};
}

Result<std::uint64_t> frameCount(const ParamNode& config, std::uint64_t asked) {
  if (asked != 0) return asked;
  const ParamNode* run = config.find("run");
  if (run == nullptr) return 150;
  auto frames = run->getOr<std::int64_t>("frames", 150);
  if (!frames) return std::unexpected(frames.error());
  return static_cast<std::uint64_t>(std::max<std::int64_t>(1, *frames));
}

// The settings the bench runs the stages with, read before any device is opened.
struct VisionSetup {
  interaction::HandSettings settings;
  tracking::TrackingConfig tracking;
  std::uint64_t frames = 0;
};

Result<VisionSetup> setup(const ParamNode& config, std::uint64_t asked) {
  VisionSetup v;
  auto visionNode = config.at("vision");
  if (!visionNode) return std::unexpected(visionNode.error());
  auto settings = interaction::HandSettings::parse(**visionNode);
  if (!settings) return std::unexpected(settings.error());
  v.settings = std::move(*settings);
  if (const ParamNode* node = config.find("tracking")) {
    auto parsed = tracking::parseTrackingConfig(*node);
    if (!parsed) return std::unexpected(parsed.error());
    v.tracking = *parsed;
  }
  auto frames = frameCount(config, asked);
  if (!frames) return std::unexpected(frames.error());
  v.frames = *frames;
  return v;
}

Status runFrames(pipeline::Rig& rig, VisionBench& bench, std::uint64_t frames) {
  pipeline::FrameSourceOptions source;
  source.frames = frames;  // >= 1; a recording's end ends the run early
  auto pulled = pipeline::pullFrames(*rig.camera, source, [&](std::uint64_t i, const StereoFrame& f) -> Result<pipeline::FrameAction> {
    if (auto s = bench.frame(f); !s) return std::unexpected(s.error());
    if ((i + 1) % 30 == 0)
      std::fprintf(stderr, "\rimp bench vision: %llu/%llu frames", static_cast<unsigned long long>(i + 1),
                   static_cast<unsigned long long>(frames));
    return pipeline::FrameAction::Next;
  });
  if (!pulled) return std::unexpected(pulled.error());
  return {};
}

}  // namespace

Status runVisionBench(const VisionBenchOptions& args, const Composition& c) {
  auto config = load(args.config);
  if (!config) return std::unexpected(config.error());
  auto v = setup(*config, args.frames);
  if (!v) return std::unexpected(v.error());
  auto rig = c.openRig(*config, (std::filesystem::temp_directory_path() / "imp-bench").string());
  if (!rig) return std::unexpected(rig.error());
  const auto* product = rig->context.find<product::ProductModel>(product::kRigContextKey);
  if (product == nullptr || !product->prototype || !product->board)
    return fail(ErrorCode::InvalidArgument, config->file() + ": the bench tracks the prototype: it needs "
                                            "`prototype:` with tags or a `board:`");
  for (Device* d : std::initializer_list<Device*>{rig->glove.get(), rig->knob.get(), rig->camera.get()})
    if (auto s = d->start(); !s) return s;
  cv::setNumThreads(1);  // the targets are per core; OpenCV would otherwise use them all
  std::fprintf(stderr, "imp bench vision: building the RGB tables...\n");
  auto detect = tracking::DetectStage::create(v->tracking);
  if (!detect) return std::unexpected(detect.error());
  VisionBench bench(*rig, *product, v->settings, std::move(*detect), v->tracking);
  if (auto s = runFrames(*rig, bench, v->frames); !s) return s;
  std::fprintf(stderr, "\n");
  const int w = rig->camera->mode().width, h = rig->camera->mode().height;
  if (args.json) std::printf("%s\n", figuresJson(bench.figures(), w, h).c_str());
  else printTable(bench.figures(), w, h);
  return {};
}

}  // namespace imp::bench
