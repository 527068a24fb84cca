#include "runtime/pipeline/recorder.hpp"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/image_write.hpp"
#include "runtime/core/out_path.hpp"

namespace imp::pipeline {

namespace {
// sim_devices/replay_inputs.cpp reads this layout.
constexpr const char* kInputsHeader = "frame,device,timestamp_ns,pressed,delta,count,angle_rad,sequence";
}  // namespace
Result<Recorder> Recorder::open(const std::string& dir, const StereoCalibration& calibration) {
  // left/ and right/ are made without following a link planted there: the frames would land
  // outside the recording, which replay then refuses (issue 30, hostile pass 4, case 28).
  for (const char* sub : {"left", "right"})
    if (auto s = files::createFoldersNoFollow(dir, sub); !s) return std::unexpected(s.error());
  if (auto s = calibration::writeStereo(dir + "/calibration.yaml", calibration); !s) return std::unexpected(s.error());
  Recorder r;
  r.dir_ = dir;
  // New files of our own at the names (file_write.hpp): a link planted there is replaced.
  for (auto [file, stream, name] : {std::tuple{&r.indexFile_, &r.index_, "/index.csv"},
                                    std::tuple{&r.inputsFile_, &r.inputs_, "/inputs.csv"}}) {
    auto created = files::NewFile::create(dir + name);
    if (!created) return std::unexpected(created.error());
    file->emplace(std::move(*created));
    stream->open((*file)->openPath(), std::ios::trunc);
    if (!*stream) return fail(ErrorCode::Io, dir + name + ": cannot open for writing");
  }
  r.index_ << "sequence,timestamp_left_ns,timestamp_right_ns,dropped_total,left,right\n";
  r.inputs_ << kInputsHeader << "\n";
  return r;
}

Status Recorder::write(const StereoFrame& frame) {
  if (frame.left.format != PixelFormat::Bgr8 || frame.right.format != PixelFormat::Bgr8)
    return fail(ErrorCode::Unsupported, "recorder: only BGR8 frames are recorded");
  char name[32];
  std::snprintf(name, sizeof name, "%06llu.png", static_cast<unsigned long long>(frame.sequence));
  const std::string left = std::string("left/") + name, right = std::string("right/") + name;
  for (const auto& [file, view] : {std::pair{&left, &frame.left}, std::pair{&right, &frame.right}})
    if (auto s = files::writeImage(dir_ + "/" + *file, toMat(*view), files::Sync::No); !s)
      return fail(ErrorCode::Io, dir_ + ": cannot write frame " + name + ": " + s.error().message);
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
