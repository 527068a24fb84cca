#pragma once
// The session's first-person video (dissertation 5.3.3: "the use of a video camera
// allowed us to re-examine each single test"): what each eye was shown, one file per
// eye in the session folder. By `video.codec` (runtime/media/video_settings.hpp): H.264 in
// fragmented MP4 (left.mp4, right.mp4; the default), VP8 or VP9 in WebM, each eye on an
// encoder thread of its own (media::EncoderThread), readable after a kill up to the last
// fragment or cluster; or the Motion-JPEG AVIs of before (MjpegVideo, `imp recover-video`).
//
// offer() runs on the frame loop's thread and never waits: a frame either stream has no
// free buffer for is dropped whole (both eyes), and counted, so every stream holds the
// same frames and written = presented - dropped.
#include <memory>
#include <string>

#include "hal/param_tree.hpp"
#include "hal/result.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/core/presented_frame.hpp"
#include "runtime/media/video_settings.hpp"

namespace imp::media {
class EncoderThread;
}

namespace imp::study {

class MjpegVideo;

struct VideoStats {
  std::string codec;
  std::uint64_t presented = 0;  // frames shown while recording (those lost to the read-back too)
  std::uint64_t written = 0;    // frames in each eye's file
  std::uint64_t dropped = 0;    // presented - written: the encoder or the read-back was behind
  std::uint64_t bytes = 0;      // both files
  std::string error;            // the first failure (recording then stops)
};

// What a session's video is made with: the config's `video:` and the calibrated eye size.
struct SessionVideoSetup {
  media::VideoSettings settings;
  int eyeWidth = 0, eyeHeight = 0;
};

// A run config's `video:` at its camera's rate and calibrated eye size (null camera: the
// section alone, at 0 x 0).
Result<SessionVideoSetup> sessionVideoSetup(const ParamNode& runConfig, const StereoCamera* camera);

class SessionVideo {
 public:
  // `eyeWidth` x `eyeHeight`: the calibrated eye, scaled by settings.scale for the files.
  SessionVideo(std::string dir, const media::VideoSettings& settings, int eyeWidth, int eyeHeight);
  ~SessionVideo();
  SessionVideo(const SessionVideo&) = delete;
  SessionVideo& operator=(const SessionVideo&) = delete;

  // From the frame loop. False: this frame is not recorded (counted in dropped()).
  bool offer(const PresentedFrame& frame);
  std::uint64_t dropped() const { return stats_.dropped; }
  // Encodes what is queued and closes the files.
  VideoStats close();

 private:
  bool openStreams(const PresentedFrame& first);

  std::string dir_;
  media::VideoSettings settings_;
  int width_, height_;
  std::unique_ptr<media::EncoderThread> streams_[2];
  std::unique_ptr<MjpegVideo> mjpeg_;
  VideoStats stats_;
  bool opened_ = false, closed_ = false;
};

}  // namespace imp::study
