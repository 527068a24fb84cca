#include "runtime/media/video_settings.hpp"

namespace imp::media {


const char* toString(VideoCodec codec) {
  switch (codec) {
    case VideoCodec::Vp8: return "vp8";
    case VideoCodec::Vp9: return "vp9";
    case VideoCodec::H264: return "h264";
    case VideoCodec::Mjpeg: return "mjpeg";
  }
  return "?";
}

std::string streamFileName(VideoCodec codec, const std::string& stream) {
  switch (codec) {
    case VideoCodec::Vp8:
    case VideoCodec::Vp9: return stream + ".webm";
    case VideoCodec::H264: return stream + ".mp4";
    case VideoCodec::Mjpeg: return stream + ".avi";
  }
  return stream;
}

namespace {

Result<VideoCodec> parseCodec(const ParamNode& video) {
  auto name = video.getOr<std::string>("codec", "h264");
  if (!name) return std::unexpected(name.error());
  for (VideoCodec c : {VideoCodec::Vp8, VideoCodec::Vp9, VideoCodec::H264, VideoCodec::Mjpeg})
    if (*name == toString(c)) return c;
  return video.find("codec")->error("video.codec: expected vp8, vp9, h264 or mjpeg, got '" + *name + "'");
}

Result<bool> parseChroma(const ParamNode& video, VideoCodec codec) {
  const bool full = hasFullChroma(codec);
  const ParamNode* chroma = video.find("chroma");
  if (chroma == nullptr) return full;
  auto v = chroma->as<int>();
  if (!v || (*v != 420 && *v != 444)) return chroma->error("video.chroma: expected 420 or 444");
  if (*v == 444 && !full)
    return chroma->error(std::string("video.chroma: 444 needs codec vp9 or h264; ") + toString(codec) + " has 4:2:0 only");
  return *v == 444;
}

template <class T>
Status inRange(const ParamNode& video, const char* key, T& value, T lo, T hi, const std::string& unit) {
  auto v = video.getOr<T>(key, value);
  if (!v) return std::unexpected(v.error());
  if (!(*v >= lo && *v <= hi))
    return video.find(key)->error(std::string("video.") + key + ": must be within [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "]" + unit);
  value = *v;
  return {};
}

}  // namespace

bool hasFullChroma(VideoCodec codec) { return codec == VideoCodec::Vp9 || codec == VideoCodec::H264; }

int defaultCrf(VideoCodec codec) { return codec == VideoCodec::H264 ? kH264DefaultCrf : kVpxDefaultCrf; }

Result<VideoSettings> parseVideoSection(const ParamNode& config) {
  VideoSettings v;
  const ParamNode* video = config.find("video");
  if (video == nullptr || video->isNull()) return v;
  if (!video->isMap()) return video->error("video: a map {codec, scale, chroma, crf, bitrate_kbps, cluster_s, queue}");
  if (auto s = video->checkKeys({"codec", "scale", "chroma", "crf", "bitrate_kbps", "cluster_s", "queue"}); !s)
    return std::unexpected(s.error());
  auto codec = parseCodec(*video);
  if (!codec) return std::unexpected(codec.error());
  v.codec = *codec;
  v.crf = defaultCrf(v.codec);
  auto chroma = parseChroma(*video, v.codec);
  if (!chroma) return std::unexpected(chroma.error());
  v.chroma444 = *chroma;
  if (auto s = inRange(*video, "scale", v.scale, 0.05, 1.0, " (of the eye's size)"); !s) return std::unexpected(s.error());
  const bool h264 = v.codec == VideoCodec::H264;
  if (auto s = inRange(*video, "crf", v.crf, h264 ? kH264CrfMin : kVpxCrfMin, h264 ? kH264CrfMax : kVpxCrfMax, ""); !s)
    return std::unexpected(s.error());
  if (auto s = inRange(*video, "bitrate_kbps", v.bitrateKbps, kBitrateKbpsMin, kBitrateKbpsMax, " kbit/s"); !s) return std::unexpected(s.error());
  if (auto s = inRange(*video, "cluster_s", v.clusterS, 0.1, 10.0, " s"); !s) return std::unexpected(s.error());
  if (auto s = inRange(*video, "queue", v.queue, 1, 120, " frames"); !s) return std::unexpected(s.error());
  return v;
}

}  // namespace imp::media
