#include "sim_devices/sim_camera.hpp"

#include "hal/camera_rate.hpp"

#include <cmath>
#include <thread>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/config_files.hpp"
#include "sim_devices/sim_context.hpp"

namespace imp::sim {
namespace {

Result<CameraFaults> parseFaults(const ParamNode& params) {
  CameraFaults f;
  const ParamNode* node = params.find("faults");
  if (node == nullptr) return f;
  if (auto s = node->checkKeys({"drop_every", "drop_probability", "disconnect_at", "reconnect_at", "drop_eye", "seed"}); !s)
    return std::unexpected(s.error());
  auto eye = node->getOr<std::string>("drop_eye", "");
  if (!eye) return std::unexpected(eye.error());
  if (!eye->empty() && *eye != "left" && *eye != "right")
    return node->at("drop_eye").value()->error("expected left or right");
  if (!eye->empty() && !node->has("disconnect_at"))
    return node->at("drop_eye").value()->error("needs disconnect_at (when the eye goes)");
  f.dropEye = eye->empty() ? -1 : (*eye == "left" ? 0 : 1);
  auto every = node->getOr<int>("drop_every", 0);
  auto prob = node->getOr<double>("drop_probability", 0.0);
  auto disc = node->getOr<double>("disconnect_at", -1.0);
  auto reconn = node->getOr<double>("reconnect_at", -1.0);
  auto seed = node->getOr<std::int64_t>("seed", 1);
  for (const Error* e : {every ? nullptr : &every.error(), prob ? nullptr : &prob.error(),
                         disc ? nullptr : &disc.error(), reconn ? nullptr : &reconn.error(),
                         seed ? nullptr : &seed.error()})
    if (e) return std::unexpected(*e);
  if (*every < 0) return node->at("drop_every").value()->error("must be >= 0");
  if (*prob < 0 || *prob > 1) return node->at("drop_probability").value()->error("must be in 0..1");
  if (*reconn >= 0 && *reconn <= *disc)
    return node->at("reconnect_at").value()->error("must be after disconnect_at");
  f.dropEvery = *every;
  f.dropProbability = *prob;
  f.disconnectAt = *disc;
  f.reconnectAt = *reconn;
  f.seed = static_cast<std::uint64_t>(*seed);
  return f;
}

Result<RenderSettings> parseRender(const ParamNode& p) {
  RenderSettings r;
  auto ss = p.getOr<int>("supersample", r.supersample);
  auto blur = p.getOr<double>("blur_sigma", r.blurSigma);
  auto noise = p.getOr<double>("noise_sigma", r.noiseSigma);
  auto exposure = p.getOr<double>("exposure", r.exposure);
  for (const Error* e : {ss ? nullptr : &ss.error(), blur ? nullptr : &blur.error(),
                         noise ? nullptr : &noise.error(), exposure ? nullptr : &exposure.error()})
    if (e) return std::unexpected(*e);
  if (*ss < 1 || *ss > 4) return p.at("supersample").value()->error("must be 1..4");
  if (*blur < 0) return p.at("blur_sigma").value()->error("must be >= 0");
  if (*noise < 0) return p.at("noise_sigma").value()->error("must be >= 0");
  if (*exposure <= 0) return p.at("exposure").value()->error("must be > 0");
  r.supersample = *ss;
  r.blurSigma = *blur;
  r.noiseSigma = *noise;
  r.exposure = *exposure;
  return r;
}

}  // namespace

Result<std::unique_ptr<StereoCamera>> SimCamera::create(const DeviceRequest& request) {
  const ParamNode& p = request.params;
  if (auto s = p.checkKeys({"backend", "required", "calibration", "fps", "buffers", "noise_sigma",
                            "blur_sigma", "exposure", "supersample", "stereo_skew_us", "faults",
                            "truth_background"});
      !s)
    return std::unexpected(s.error());
  auto calibNode = p.at("calibration");
  if (!calibNode) return std::unexpected(calibNode.error());
  auto calibPath = (*calibNode)->as<std::string>();
  if (!calibPath) return std::unexpected(calibPath.error());
  auto calib = calibration::readStereo(config::resolveRelative(p.file(), *calibPath));
  if (!calib) return withContext(calib.error(), (*calibNode)->where() + ": ");
  auto render = parseRender(p);
  if (!render) return std::unexpected(render.error());
  auto faults = parseFaults(p);
  if (!faults) return std::unexpected(faults.error());
  auto fps = readCameraFps(p, "fps", 30.0);
  if (!fps) return std::unexpected(fps.error());
  auto buffers = p.getOr<int>("buffers", 4);
  if (!buffers) return std::unexpected(buffers.error());
  if (*buffers < 2 || *buffers > 32) return p.at("buffers").value()->error("must be 2..32");
  auto skew = p.getOr<double>("stereo_skew_us", 0.0);
  if (!skew) return std::unexpected(skew.error());
  auto truthBackground = p.getOr<bool>("truth_background", false);
  if (!truthBackground) return std::unexpected(truthBackground.error());
  const ParamNode* scenarioNode = request.context.find<ParamNode>(kScenarioKey);
  if (scenarioNode == nullptr)
    return request.params.error("the sim camera films the run config's `scenario:` (head keyframes), and it has none",
                                ErrorCode::NotFound);
  auto scene = Scene::build(productModel(request), *scenarioNode);
  if (!scene) return std::unexpected(scene.error());
  auto clock = sharedClock(request);
  if (!clock) return std::unexpected(clock.error());

  std::unique_ptr<SimCamera> camera(new SimCamera(request.name, std::move(*scene), *calib, *render,
                                                  *faults, *buffers, *clock));
  camera->stereoSkewNs_ = static_cast<TimestampNs>(*skew * 1000.0);
  camera->truthBackground_ = *truthBackground;
  if (camera->scene_.arm.present) {
    auto arm = sharedArm(request);
    if (!arm) return std::unexpected(arm.error());
    camera->arm_ = std::move(*arm);
  }
  const CameraMode mode{calib->left.width, calib->left.height, *fps, PixelFormat::Bgr8};
  if (auto s = camera->configure(mode); !s) return std::unexpected(s.error());
  return std::unique_ptr<StereoCamera>(std::move(camera));
}

SimCamera::SimCamera(std::string name, Scene scene, StereoCalibration calib, RenderSettings render,
                     CameraFaults faults, int buffers, std::shared_ptr<SimClock> clock)
    : life_(std::move(name)),
      scene_(std::move(scene)),
      calib_(calib),
      render_(render),
      faults_(faults),
      buffers_(buffers),
      clock_(std::move(clock)),
      faultRng_(faults.seed),
      noiseRng_(scene_.seed) {}

std::vector<CameraMode> SimCamera::modes() const {
  // The renderer follows the calibration, so the size is fixed; the rate is free.
  std::vector<CameraMode> m;
  for (double fps : {15.0, 30.0, 60.0, 90.0})
    m.push_back({calib_.left.width, calib_.left.height, fps, PixelFormat::Bgr8});
  return m;
}

Status SimCamera::configure(const CameraMode& mode) {
  if (auto s = life_.requireNot(DeviceState::Running, "configure"); !s) return s;
  if (mode.width != calib_.left.width || mode.height != calib_.left.height ||
      mode.format != PixelFormat::Bgr8 || !(mode.fps > 0))
    return fail(ErrorCode::InvalidArgument,
                "camera '" + life_.name() + "': mode " + std::to_string(mode.width) + "x" +
                    std::to_string(mode.height) + " " + toString(mode.format) +
                    " not supported (the simulated camera renders BGR8 at its calibrated size " +
                    std::to_string(calib_.left.width) + "x" + std::to_string(calib_.left.height) + ")");
  mode_ = mode;
  pool_.allocate(buffers_, cv::Size(mode.width, mode.height), true);
  deviceTruth_.assign(static_cast<std::size_t>(buffers_), DeviceTruth{});
  for (DeviceTruth& d : deviceTruth_)
    for (int e = 0; e < 2; ++e) {
      if (scene_.arm.present) d.mask[e].create(mode.height, mode.width, CV_8U);
      if (truthBackground_) d.background[e].create(mode.height, mode.width, CV_8UC3);
    }
  leftEye_ = std::make_unique<EyeRenderer>(scene_, calib_.left, render_);
  rightEye_ = std::make_unique<EyeRenderer>(scene_, calib_.right, render_);
  return {};
}

Status SimCamera::start() {
  if (auto s = life_.toRunning(); !s) return s;
  clock_->start();
  nextIndex_ = static_cast<std::uint64_t>(std::ceil(clock_->now() * mode_.fps - 1e-9));
  dropped_ = 0;
  mono_ = 0;
  return {};
}

Status SimCamera::stop() { return life_.toStopped(); }

std::string SimCamera::describe() const {
  return "simulated stereo camera " + std::to_string(mode_.width) + "x" +
         std::to_string(mode_.height) + " @ " + std::to_string(static_cast<int>(mode_.fps)) +
         " Hz, " + std::to_string(scene_.tags.size()) + " tags, " + std::to_string(buffers_) +
         " buffers" + (clock_->realtime() ? ", real time" : ", fast");
}

bool SimCamera::dropThisFrame(std::uint64_t index) {
  bool drop = faults_.dropEvery > 0 && index > 0 && index % static_cast<std::uint64_t>(faults_.dropEvery) == 0;
  if (faults_.dropProbability > 0)
    drop = std::uniform_real_distribution<double>(0, 1)(faultRng_) < faults_.dropProbability || drop;
  return drop;
}

bool SimCamera::disconnectedAt(double t) const {
  return faults_.disconnectAt >= 0 && t >= faults_.disconnectAt &&
         (faults_.reconnectAt < 0 || t < faults_.reconnectAt);
}

Result<FrameLease> SimCamera::acquire(TimestampNs timeoutNs) {
  if (auto s = life_.require(DeviceState::Running, "acquire"); !s) return std::unexpected(s.error());
  std::uint64_t index = nextIndex_;
  if (clock_->realtime()) {
    // Frames whose time has passed were missed by a slow consumer: dropped.
    const auto due = static_cast<std::uint64_t>(std::floor(clock_->now() * mode_.fps));
    if (due > index) {
      dropped_ += due - index;
      index = due;
    }
    const double wait = index / mode_.fps - clock_->now();
    if (wait > nsToSeconds(timeoutNs))
      return fail(ErrorCode::Timeout, noFrameWithin("camera '" + life_.name() + "'", nsToSeconds(timeoutNs), mode_.fps));
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
  for (;; ++index) {
    const double t = index / mode_.fps;
    clock_->advanceTo(t);
    if (disconnectedAt(t) && faults_.dropEye < 0) {
      nextIndex_ = index + 1;
      return fail(ErrorCode::Disconnected, "camera '" + life_.name() + "': disconnected (simulated) at t=" +
                                               std::to_string(faults_.disconnectAt) + " s");
    }
    if (!dropThisFrame(index)) break;
    ++dropped_;
  }
  nextIndex_ = index + 1;
  FramePool::Slot* slot = pool_.take();
  if (slot == nullptr) {
    ++dropped_;
    return fail(ErrorCode::InvalidState, "camera '" + life_.name() + "': all " +
                                             std::to_string(pool_.size()) +
                                             " buffers are lent out; release a frame first");
  }
  renderInto(*slot, index, index / mode_.fps);
  dropEyeIfGone(*slot, index / mode_.fps);
  return pool_.lend(slot);
}

// The eye's camera is unplugged: its view is empty (its truth is kept for the error
// statistics), the other eye's frames go on, as the v4l2 backend delivers them.
void SimCamera::dropEyeIfGone(FramePool::Slot& slot, double t) {
  StereoFrame& f = slot.frame;
  f.left = FramePool::view(slot.left);
  f.right = FramePool::view(slot.right);
  if (faults_.dropEye >= 0 && disconnectedAt(t)) {
    (faults_.dropEye == 0 ? f.left : f.right) = ImageView{};
    (faults_.dropEye == 0 ? f.timestampLeft : f.timestampRight) = faults_.dropEye == 0 ? f.timestampRight : f.timestampLeft;
    ++mono_;
  }
  f.monoTotal = mono_;
}

void SimCamera::renderInto(FramePool::Slot& slot, std::uint64_t index, double t) {
  const Eigen::Isometry3d T_world_camL = scene_.head.T_world_cam(t);
  FrameTruth& truth = slot.truth;
  truth.simTimeS = t;
  renderEyes(slot, t);
  truth.fingertipBoard = scene_.fingertipBoard(t);
  truth.hoveredControl = scene_.controlHit(T_world_camL.translation(), truth.fingertipBoard);
  StereoFrame& f = slot.frame;
  f.timestampLeft = clock_->toMonotonic(t);
  f.timestampRight = f.timestampLeft + stereoSkewNs_;
  f.sequence = index;
  f.droppedTotal = dropped_;
}

// Both eyes, the arm posed where the shared arm is at the frame's sim time.
void SimCamera::renderEyes(FramePool::Slot& slot, double t) {
  const Eigen::Isometry3d T_world_camL = scene_.head.T_world_cam(t);
  const Eigen::Isometry3d T_world_camR = T_world_camL * calib_.T_camR_camL().inverse();
  FrameTruth& truth = slot.truth;
  ArmPose pose;
  truth.devicePresent = arm_ != nullptr;
  if (arm_) {
    truth.deviceJoints = arm_->jointsAt(secondsToNs(t));
    truth.T_board_deviceBase = scene_.arm.T_board_base;
    pose = scene_.armPose(truth.deviceJoints);
  }
  DeviceTruth& extra = deviceTruth_[static_cast<std::size_t>(slot.index)];
  auto targets = [&](int e, cv::Mat& bgr, cv::Mat& hand) {
    return EyeTargets{bgr, hand, arm_ ? &extra.mask[e] : nullptr, truthBackground_ ? &extra.background[e] : nullptr};
  };
  const ArmPose* armPose = arm_ ? &pose : nullptr;
  leftEye_->render(t, T_world_camL, armPose, targets(0, slot.left, slot.maskLeft), truth.left, noiseRng_);
  rightEye_->render(t, T_world_camR, armPose, targets(1, slot.right, slot.maskRight), truth.right, noiseRng_);
}

}  // namespace imp::sim
