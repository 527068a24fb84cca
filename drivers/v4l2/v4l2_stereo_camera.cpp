#include "drivers/v4l2/v4l2_stereo_camera.hpp"

#include <linux/videodev2.h>

#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/v4l2/stereo_pairer.hpp"
#include "drivers/v4l2/v4l2_capture.hpp"
#include "runtime/calibration/calibration_io.hpp"
#include "runtime/config/config_files.hpp"

namespace imp::drivers {
namespace {

constexpr int kPollSliceMs = 5;

class V4l2StereoCamera final : public StereoCamera, private FrameRecycler {
 public:
  V4l2StereoCamera(std::string name, std::unique_ptr<V4l2Capture> left, std::unique_ptr<V4l2Capture> right,
                   StereoCalibration calib, CameraMode mode, TimestampNs toleranceNs, int buffers)
      : life_(std::move(name)), calib_(calib), mode_(mode), pairer_(toleranceNs) {
    eyes_[0] = std::move(left);
    eyes_[1] = std::move(right);
    slots_.resize(static_cast<std::size_t>(buffers));
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      Slot& s = slots_[i];
      s.left.create(mode.height, mode.width, CV_8UC3);
      s.right.create(mode.height, mode.width, CV_8UC3);
      s.frame.left = {s.left.cols, s.left.rows, s.left.step, PixelFormat::Bgr8, s.left.data};
      s.frame.right = {s.right.cols, s.right.rows, s.right.step, PixelFormat::Bgr8, s.right.data};
    }
  }

  DeviceState state() const override { return life_.state(); }
  Status start() override {
    if (auto s = life_.requireNot(DeviceState::Running, "start"); !s) return s;
    for (auto& e : eyes_)
      if (auto s = e->start(); !s) return s;
    return life_.toRunning();
  }
  Status stop() override {
    if (auto s = life_.toStopped(); !s) return s;
    for (const PairCandidate& c : pairer_.drain()) (void)eyes_[c.eye]->requeue(c.index);
    for (auto& e : eyes_) (void)e->stop();
    return {};
  }
  std::string describe() const override {
    return "V4L2 stereo camera " + eyes_[0]->device() + " + " + eyes_[1]->device() + ", " + std::to_string(mode_.width) +
           "x" + std::to_string(mode_.height) + " @ " + std::to_string(static_cast<int>(mode_.fps)) + " Hz";
  }
  std::vector<CameraMode> modes() const override { return {mode_}; }
  Status configure(const CameraMode& mode) override {
    if (auto s = life_.requireNot(DeviceState::Running, "configure"); !s) return s;
    if (mode == mode_) return {};
    return fail(ErrorCode::Unsupported, "camera '" + life_.name() + "': the V4L2 mode is set in the rig config");
  }
  CameraMode mode() const override { return mode_; }
  int bufferCount() const override { return static_cast<int>(slots_.size()); }
  const StereoCalibration& calibration() const override { return calib_; }

  Result<FrameLease> acquire(TimestampNs timeoutNs) override {
    if (auto s = life_.require(DeviceState::Running, "acquire"); !s) return std::unexpected(s.error());
    const TimestampNs deadline = monotonicNowNs() + timeoutNs;
    for (int turn = 0; monotonicNowNs() < deadline; turn ^= 1) {
      auto buf = eyes_[turn]->dequeue(kPollSliceMs);
      if (!buf) {
        if (buf.error().code == ErrorCode::Timeout) continue;
        return std::unexpected(buf.error());
      }
      const PairResult r = pairer_.offer({turn, buf->index, buf->timestamp});
      for (const PairCandidate& c : r.unpaired) (void)eyes_[c.eye]->requeue(c.index);
      pending_[turn] = *buf;
      if (r.pair) return deliver(r.pair->first, r.pair->second);
    }
    return fail(ErrorCode::Timeout, "camera '" + life_.name() + "': no stereo pair within the timeout");
  }

 private:
  struct Slot {
    cv::Mat left, right;
    StereoFrame frame;
    bool lent = false;
  };

  Result<FrameLease> deliver(const PairCandidate& l, const PairCandidate& r) {
    Slot* slot = nullptr;
    {
      std::lock_guard lock(mutex_);
      for (Slot& s : slots_)
        if (!s.lent && slot == nullptr) slot = &s, s.lent = true;
    }
    if (slot == nullptr) {  // the caller holds every buffer: drop the pair, as a driver would
      (void)eyes_[0]->requeue(l.index), (void)eyes_[1]->requeue(r.index);
      ++dropped_;
      return fail(ErrorCode::InvalidState, "camera '" + life_.name() + "': all buffers are lent out; release a frame first");
    }
    Status converted = convert(*eyes_[0], lastBuffer(0, l.index), slot->left);
    if (converted) converted = convert(*eyes_[1], lastBuffer(1, r.index), slot->right);
    (void)eyes_[0]->requeue(l.index), (void)eyes_[1]->requeue(r.index);
    if (!converted) {
      recycle(static_cast<int>(slot - slots_.data()));
      return std::unexpected(converted.error());
    }
    slot->frame.timestampLeft = l.timestamp;
    slot->frame.timestampRight = r.timestamp;
    slot->frame.sequence = sequence_++;
    slot->frame.droppedTotal = dropped_ + pairer_.unpairedCount();
    return FrameLease(this, static_cast<int>(slot - slots_.data()), &slot->frame);
  }

  // The pairer holds at most one frame per eye, always that eye's latest dequeued buffer.
  const CapturedBuffer& lastBuffer(int eye, int /*index*/) const { return pending_[eye]; }

  static Status convert(const V4l2Capture& eye, const CapturedBuffer& b, cv::Mat& out) {
    if (eye.pixelFormat() == V4L2_PIX_FMT_YUYV) {
      if (b.bytes < eye.stride() * static_cast<std::size_t>(eye.height()))
        return fail(ErrorCode::Io, eye.device() + ": short YUYV frame (" + std::to_string(b.bytes) + " bytes)");
      const cv::Mat yuyv(eye.height(), eye.width(), CV_8UC2, const_cast<std::uint8_t*>(b.data), eye.stride());
      cv::cvtColor(yuyv, out, cv::COLOR_YUV2BGR_YUYV);
      return {};
    }
    const cv::Mat jpeg(1, static_cast<int>(b.bytes), CV_8UC1, const_cast<std::uint8_t*>(b.data));
    cv::Mat decoded = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    if (decoded.empty() || decoded.size() != out.size())
      return fail(ErrorCode::Io, eye.device() + ": MJPEG frame does not decode to " + std::to_string(out.cols) + "x" +
                                     std::to_string(out.rows));
    decoded.copyTo(out);
    return {};
  }

  void recycle(int slot) override {
    std::lock_guard lock(mutex_);
    if (slot >= 0 && static_cast<std::size_t>(slot) < slots_.size()) slots_[static_cast<std::size_t>(slot)].lent = false;
  }

  Lifecycle life_;
  StereoCalibration calib_;
  CameraMode mode_;
  std::unique_ptr<V4l2Capture> eyes_[2];
  StereoPairer pairer_;
  CapturedBuffer pending_[2];
  std::vector<Slot> slots_;
  std::mutex mutex_;
  std::uint64_t sequence_ = 0, dropped_ = 0;
};

Result<std::pair<std::uint32_t, std::int32_t>> control(const ParamNode& c, const char* key, std::uint32_t id) {
  auto v = c.get<int>(key);
  if (!v) return std::unexpected(v.error());
  return std::pair{id, static_cast<std::int32_t>(*v)};
}

Result<CaptureConfig> captureConfig(const ParamNode& p, const char* eye) {
  CaptureConfig c;
  auto eyeNode = p.at(eye);
  if (!eyeNode) return std::unexpected(eyeNode.error());
  if (auto s = (*eyeNode)->checkKeys({"device"}); !s) return std::unexpected(s.error());
  auto device = (*eyeNode)->get<std::string>("device");
  auto w = p.getOr<int>("width", 800), h = p.getOr<int>("height", 600), b = p.getOr<int>("buffers", 4);
  auto fps = p.getOr<double>("fps", 30.0);
  auto format = p.getOr<std::string>("format", "YUYV");
  for (const Error* e : {device ? nullptr : &device.error(), w ? nullptr : &w.error(), h ? nullptr : &h.error(),
                         b ? nullptr : &b.error(), fps ? nullptr : &fps.error(), format ? nullptr : &format.error()})
    if (e) return std::unexpected(*e);
  if (*format != "YUYV" && *format != "MJPG") return p.at("format").value()->error("expected YUYV or MJPG");
  if (*b < 4 || *b > 32) return p.at("buffers").value()->error("must be 4..32");
  c.device = *device, c.width = *w, c.height = *h, c.buffers = *b, c.fps = *fps, c.format = *format;
  if (const ParamNode* ctl = p.find("controls")) {
    if (auto s = ctl->checkKeys({"exposure", "gain", "white_balance", "saturation"}); !s) return std::unexpected(s.error());
    const std::pair<const char*, std::uint32_t> known[] = {{"exposure", V4L2_CID_EXPOSURE_ABSOLUTE},
                                                           {"gain", V4L2_CID_GAIN},
                                                           {"white_balance", V4L2_CID_WHITE_BALANCE_TEMPERATURE},
                                                           {"saturation", V4L2_CID_SATURATION}};
    for (auto [key, id] : known) {
      if (!ctl->has(key)) continue;
      auto cv = control(*ctl, key, id);
      if (!cv) return std::unexpected(cv.error());
      c.controls.push_back(*cv);
    }
  }
  return c;
}

}  // namespace

void registerV4l2Camera(DeviceRegistry& registry, std::function<std::shared_ptr<V4l2Io>()> io) {
  registry.add<StereoCamera>("v4l2", [io](const DeviceRequest& req) -> Result<std::unique_ptr<StereoCamera>> {
    const ParamNode& p = req.params;
    if (auto s = p.checkKeys({"backend", "required", "left", "right", "width", "height", "fps", "format", "buffers",
                              "pair_tolerance_ms", "calibration", "controls"});
        !s)
      return std::unexpected(s.error());
    auto calibPath = p.get<std::string>("calibration");
    if (!calibPath) return std::unexpected(calibPath.error());
    auto calib = calibration::readStereo(config::resolveRelative(p.file(), *calibPath));
    if (!calib) return withContext(calib.error(), p.at("calibration").value()->where() + ": ");
    auto tol = p.getOr<double>("pair_tolerance_ms", 8.0);
    if (!tol) return std::unexpected(tol.error());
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
    const CameraMode mode{left->width, left->height, left->fps, PixelFormat::Bgr8};
    return std::make_unique<V4l2StereoCamera>(req.name, std::move(*l), std::move(*r), *calib, mode,
                                              static_cast<TimestampNs>(*tol * 1e6), left->buffers);
  });
}

}  // namespace imp::drivers
