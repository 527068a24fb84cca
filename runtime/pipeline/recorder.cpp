#include "runtime/pipeline/recorder.hpp"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/image_mat.hpp"

namespace imp::pipeline {

namespace {
// sim_devices/replay_inputs.cpp reads this layout.
constexpr const char* kInputsHeader = "frame,device,timestamp_ns,pressed,delta,count,angle_rad,sequence";
}  // namespace
Result<Recorder> Recorder::open(const std::string& dir, const StereoCalibration& calibration) {
  std::error_code ec;
  for (const char* sub : {"left", "right"}) std::filesystem::create_directories(dir + "/" + sub, ec);
  if (ec) return fail(ErrorCode::Io, dir + ": cannot create the recording directory: " + ec.message());
  if (auto s = calibration::writeStereo(dir + "/calibration.yaml", calibration); !s) return std::unexpected(s.error());
  Recorder r;
  r.dir_ = dir;
  r.index_.open(dir + "/index.csv", std::ios::trunc);
  if (!r.index_) return fail(ErrorCode::Io, dir + "/index.csv: cannot open for writing");
  r.index_ << "sequence,timestamp_left_ns,timestamp_right_ns,dropped_total,left,right\n";
  r.inputs_.open(dir + "/inputs.csv", std::ios::trunc);
  if (!r.inputs_) return fail(ErrorCode::Io, dir + "/inputs.csv: cannot open for writing");
  r.inputs_ << kInputsHeader << "\n";
  return r;
}

Status Recorder::write(const StereoFrame& frame) {
  if (frame.left.format != PixelFormat::Bgr8 || frame.right.format != PixelFormat::Bgr8)
    return fail(ErrorCode::Unsupported, "recorder: only BGR8 frames are recorded");
  char name[32];
  std::snprintf(name, sizeof name, "%06llu.png", static_cast<unsigned long long>(frame.sequence));
  const std::string left = std::string("left/") + name, right = std::string("right/") + name;
  errno = 0;
  if (!cv::imwrite(dir_ + "/" + left, toMat(frame.left)) || !cv::imwrite(dir_ + "/" + right, toMat(frame.right)))
    return fail(ErrorCode::Io, dir_ + ": cannot write frame " + name + ": " + files::writeFailureReason(dir_ + "/" + left, errno));
  index_ << frame.sequence << ',' << frame.timestampLeft << ',' << frame.timestampRight << ','
         << frame.droppedTotal << ',' << left << ',' << right << '\n';
  index_.flush();  // a crash later in the run keeps what was recorded so far
  if (!index_) return fail(ErrorCode::Io, dir_ + "/index.csv: write failed: " + files::writeFailureReason(dir_ + "/" + left, errno));
  ++count_;
  return {};
}

Status Recorder::writeInputs(std::uint64_t frame, std::span<const SwitchEvent> presses,
                             std::span<const EncoderEvent> turns) {
  if (presses.empty() && turns.empty()) return {};
  for (const SwitchEvent& e : presses)
    inputs_ << frame << ",switch," << e.timestamp << ',' << (e.pressed ? 1 : 0) << ",0,0,0," << e.sequence << '\n';
  char angle[32];
  for (const EncoderEvent& e : turns) {
    std::snprintf(angle, sizeof angle, "%.17g", e.angleRad);
    inputs_ << frame << ",encoder," << e.timestamp << ",0," << e.delta << ',' << e.count << ',' << angle << ','
            << e.sequence << '\n';
  }
  inputs_.flush();
  if (!inputs_) return fail(ErrorCode::Io, dir_ + "/inputs.csv: write failed: " + files::writeFailureReason(dir_ + "/inputs.csv", errno));
  return {};
}

}  // namespace imp::pipeline
