#include "drivers/v4l2/v4l2_stereo_camera.hpp"

#include <linux/videodev2.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>

#include "drivers/v4l2/frame_convert.hpp"
#include "drivers/v4l2/stereo_pairer.hpp"
#include "drivers/v4l2/v4l2_capture.hpp"
#include "drivers/v4l2/v4l2_eye.hpp"
#include "hal/camera_rate.hpp"
#include "runtime/core/calibration_io.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/frame_pool.hpp"
#include "runtime/core/log.hpp"

namespace imp::drivers {
namespace {

constexpr int kPollSliceMs = 5;

class V4l2StereoCamera final : public StereoCamera {
 public:
  V4l2StereoCamera(std::string name, V4l2Eye left, V4l2Eye right, StereoCalibration calib, CameraMode mode,
                   TimestampNs toleranceNs, int buffers, V4l2Clock clock)
      : life_(std::move(name)), calib_(calib), mode_(mode), eyes_{std::move(left), std::move(right)},
        pairer_(toleranceNs), clock_(std::move(clock)) {
    pool_.allocate(buffers, cv::Size(mode.width, mode.height), false);
  }

  DeviceState state() const override { return life_.state(); }
  Status start() override {
    if (auto s = life_.requireNot(DeviceState::Running, "start"); !s) return s;
    for (auto& e : eyes_)  // an eye that went away while stopped is reopened by acquire()
      if (e.present())
        if (auto s = e.capture().start(); !s) return s;
    mono_ = 0;
    return life_.toRunning();
  }
  Status stop() override {
    if (auto s = life_.toStopped(); !s) return s;
    for (const PairCandidate& c : pairer_.drain())
      if (eyes_[c.eye].present()) (void)eyes_[c.eye].capture().requeue(c.index);
    for (auto& e : eyes_)
      if (e.present()) (void)e.capture().stop();
    return {};
  }
  std::string describe() const override {
    return "V4L2 stereo camera " + eyes_[0].device() + " + " + eyes_[1].device() + ", " + std::to_string(mode_.width) +
           "x" + std::to_string(mode_.height) + " @ " + std::to_string(static_cast<int>(mode_.fps)) + " Hz";
  }
  std::vector<CameraMode> modes() const override { return {mode_}; }
  Status configure(const CameraMode& mode) override {
    if (auto s = life_.requireNot(DeviceState::Running, "configure"); !s) return s;
    if (mode == mode_) return {};
    return fail(ErrorCode::Unsupported, "camera '" + life_.name() + "': the V4L2 mode is set in the rig config");
  }
  CameraMode mode() const override { return mode_; }
  int bufferCount() const override { return pool_.size(); }
  const StereoCalibration& calibration() const override { return calib_; }

  // Pairs the eyes' frames; with one eye gone, the other's frames come alone (mono),
  // and the gone eye is reopened when its back-off is due.
  Result<FrameLease> acquire(TimestampNs timeoutNs) override {
    if (auto s = life_.require(DeviceState::Running, "acquire"); !s) return std::unexpected(s.error());
    const TimestampNs deadline = monotonicNowNs() + timeoutNs;
    for (int turn = 0; monotonicNowNs() < deadline; turn ^= 1) {
      reopenDue();
      if (!eyes_[0].present() && !eyes_[1].present()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(kPollSliceMs));
        continue;
      }
      if (!eyes_[turn].present()) continue;
      auto buf = eyes_[turn].capture().dequeue(kPollSliceMs);
      if (!buf) {
        if (buf.error().code == ErrorCode::Timeout) continue;
        if (buf.error().code != ErrorCode::Disconnected) return std::unexpected(buf.error());
        lose(turn, buf.error());
        continue;
      }
      pending_[turn] = *buf;
      if (!eyes_[turn ^ 1].present()) return deliver(turn, PairCandidate{turn, buf->index, buf->timestamp}, std::nullopt);
      const PairResult r = pairer_.offer({turn, buf->index, buf->timestamp});
      for (const PairCandidate& c : r.unpaired) (void)eyes_[c.eye].capture().requeue(c.index);
      if (r.pair) return deliver(0, r.pair->first, r.pair->second);
    }
    if (!eyes_[0].present() && !eyes_[1].present())
      return fail(ErrorCode::Disconnected, "camera '" + life_.name() + "': both cameras are gone (" + eyes_[0].device() +
                                               ", " + eyes_[1].device() + "); reopening them with back-off");
    return fail(ErrorCode::Timeout, "camera '" + life_.name() + "': no stereo pair within the timeout");
  }

 private:
  void reopenDue() {
    const bool streaming = life_.state() == DeviceState::Running;
    for (V4l2Eye& e : eyes_)
      if (!e.present()) (void)e.reopenIfDue(clock_(), streaming);
  }

  // The pairer's waiting frames: the lost eye's buffer went with its device, the other's goes back.
  void lose(int eye, const Error& why) {
    for (const PairCandidate& c : pairer_.drain())
      if (c.eye != eye) (void)eyes_[c.eye].capture().requeue(c.index);
    lostErrorFrames_ += eyes_[eye].capture().errorFrames();
    eyes_[eye].lost(clock_(), why, eyes_[eye ^ 1].present());
  }

  void requeue(const std::optional<PairCandidate> (&c)[2]) {
    for (int e = 0; e < 2; ++e)
      if (c[e] && eyes_[e].present()) (void)eyes_[e].capture().requeue(c[e]->index);
  }

  // One frame per eye given (a pair, or one eye alone while the other is gone).
  Result<FrameLease> deliver(int firstEye, const PairCandidate& a, std::optional<PairCandidate> b) {
    std::optional<PairCandidate> c[2];
    c[firstEye] = a;
    c[firstEye ^ 1] = b;
    FramePool::Slot* slot = pool_.take();
    if (slot == nullptr) {  // the caller holds every buffer: drop the frame, as a driver would
      requeue(c);
      ++dropped_;
      return fail(ErrorCode::InvalidState, "camera '" + life_.name() + "': all buffers are lent out; release a frame first");
    }
    Status converted;
    cv::Mat* images[2] = {&slot->left, &slot->right};
    for (int e = 0; e < 2 && converted; ++e)
      if (c[e]) converted = convert(eyes_[e].capture(), pending_[e], *images[e]);
    requeue(c);
    if (!converted) {
      pool_.recycle(slot->index);
      return std::unexpected(converted.error());
    }
    StereoFrame& f = slot->frame;
    ImageView* views[2] = {&f.left, &f.right};
    for (int e = 0; e < 2; ++e)
      *views[e] = c[e] ? FramePool::view(*images[e]) : ImageView{};
    f.timestampLeft = c[0] ? c[0]->timestamp : c[1]->timestamp;
    f.timestampRight = c[1] ? c[1]->timestamp : c[0]->timestamp;
    if (!c[0] || !c[1]) ++mono_;
    f.sequence = sequence_++;
    f.droppedTotal = dropped_ + pairer_.unpairedCount() + errorFrames();
    f.monoTotal = mono_;
    return pool_.lend(slot);
  }

  // Frames the driver flagged as damaged, requeued unseen (a vanished eye's go with it).
  std::uint64_t errorFrames() const {
    std::uint64_t n = lostErrorFrames_;
    for (const V4l2Eye& e : eyes_)
      if (e.present()) n += e.capture().errorFrames();
    return n;
  }

  static Status convert(const V4l2Capture& eye, const CapturedBuffer& b, cv::Mat& out) {
    const FrameGeometry g{eye.pixelFormat(), eye.width(), eye.height(), eye.stride()};
    return convertFrame(g, b.data, b.bytes, eye.device(), out);
  }

  Lifecycle life_;
  StereoCalibration calib_;
  CameraMode mode_;
  V4l2Eye eyes_[2];
  StereoPairer pairer_;
  V4l2Clock clock_;
  CapturedBuffer pending_[2];  // each eye's latest dequeued buffer: the one the pairer holds
  FramePool pool_;
  std::uint64_t sequence_ = 0, dropped_ = 0, mono_ = 0, lostErrorFrames_ = 0;
};

Result<CameraControl> control(const ParamNode& c, const char* key, std::uint32_t id) {
  auto v = c.get<int>(key);
  if (!v) return std::unexpected(v.error());
  return CameraControl{key, id, static_cast<std::int32_t>(*v)};
}

Result<CaptureConfig> captureConfig(const ParamNode& p, const char* eye) {
  CaptureConfig c;
  auto eyeNode = p.at(eye);
  if (!eyeNode) return std::unexpected(eyeNode.error());
  if (auto s = (*eyeNode)->checkKeys({"device"}); !s) return std::unexpected(s.error());
  auto device = (*eyeNode)->get<std::string>("device");
  auto w = p.getOr<int>("width", 800), h = p.getOr<int>("height", 600), b = p.getOr<int>("buffers", 4);
  auto fps = readCameraFps(p, "fps", 30.0);
  auto format = p.getOr<std::string>("format", "YUYV");
  for (const Error* e : {device ? nullptr : &device.error(), w ? nullptr : &w.error(), h ? nullptr : &h.error(),
                         b ? nullptr : &b.error(), fps ? nullptr : &fps.error(), format ? nullptr : &format.error()})
    if (e) return std::unexpected(*e);
  if (*format != "YUYV" && *format != "MJPG") return p.at("format").value()->error("expected YUYV or MJPG");
  if (*b < 4 || *b > 32) return p.at("buffers").value()->error("must be 4..32");
  c.device = *device, c.width = *w, c.height = *h, c.buffers = *b, c.fps = *fps, c.format = *format;
  if (const ParamNode* ctl = p.find("controls")) {
    if (auto s = ctl->checkKeys({"exposure", "gain", "white_balance", "saturation"}); !s) return std::unexpected(s.error());
    for (const ConfigurableControl& k : configurableControls()) {
      if (!ctl->has(k.key)) continue;
      auto cv = control(*ctl, k.key, k.id);
      if (!cv) return std::unexpected(cv.error());
      c.controls.push_back(*cv);
    }
  }
  return c;
}

// `reopen_backoff_s: [first, max]`: how soon a vanished camera is first tried again, and
// the longest wait between tries (each failed try doubles the wait).
Result<ReopenBackoff> reopenBackoff(const ParamNode& p) {
  const ParamNode* node = p.find("reopen_backoff_s");
  if (node == nullptr) return ReopenBackoff(secondsToNs(0.25), secondsToNs(4));
  auto v = node->asNumbers(2);
  if (!v) return std::unexpected(v.error());
  if (!((*v)[0] > 0) || (*v)[1] < (*v)[0]) return node->error("expected [first, max] seconds with 0 < first <= max");
  return ReopenBackoff(secondsToNs((*v)[0]), secondsToNs((*v)[1]));
}

// The rate the two cameras run at, as their drivers report it (G_PARM): the camera's mode
// says what is, not what was asked. Two eyes at different rates cannot pair every frame,
// so that is refused; a rate other than the configured one is a warning.
Result<double> rateInForce(const ParamNode& p, double asked, double left, double right) {
  if (left == 0 && right == 0) return asked;  // neither driver reports a rate (no V4L2_CAP_TIMEPERFRAME)
  const double l = left ? left : right, r = right ? right : left;
  if (std::abs(l - r) > 0.01 * std::max(l, r))
    return p.error("the cameras run at different rates (left " + std::to_string(l) + " Hz, right " +
                   std::to_string(r) + " Hz): give both the same size, format and fps");
  if (std::abs(l - asked) > 0.01 * asked)
    log::get("v4l2")->warn("{}: fps {} asked, the cameras run at {:.3f} Hz (the nearest rate they offer)", p.where(),
                           asked, l);
  return l;
}

// Two free-running cameras have a random phase: the nearest frame of the other eye is at
// most half a period away, so a tolerance under half the period leaves some phases never
// paired (an 8 ms one missed 52 % of phases at 30 Hz). Default: half the period in force,
// plus 1 ms for the jitter of USB frame timestamps (uvcvideo stamps a frame when its first
// packet arrives, uvc_video.c; USB frames are 1 ms). A smaller value is only for cameras
// triggered together (genlock).
Result<TimestampNs> pairTolerance(const ParamNode& p, double fps) {
  const double halfPeriodMs = 500.0 / fps;
  if (!p.has("pair_tolerance_ms")) return static_cast<TimestampNs>((halfPeriodMs + 1.0) * 1e6);
  auto tol = p.get<double>("pair_tolerance_ms");
  if (!tol) return std::unexpected(tol.error());
  if (!(*tol > 0)) return p.at("pair_tolerance_ms").value()->error("must be > 0 ms");
  if (*tol < halfPeriodMs)
    log::get("v4l2")->warn("{}: {} ms is under half the frame period ({:.1f} ms): unless the "
                           "cameras are triggered together, some start-up phases will never pair",
                           p.at("pair_tolerance_ms").value()->where(), *tol, halfPeriodMs);
  return static_cast<TimestampNs>(*tol * 1e6);
}

}  // namespace

void registerV4l2Camera(DeviceRegistry& registry, std::function<std::shared_ptr<V4l2Io>()> io, V4l2Clock clock) {
  registry.add<StereoCamera>("v4l2", [io, clock](const DeviceRequest& req) -> Result<std::unique_ptr<StereoCamera>> {
    const ParamNode& p = req.params;
    if (auto s = p.checkKeys({"backend", "required", "left", "right", "width", "height", "fps", "format", "buffers",
                              "pair_tolerance_ms", "calibration", "controls", "reopen_backoff_s"});
        !s)
      return std::unexpected(s.error());
    auto calibPath = p.get<std::string>("calibration");
    if (!calibPath) return std::unexpected(calibPath.error());
    auto calib = calibration::readStereo(config::resolveRelative(p.file(), *calibPath));
    if (!calib) return withContext(calib.error(), p.at("calibration").value()->where() + ": ");
    auto backoff = reopenBackoff(p);
    if (!backoff) return std::unexpected(backoff.error());
    auto left = captureConfig(p, "left");
    if (!left) return std::unexpected(left.error());
    auto right = captureConfig(p, "right");
    if (!right) return std::unexpected(right.error());
    if (calib->left.width != left->width || calib->left.height != left->height)
      return p.error("the calibration is for " + std::to_string(calib->left.width) + "x" +
                     std::to_string(calib->left.height) + ", the cameras are set to " + std::to_string(left->width) +
                     "x" + std::to_string(left->height));
    auto sys = io();
    auto l = V4l2Capture::open(sys, *left);
    if (!l) return withContext(l.error(), p.at("left").value()->where() + ": ");
    auto r = V4l2Capture::open(sys, *right);
    if (!r) return withContext(r.error(), p.at("right").value()->where() + ": ");
    auto fps = rateInForce(p, left->fps, (*l)->fps(), (*r)->fps());
    if (!fps) return std::unexpected(fps.error());
    auto tolerance = pairTolerance(p, *fps);
    if (!tolerance) return std::unexpected(tolerance.error());
    const CameraMode mode{left->width, left->height, *fps, PixelFormat::Bgr8};
    return std::make_unique<V4l2StereoCamera>(req.name, V4l2Eye("left", sys, *left, std::move(*l), *backoff),
                                              V4l2Eye("right", sys, *right, std::move(*r), *backoff), *calib, mode,
                                              *tolerance, left->buffers, clock);
  });
}

}  // namespace imp::drivers
