// The fault matrix's rows around the disk and the process: the file system filling up while
// the run records, the run killed (SIGKILL) while it records, and a camera frame that
// arrives corrupt.
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "hal/clock.hpp"
#include "runtime/faults/fault_cases.hpp"
#include "runtime/faults/fault_loop.hpp"

namespace imp::faults {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& what) {
  return fs::temp_directory_path() / ("imp-faults-" + what + "-" + std::to_string(getpid()));
}

// Lines of the recording's index.csv after its header, and how many name two readable images.
std::pair<std::uint64_t, std::uint64_t> readableRecording(const fs::path& dir) {
  std::ifstream index(dir / "index.csv");
  std::string line;
  std::getline(index, line);
  std::uint64_t lines = 0, readable = 0;
  while (std::getline(index, line)) {
    ++lines;
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    readable += fields.size() == 6 && !cv::imread((dir / fields[4]).string()).empty() &&
                !cv::imread((dir / fields[5]).string()).empty();
  }
  return {lines, readable};
}

int aviFrames(const std::string& path) {
  cv::VideoCapture in(path, cv::CAP_OPENCV_MJPEG);
  int n = 0;
  for (cv::Mat f; in.isOpened() && in.read(f) && !f.empty();) ++n;
  return n;
}

}  // namespace

FaultRow fullDiskWhileRecording(const FaultParts& parts, const ParamNode& config) {
  FaultRow row{.name = "full_disk_while_recording"};
  const fs::path disk = scratch("disk");
  fs::create_directories(disk);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=6m") != 0) {
    row.ran = false;
    row.detail = std::string("cannot mount a small tmpfs to fill (") + std::strerror(errno) + "): run as root";
    fs::remove(disk);
    return row;
  }
  LoopPlan plan;
  plan.recordDir = (disk / "rec").string();
  const LoopOutcome o = runFaultLoop(parts, config, plan);
  const auto [indexed, readable] = readableRecording(disk / "rec");
  ::umount(disk.c_str());
  fs::remove_all(disk);
  if (!o.error.empty()) return {.name = row.name, .detail = "the run failed: " + o.error};
  const bool full = o.stats.recordingError.find("the disk is full") != std::string::npos;
  row.recovered = full && o.stats.frames == plan.frames && readable == indexed;
  row.clock = "none";  // the run never stopped
  row.eventsLost = o.eventsLost();
  row.detail = "a 6 MiB disk: recording stopped after " + std::to_string(o.stats.recordedFrames) + " frames (" +
               o.stats.recordingError + "); the run went on to frame " + std::to_string(o.stats.frames) + "; " +
               std::to_string(readable) + " of " + std::to_string(indexed) + " indexed frames readable";
  return row;
}

FaultRow sigkillDuringRecording(const FaultParts& parts, const std::string& configPath) {
  FaultRow row{.name = "sigkill_during_recording"};
  const fs::path dir = scratch("kill");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string out = (dir / "out").string(), rec = (dir / "rec").string();
  const pid_t child = fork();
  if (child == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen((dir / "log").c_str(), "w", stderr);
    execl(self.c_str(), self.c_str(), "run", "--config", configPath.c_str(), "--frames", "100000", "--pace", "fast",
          "--no-degrade", "--out", out.c_str(), "--record", rec.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 1200 && readableRecording(rec).first < 30; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  const auto [indexed, readable] = readableRecording(rec);
  std::string video = "no video check (built without the file display)";
  if (parts.recoverAvi) {
    const TimestampNs t0 = monotonicNowNs();
    auto mended = parts.recoverAvi(out + "/frames.avi");
    row.recoveryMs = static_cast<double>(monotonicNowNs() - t0) * 1e-6;  // imp recover-video's work
    row.clock = "wall";
    const int playable = mended ? aviFrames(out + "/frames.avi") : 0;
    video = mended ? "imp recover-video kept " + std::to_string(*mended) + " video frames, " +
                         std::to_string(playable) + " play back"
                   : "the video could not be mended: " + mended.error().message;
    row.recovered = indexed >= 30 && readable == indexed && playable > 0;
  } else {
    row.recovered = indexed >= 30 && readable == indexed;
  }
  row.detail = "killed after " + std::to_string(indexed) + " recorded frames: " + std::to_string(readable) +
               " of them readable; " + video;
  fs::remove_all(dir);
  return row;
}

FaultRow corruptMjpegFrame(const FaultParts& parts) {
  FaultRow row{.name = "corrupt_mjpeg_frame", .through = "the V4L2 driver's MJPEG decoder (no camera here)"};
  if (!parts.decodeMjpeg) {
    row.ran = false;
    row.detail = "built without the V4L2 driver";
    return row;
  }
  cv::Mat image(600, 800, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(image, image, {9, 9}, 3);
  std::vector<std::uint8_t> good;
  cv::imencode(".jpg", image, good);
  const std::vector<std::uint8_t> cut(good.begin(), good.begin() + static_cast<long>(good.size() * 3 / 5));
  std::vector<std::uint8_t> noise(good.size());
  std::mt19937 rng(17);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  cv::Mat out(600, 800, CV_8UC3);
  const auto decodes = [&](const std::vector<std::uint8_t>& bytes) {
    return parts.decodeMjpeg(bytes.data(), bytes.size(), out);
  };
  const TimestampNs t0 = monotonicNowNs();
  const bool cutRefused = !decodes(cut), noiseRefused = !decodes(noise);
  const bool nextDecodes = decodes(good);
  row.recoveryMs = static_cast<double>(monotonicNowNs() - t0) * 1e-6;  // refusing both, decoding the next
  row.clock = "wall";
  row.recovered = cutRefused && noiseRefused && nextDecodes;
  row.detail = std::string("a frame cut at 60 %: ") + (cutRefused ? "refused" : "ACCEPTED") + "; random bytes: " +
               (noiseRefused ? "refused" : "ACCEPTED") + "; the next whole frame " +
               (nextDecodes ? "decodes" : "does NOT decode") + " (a refused frame is a failed acquire: the loop retries)";
  return row;
}

}  // namespace imp::faults
