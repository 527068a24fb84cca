#include "drivers/file/file_display.hpp"

#include <cerrno>

#include <filesystem>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "runtime/core/file_write.hpp"
#include "runtime/core/image_write.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/out_path.hpp"

namespace imp::drivers {
namespace {

class FileDisplay final : public Display {
 public:
  FileDisplay(std::string name, std::string outDir, std::string dir, int every, bool sideBySide, std::string video,
              double videoFps)
      : life_(std::move(name)), outDir_(std::move(outDir)), dir_(std::move(dir)), every_(every), sideBySide_(sideBySide),
        video_(std::move(video)), videoFps_(videoFps) {}

  DeviceState state() const override { return life_.state(); }
  Status start() override {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) return fail(ErrorCode::Io, "display '" + life_.name() + "': cannot create " + dir_ + ": " + ec.message());
    const std::string what = "display '" + life_.name() + "'";
    if (auto s = files::checkResolvesUnder(outDir_, dir_, what + " dir"); !s) return s;
    if (!video_.empty())
      if (auto s = files::checkResolvesUnder(outDir_, std::filesystem::path(video_).parent_path().string(), what + " video");
          !s)
        return s;
    return life_.toRunning();
  }
  Status stop() override {
    writer_.release();
    videoFile_.reset();
    return life_.toStopped();
  }
  std::string describe() const override {
    return "PNG files in " + dir_ + (sideBySide_ ? " (side by side" : " (one per eye") +
           (every_ > 1 ? ", every " + std::to_string(every_) + "th frame)" : ")") +
           (video_.empty() ? "" : ", every frame into " + video_);
  }

  Status present(const CompositedFrame& frame) override {
    if (auto s = life_.require(DeviceState::Running, "present"); !s) return s;
    const bool png = presented_++ % static_cast<std::uint64_t>(every_) == 0;
    if (!png && video_.empty()) return {};
    auto left = asMat(frame.left), right = asMat(frame.right);
    if (!left || !right) return fail(ErrorCode::InvalidArgument, "display '" + life_.name() + "': unsupported pixel format");
    if (!video_.empty())
      if (auto s = writeVideo(*left, *right); !s) return s;
    if (!png) return {};
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06llu", static_cast<unsigned long long>(frame.sequence));
    if (sideBySide_) {
      cv::hconcat(*left, *right, joined_);
      return write(dir_ + "/" + name + ".png", joined_);
    }
    if (auto s = write(dir_ + "/" + name + "_left.png", *left); !s) return s;
    return write(dir_ + "/" + name + "_right.png", *right);
  }

 private:
  static std::optional<cv::Mat> asMat(const ImageView& v) {
    if (v.empty()) return std::nullopt;
    switch (v.format) {
      case PixelFormat::Bgr8:
      case PixelFormat::Gray8: return toMat(v);
      case PixelFormat::Rgba8: {
        cv::Mat bgr;
        cv::cvtColor(toMat(v), bgr, cv::COLOR_RGBA2BGR);
        return bgr;
      }
      default: return std::nullopt;
    }
  }

  // Both eyes side by side, every frame, as Motion-JPEG in AVI. OpenCV's own writer, not
  // FFmpeg's: it hands every 32 KiB to the disk (FFmpeg's kept 40 frames in memory), and it is
  // the layout `imp recover-video` mends after a killed run.
  Status writeVideo(const cv::Mat& left, const cv::Mat& right) {
    cv::hconcat(left, right, videoFrame_);
    if (videoFrame_.channels() == 1) cv::cvtColor(videoFrame_, videoFrame_, cv::COLOR_GRAY2BGR);
    if (!writer_.isOpened()) {
      // A new file of our own, which the writer opens at its temporary name (it wants one
      // ending in .avi) and which then replaces whatever is at frames.avi - a link too.
      auto file = files::NewFile::createUnplaced(video_);
      if (!file) return std::unexpected(file.error());
      videoFile_.emplace(std::move(*file));
      try {
        writer_.open(videoFile_->openPath(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), videoFps_,
                     videoFrame_.size(), true);
      } catch (const cv::Exception& e) {
        return fail(ErrorCode::Io, video_ + ": " + e.msg);
      }
      if (!writer_.isOpened()) return fail(ErrorCode::Io, video_ + ": cannot open for writing (Motion-JPEG AVI)");
      if (auto s = videoFile_->place(); !s) return writer_.release(), s;
    }
    writer_.write(videoFrame_);
    return {};
  }

  // Each frame a new file renamed over its name, not synced: a crash loses the last frames,
  // never a whole one, and never writes through a link.
  Status write(const std::string& path, const cv::Mat& image) { return files::writeImage(path, image, files::Sync::No); }

  Lifecycle life_;
  std::string outDir_;
  std::string dir_;
  int every_;
  bool sideBySide_;
  std::uint64_t presented_ = 0;
  cv::Mat joined_, videoFrame_;
  std::string video_;
  double videoFps_;
  std::optional<files::NewFile> videoFile_;
  cv::VideoWriter writer_;
};

Result<std::unique_ptr<Display>> createFileDisplay(const DeviceRequest& request) {
  const ParamNode& p = request.params;
  if (auto s = p.checkKeys({"backend", "required", "dir", "every", "layout", "video", "video_fps"}); !s)
    return std::unexpected(s.error());
  auto dir = p.getOr<std::string>("dir", "frames");
  auto every = p.getOr<int>("every", 1);
  auto layout = p.getOr<std::string>("layout", "side_by_side");
  if (!dir) return std::unexpected(dir.error());
  if (!every) return std::unexpected(every.error());
  if (!layout) return std::unexpected(layout.error());
  auto video = p.getOr<std::string>("video", "");
  auto fps = p.getOr<double>("video_fps", 30.0);
  if (!video) return std::unexpected(video.error());
  if (!fps) return std::unexpected(fps.error());
  if (*fps <= 0) return p.at("video_fps").value()->error("must be > 0");
  if (!video->empty() && std::filesystem::path(*video).extension() != ".avi")
    return p.at("video").value()->error("the video is Motion-JPEG in AVI: give a .avi file name");
  if (*every < 1) return p.at("every").value()->error("must be >= 1");
  if (*layout != "side_by_side" && *layout != "per_eye")
    return p.at("layout").value()->error("expected 'side_by_side' or 'per_eye'");
  // Both under --out, as the docs say (issue 30: `dir: /etc`, `video: ../../x.avi` wrote outside it).
  const std::string& out = request.context.outputDir;
  if (const std::string why = files::notUnderOut(*dir); !why.empty()) return p.at("dir").value()->error(why);
  if (!video->empty())
    if (const std::string why = files::notUnderOut(*video); !why.empty()) return p.at("video").value()->error(why);
  const std::string videoPath = video->empty() ? "" : files::underOut(out, *video);
  return std::make_unique<FileDisplay>(request.name, out.empty() ? "." : out, files::underOut(out, *dir), *every,
                                       *layout == "side_by_side", videoPath, *fps);
}

}  // namespace

void registerFileDisplay(DeviceRegistry& registry) { registry.add<Display>("file", &createFileDisplay); }

}  // namespace imp::drivers
