#include "sim_devices/replay_camera.hpp"

#include "hal/camera_rate.hpp"


#include <opencv2/imgcodecs.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <tuple>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/csv_file.hpp"

namespace imp::sim {
namespace {

constexpr const char* kIndexHeader = "sequence,timestamp_left_ns,timestamp_right_ns,dropped_total,left,right";

// The longest pause between two recorded frames a replay takes: far above any camera's
// period or a reopened camera's gap (seconds), far below what a flipped bit or a spliced
// row gives (issue 30: 1e17 ns, 3 years, played as "no frame within the timeout ... 4.9e-07
// fps", naming neither the file nor the line).
constexpr TimestampNs kMaxFrameGapNs = 60'000'000'000;

std::string duration(double s) {
  char text[48];
  if (s < 120) std::snprintf(text, sizeof text, "%.3g s", s);
  else if (s < 2 * 86400) std::snprintf(text, sizeof text, "%.3g h", s / 3600);
  else if (s < 2 * 365.25 * 86400) std::snprintf(text, sizeof text, "%.3g days", s / 86400);
  else std::snprintf(text, sizeof text, "%.3g years", s / (365.25 * 86400));
  return text;
}

// Each eye's timestamps grow from row to row, by at most kMaxFrameGapNs.
Status checkFollows(const RecordedFrame& before, const RecordedFrame& r, const std::string& where) {
  for (const auto& [name, then, now] : {std::tuple{"timestamp_left_ns", before.timestampLeft, r.timestampLeft},
                                        std::tuple{"timestamp_right_ns", before.timestampRight, r.timestampRight}}) {
    if (now <= then)
      return fail(ErrorCode::InvalidArgument, where + name + " " + std::to_string(now) + " is not after " +
                                                  std::to_string(then) + " of the row before: timestamps must increase");
    // Unsigned: the difference of two int64 far apart (a negative row) does not overflow.
    const std::uint64_t step = static_cast<std::uint64_t>(now) - static_cast<std::uint64_t>(then);
    if (step > static_cast<std::uint64_t>(kMaxFrameGapNs)) {
      char gap[48];
      std::snprintf(gap, sizeof gap, "%g", static_cast<double>(step));
      return fail(ErrorCode::InvalidArgument, where + name + " jumps by " + gap + " ns (" +
                                                  duration(static_cast<double>(step) * 1e-9) +
                                                  ") from the row before; frames more than 60 s apart are refused");
    }
  }
  return {};
}

// A frame's file as its row names it: a file inside the recording's folder, there now
// (issue 30, hostile pass 3, case 15: `../outside_secret.png` was read from outside the
// recording without a word, and a missing file was found only while playing). `root` is the
// folder's canonical path: a link in the recording that leads out of it is refused too.
Status checkFrameFile(const std::filesystem::path& root, const std::string& file, const char* column,
                      const std::string& where) {
  namespace fs = std::filesystem;
  const fs::path relative(file);
  const std::string named = where + column + " '" + file + "'";
  if (relative.is_absolute() || std::any_of(relative.begin(), relative.end(), [](const fs::path& c) { return c == ".."; }))
    return fail(ErrorCode::InvalidArgument, named + ": not a path inside the recording (absolute, or with '..')");
  std::error_code ec;
  const fs::path real = fs::canonical(root / relative, ec);
  if (ec) return fail(ErrorCode::NotFound, named + ": no such file in the recording");
  if (std::mismatch(root.begin(), root.end(), real.begin(), real.end()).first != root.end())
    return fail(ErrorCode::InvalidArgument, named + ": a link that leads out of the recording");
  if (!fs::is_regular_file(real, ec)) return fail(ErrorCode::InvalidArgument, named + ": not a regular file");
  return {};
}

}  // namespace

Result<std::vector<RecordedFrame>> readRecordingIndex(const std::string& dir) {
  const std::string path = dir + "/index.csv";
  auto rows = readCsvFile(path, kIndexHeader, "cannot open the recording index");
  if (!rows) return std::unexpected(rows.error());
  std::error_code ec;
  const std::filesystem::path root = std::filesystem::canonical(dir, ec);
  if (ec) return fail(ErrorCode::NotFound, dir + ": " + ec.message());
  std::vector<RecordedFrame> frames;
  for (const CsvRow& row : *rows) {
    const std::vector<std::string>& f = row.fields;
    RecordedFrame r;
    if (f.size() != 6 || !parseCsvField(f[0], r.sequence) || !parseCsvField(f[1], r.timestampLeft) ||
        !parseCsvField(f[2], r.timestampRight) || !parseCsvField(f[3], r.droppedTotal) || f[4].empty() || f[5].empty())
      return fail(ErrorCode::InvalidArgument, path + ":" + std::to_string(row.line) +
                                                  ": expected 4 integers and 2 file names");
    r.leftFile = f[4];
    r.rightFile = f[5];
    r.line = row.line;
    const std::string where = path + ":" + std::to_string(row.line) + ": ";
    if (!frames.empty())
      if (auto s = checkFollows(frames.back(), r, where); !s) return std::unexpected(s.error());
    for (auto [file, column] : {std::pair{&r.leftFile, "left"}, {&r.rightFile, "right"}})
      if (auto s = checkFrameFile(root, *file, column, where); !s) return std::unexpected(s.error());
    frames.push_back(std::move(r));
  }
  if (frames.empty()) return fail(ErrorCode::InvalidArgument, path + ": the recording has no frames");
  return frames;
}

Result<std::unique_ptr<StereoCamera>> ReplayCamera::create(const DeviceRequest& request) {
  const ParamNode& p = request.params;
  if (auto s = p.checkKeys({"backend", "required", "dir", "loop", "pace", "buffers"}); !s)
    return std::unexpected(s.error());
  auto dir = p.get<std::string>("dir");
  if (!dir) return std::unexpected(dir.error());
  auto loop = p.getOr<bool>("loop", false);
  if (!loop) return std::unexpected(loop.error());
  auto pace = p.getOr<std::string>("pace", "fast");
  if (!pace) return std::unexpected(pace.error());
  if (*pace != "fast" && *pace != "realtime")
    return p.at("pace").value()->error("expected 'fast' or 'realtime'");
  auto buffers = p.getOr<int>("buffers", 4);
  if (!buffers) return std::unexpected(buffers.error());
  if (*buffers < 2 || *buffers > 32) return p.at("buffers").value()->error("must be 2..32");
  auto camera = open(request.name, config::resolveRelative(p.file(), *dir), *loop, *pace == "realtime", *buffers);
  if (!camera) return withContext(camera.error(), p.at("dir").value()->where() + ": ");
  auto cursor = sharedReplayCursor(request);
  if (!cursor) return std::unexpected(cursor.error());
  static_cast<ReplayCamera&>(**camera).cursor_ = std::move(*cursor);
  return camera;
}

Result<std::unique_ptr<StereoCamera>> ReplayCamera::open(const std::string& name, const std::string& dir,
                                                         bool loop, bool realtime, int buffers) {
  std::unique_ptr<ReplayCamera> cam(new ReplayCamera(name, dir));
  auto frames = readRecordingIndex(dir);
  if (!frames) return std::unexpected(frames.error());
  auto calib = calibration::readStereo(dir + "/calibration.yaml");
  if (!calib) return std::unexpected(calib.error());
  cam->frames_ = std::move(*frames);
  cam->calib_ = *calib;
  cam->loop_ = loop;
  cam->realtime_ = realtime;
  cam->buffers_ = buffers;
  double fps = 30;
  if (cam->frames_.size() > 1) {
    const double span = nsToSeconds(cam->frames_.back().timestampLeft - cam->frames_.front().timestampLeft);
    const double steps = static_cast<double>(cam->frames_.back().sequence - cam->frames_.front().sequence);
    if (span > 0 && steps > 0) fps = steps / span;
  }
  if (auto s = cam->configure({calib->left.width, calib->left.height, fps, PixelFormat::Bgr8}); !s)
    return std::unexpected(s.error());
  return std::unique_ptr<StereoCamera>(std::move(cam));
}

Status ReplayCamera::configure(const CameraMode& mode) {
  if (auto s = life_.requireNot(DeviceState::Running, "configure"); !s) return s;
  if (mode.width != calib_.left.width || mode.height != calib_.left.height)
    return fail(ErrorCode::InvalidArgument, "camera '" + life_.name() + "': a replay plays at its recorded size " +
                                                std::to_string(calib_.left.width) + "x" +
                                                std::to_string(calib_.left.height));
  mode_ = mode;
  pool_.allocate(buffers_, cv::Size(mode.width, mode.height), false);
  return {};
}

Status ReplayCamera::start() {
  if (auto s = life_.toRunning(); !s) return s;
  next_ = 0;
  playbackStartNs_ = monotonicNowNs();
  return {};
}

std::string ReplayCamera::describe() const {
  return "replay of " + dir_ + ": " + std::to_string(frames_.size()) + " stereo frames " +
         std::to_string(mode_.width) + "x" + std::to_string(mode_.height) + (loop_ ? ", looping" : "");
}

Result<FrameLease> ReplayCamera::acquire(TimestampNs timeoutNs) {
  if (auto s = life_.require(DeviceState::Running, "acquire"); !s) return std::unexpected(s.error());
  if (next_ >= frames_.size()) {
    if (!loop_) return fail(ErrorCode::NotFound, "camera '" + life_.name() + "': end of recording " + dir_);
    next_ = 0;
    playbackStartNs_ = monotonicNowNs();
  }
  const RecordedFrame& r = frames_[next_];
  if (realtime_) {
    const TimestampNs due = playbackStartNs_ + (r.timestampLeft - frames_.front().timestampLeft);
    const TimestampNs wait = due - monotonicNowNs();
    if (wait > timeoutNs)  // a pause in the recording (up to a minute): say which row
      return fail(ErrorCode::Timeout, noFrameWithin("camera '" + life_.name() + "'", nsToSeconds(timeoutNs), mode_.fps) +
                                          ": " + dir_ + "/index.csv:" + std::to_string(r.line) + " is due in " +
                                          duration(nsToSeconds(wait)) + " at the recorded pace");
    if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
  }
  FramePool::Slot* slot = pool_.take();
  if (slot == nullptr)
    return fail(ErrorCode::InvalidState, "camera '" + life_.name() + "': all buffers are lent out");
  for (auto [file, mat] : {std::pair{&r.leftFile, &slot->left}, {&r.rightFile, &slot->right}}) {
    const std::string path = dir_ + "/" + *file;
    cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    if (img.empty() || img.size() != mat->size()) {
      pool_.recycle(slot->index);
      ++next_;
      return fail(ErrorCode::Io, path + ": " + (img.empty() ? "cannot read the image" : "wrong image size"));
    }
    img.copyTo(*mat);
  }
  slot->frame.timestampLeft = r.timestampLeft;
  slot->frame.timestampRight = r.timestampRight;
  slot->frame.sequence = r.sequence;
  slot->frame.droppedTotal = r.droppedTotal;
  if (cursor_) {
    cursor_->frame = r.sequence;
    cursor_->started = true;
  }
  ++next_;
  return pool_.lend(slot);
}

}  // namespace imp::sim
