#include "runtime/study/session_video.hpp"

#include <cmath>
#include <filesystem>

#include "runtime/media/encoder_thread.hpp"
#include "runtime/study/mjpeg_video.hpp"

namespace imp::study {
namespace {

int evenScaled(int size, double scale) { return std::max(2, static_cast<int>(std::lround(size * scale / 2.0)) * 2); }

}  // namespace

SessionVideo::SessionVideo(std::string dir, const media::VideoSettings& settings, int eyeWidth, int eyeHeight)
    : dir_(std::move(dir)), settings_(settings), width_(evenScaled(eyeWidth, settings.scale)),
      height_(evenScaled(eyeHeight, settings.scale)) {
  stats_.codec = media::toString(settings.codec);
  if (settings_.codec == media::VideoCodec::Mjpeg) mjpeg_ = std::make_unique<MjpegVideo>(dir_, settings_.fps);
}

SessionVideo::~SessionVideo() { close(); }

bool SessionVideo::openStreams(const PresentedFrame& first) {
  opened_ = true;
  // Without a calibrated size (a test's frames): the first frame's.
  if (width_ <= 2 || height_ <= 2) width_ = evenScaled(first.left.width, 1), height_ = evenScaled(first.left.height, 1);
  const char* names[2] = {"left", "right"};
  for (int e = 0; e < 2; ++e) {
    auto t = media::EncoderThread::start(dir_ + "/" + media::streamFileName(settings_.codec, names[e]), settings_,
                                         width_, height_);
    if (!t) {
      stats_.error = t.error().message;
      return false;
    }
    streams_[e] = std::move(*t);
  }
  return true;
}

bool SessionVideo::offer(const PresentedFrame& frame) {
  if (closed_) return false;
  stats_.presented += 1 + frame.lostBefore;
  stats_.dropped += frame.lostBefore;
  bool taken = false;
  if (frame.left.empty() || frame.right.empty()) {
    // an eye missing: not recorded (the compositor always draws both; a CPU overlay may not)
  } else if (mjpeg_) {
    taken = mjpeg_->offer(frame);
  } else if (stats_.error.empty() && (opened_ || openStreams(frame)) && streams_[0]->ready() && streams_[1]->ready()) {
    // Both have a free buffer, and only this thread takes them: both offers succeed.
    taken = streams_[0]->offer(frame.left, frame.presentedNs);
    taken = streams_[1]->offer(frame.right, frame.presentedNs) && taken;
  }
  if (!taken) ++stats_.dropped;
  return taken;
}

VideoStats SessionVideo::close() {
  if (closed_) return stats_;
  closed_ = true;
  if (mjpeg_) {
    const MjpegStats m = mjpeg_->close();
    stats_.written = m.written;
    if (stats_.error.empty()) stats_.error = m.error;
    for (const char* f : {"/left.avi", "/right.avi"}) {
      std::error_code ec;
      stats_.bytes += std::filesystem::file_size(dir_ + f, ec);
    }
    return stats_;
  }
  for (auto& s : streams_) {
    if (!s) continue;
    const media::StreamStats st = s->close();
    stats_.written = st.written;
    stats_.bytes += st.bytes;
    if (stats_.error.empty()) stats_.error = st.error;
  }
  return stats_;
}

Result<SessionVideoSetup> sessionVideoSetup(const ParamNode& runConfig, const StereoCamera* camera) {
  auto settings = media::parseVideoSection(runConfig);  // the session video's (issue 27)
  if (!settings) return std::unexpected(settings.error());
  SessionVideoSetup video{*settings, 0, 0};
  if (camera != nullptr) {
    video.settings.fps = camera->mode().fps > 0 ? camera->mode().fps : 30.0;
    video.eyeWidth = camera->calibration().left.width;
    video.eyeHeight = camera->calibration().left.height;
  }
  return video;
}

}  // namespace imp::study
