#include "runtime/media/stream_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <filesystem>
#include <optional>

#include "runtime/core/file_write.hpp"

namespace imp::media {

std::string avError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct StreamEncoder::Av {
  // The file a new one of our own, put at the name at once (a link there is replaced, never
  // written through: file_write.hpp); FFmpeg writes it through /proc/self/fd/N.
  std::optional<files::NewFile> file;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  int swsW = 0, swsH = 0;
  AVPixelFormat swsFrom = AV_PIX_FMT_NONE;
  bool headerWritten = false;
  ~Av() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

namespace {

AVPixelFormat avFormatOf(PixelFormat f) {
  switch (f) {
    case PixelFormat::Rgba8: return AV_PIX_FMT_RGBA;
    case PixelFormat::Rgb8: return AV_PIX_FMT_RGB24;
    case PixelFormat::Bgr8: return AV_PIX_FMT_BGR24;
    case PixelFormat::Gray8: return AV_PIX_FMT_GRAY8;
    case PixelFormat::Yuyv: return AV_PIX_FMT_YUYV422;
  }
  return AV_PIX_FMT_NONE;
}

const char* encoderName(VideoCodec c) {
  switch (c) {
    case VideoCodec::Vp8: return "libvpx";
    case VideoCodec::Vp9: return "libvpx-vp9";
    case VideoCodec::H264: return "libx264";
    case VideoCodec::Mjpeg: return "mjpeg";
  }
  return "";
}

// Realtime settings, one thread per stream (the streams run side by side): libvpx's
// realtime deadline with its fastest speed that still uses the quality target; x264's
// ultrafast preset with zero latency (no frames held back), but with CABAC, which ultrafast
// turns off: on the sim rig's frames 13 % fewer bytes at the same PSNR for about 0.15 ms
// more a frame (imp bench video, docs/video.md).
void setCodecOptions(AVCodecContext* c, const VideoSettings& s) {
  const std::string crf = std::to_string(s.crf);
  if (s.codec == VideoCodec::H264) {
    av_opt_set(c->priv_data, "preset", "ultrafast", 0);
    av_opt_set(c->priv_data, "tune", "zerolatency", 0);
    av_opt_set(c->priv_data, "crf", crf.c_str(), 0);
    av_opt_set(c->priv_data, "x264-params", "cabac=1", 0);
    return;
  }
  av_opt_set(c->priv_data, "deadline", "realtime", 0);
  av_opt_set(c->priv_data, "cpu-used", s.codec == VideoCodec::Vp9 ? "8" : "10", 0);
  av_opt_set(c->priv_data, "crf", crf.c_str(), 0);
  av_opt_set(c->priv_data, "lag-in-frames", "0", 0);
  if (s.codec == VideoCodec::Vp9) av_opt_set(c->priv_data, "row-mt", "0", 0);
  c->qmin = std::min(s.crf, 4);
  c->qmax = 63;
  // libvpx's crf is a constrained quality: the bit rate is its ceiling.
  c->bit_rate = static_cast<std::int64_t>(s.bitrateKbps) * 1000;
}

}  // namespace

StreamEncoder::StreamEncoder(std::string path, const VideoSettings& settings)
    : path_(std::move(path)), settings_(settings), av_(std::make_unique<Av>()) {}

StreamEncoder::~StreamEncoder() {
  if (!closed_) (void)close();
}

Result<std::unique_ptr<StreamEncoder>> StreamEncoder::open(const std::string& path, const VideoSettings& settings,
                                                           int width, int height) {
  if (settings.codec == VideoCodec::Mjpeg)
    return fail(ErrorCode::InvalidArgument, path + ": video.codec mjpeg is the AVI writer, not this encoder");
  if (width < 2 || height < 2 || width % 2 != 0 || height % 2 != 0)
    return fail(ErrorCode::InvalidArgument, path + ": the video's size must be even, got " + std::to_string(width) +
                                                "x" + std::to_string(height));
  av_log_set_level(AV_LOG_ERROR);  // libvpx and x264 otherwise print their banners on every file
  std::unique_ptr<StreamEncoder> e(new StreamEncoder(path, settings));
  if (auto s = e->openCodec(width, height); !s) return std::unexpected(s.error());
  if (auto s = e->openContainer(); !s) return std::unexpected(s.error());
  return e;
}

Status StreamEncoder::openCodec(int width, int height) {
  const AVCodec* codec = avcodec_find_encoder_by_name(encoderName(settings_.codec));
  if (codec == nullptr)
    return fail(ErrorCode::Unsupported, path_ + ": this FFmpeg has no encoder " + encoderName(settings_.codec) +
                                            " (video.codec " + toString(settings_.codec) + ")");
  AVCodecContext* c = av_->codec = avcodec_alloc_context3(codec);
  av_->frame = av_frame_alloc();
  av_->packet = av_packet_alloc();
  if (c == nullptr || av_->frame == nullptr || av_->packet == nullptr) return fail(ErrorCode::Io, path_ + ": out of memory");
  c->width = width;
  c->height = height;
  // The config refuses 444 for a codec without it; settings built in code get 4:2:0 there.
  const bool full = settings_.chroma444 && hasFullChroma(settings_.codec);
  c->pix_fmt = full ? AV_PIX_FMT_YUV444P : AV_PIX_FMT_YUV420P;
  c->time_base = AVRational{1, 1000};  // milliseconds: the frames keep their own times
  c->framerate = av_d2q(settings_.fps, 1000);
  c->gop_size = std::max(1, static_cast<int>(settings_.fps));  // a key frame a second: seeking, and a damaged file heals
  c->max_b_frames = 0;
  c->thread_count = 1;
  c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  setCodecOptions(c, settings_);
  if (int r = avcodec_open2(c, codec, nullptr); r < 0) return fail(ErrorCode::Io, path_ + ": opening the encoder: " + avError(r));
  av_->frame->format = c->pix_fmt;
  av_->frame->width = width;
  av_->frame->height = height;
  if (int r = av_frame_get_buffer(av_->frame, 0); r < 0) return fail(ErrorCode::Io, path_ + ": " + avError(r));
  return {};
}

Status StreamEncoder::openContainer() {
  const bool mp4 = settings_.codec == VideoCodec::H264;
  if (int r = avformat_alloc_output_context2(&av_->format, nullptr, mp4 ? "mp4" : "webm", path_.c_str()); r < 0)
    return fail(ErrorCode::Io, path_ + ": " + avError(r));
  av_->stream = avformat_new_stream(av_->format, nullptr);
  if (av_->stream == nullptr) return fail(ErrorCode::Io, path_ + ": cannot add the video stream");
  av_->stream->time_base = av_->codec->time_base;
  if (int r = avcodec_parameters_from_context(av_->stream->codecpar, av_->codec); r < 0)
    return fail(ErrorCode::Io, path_ + ": " + avError(r));
  auto file = files::NewFile::create(path_);
  if (!file) return std::unexpected(file.error());
  av_->file.emplace(std::move(*file));
  if (int r = avio_open(&av_->format->pb, av_->file->openPath().c_str(), AVIO_FLAG_WRITE); r < 0)
    return fail(ErrorCode::Io, path_ + ": cannot open for writing: " + avError(r));
  // Every packet's bytes go to the file as the muxer lets go of them (not 32 KiB later).
  av_->format->flags |= AVFMT_FLAG_FLUSH_PACKETS;
  av_->format->flush_packets = 1;
  AVDictionary* options = nullptr;
  const auto clusterMs = static_cast<long long>(settings_.clusterS * 1000);
  if (mp4) {
    av_dict_set(&options, "movflags", "frag_keyframe+empty_moov+default_base_moof", 0);
    av_dict_set_int(&options, "frag_duration", clusterMs * 1000, 0);  // microseconds
  } else {
    av_dict_set_int(&options, "cluster_time_limit", clusterMs, 0);
    av_dict_set_int(&options, "cluster_size_limit", 4 << 20, 0);
  }
  const int r = avformat_write_header(av_->format, &options);
  av_dict_free(&options);
  if (r < 0) return fail(ErrorCode::Io, path_ + ": writing the header: " + avError(r));
  av_->headerWritten = true;
  avio_flush(av_->format->pb);
  return {};
}

Status StreamEncoder::convert(const ImageView& image) {
  const AVPixelFormat from = avFormatOf(image.format);
  if (from == AV_PIX_FMT_NONE || image.empty()) return fail(ErrorCode::InvalidArgument, path_ + ": no image to encode");
  if (av_->sws == nullptr || av_->swsW != image.width || av_->swsH != image.height || av_->swsFrom != from) {
    sws_freeContext(av_->sws);
    av_->sws = sws_getContext(image.width, image.height, from, av_->codec->width, av_->codec->height, av_->codec->pix_fmt,
                              SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
    if (av_->sws == nullptr) return fail(ErrorCode::Unsupported, path_ + ": no conversion from the frame's pixels");
    av_->swsW = image.width, av_->swsH = image.height, av_->swsFrom = from;
  }
  if (int r = av_frame_make_writable(av_->frame); r < 0) return fail(ErrorCode::Io, path_ + ": " + avError(r));
  const std::uint8_t* src[1] = {image.data};
  const int srcStride[1] = {static_cast<int>(image.stride)};
  sws_scale(av_->sws, src, srcStride, 0, image.height, av_->frame->data, av_->frame->linesize);
  return {};
}

Status StreamEncoder::encode(const ImageView& image, TimestampNs timestampNs) {
  if (closed_) return fail(ErrorCode::InvalidState, path_ + ": closed");
  if (auto s = convert(image); !s) return s;
  if (firstNs_ < 0) firstNs_ = timestampNs;
  std::int64_t pts = (timestampNs - firstNs_) / 1'000'000;
  if (pts <= lastPtsMs_) pts = lastPtsMs_ + 1;
  lastPtsMs_ = pts;
  av_->frame->pts = pts;
  if (int r = avcodec_send_frame(av_->codec, av_->frame); r < 0) return fail(ErrorCode::Io, path_ + ": encoding: " + avError(r));
  return drain();
}

Status StreamEncoder::drain() {
  for (;;) {
    const int r = avcodec_receive_packet(av_->codec, av_->packet);
    if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return {};
    if (r < 0) return fail(ErrorCode::Io, path_ + ": encoding: " + avError(r));
    av_packet_rescale_ts(av_->packet, av_->codec->time_base, av_->stream->time_base);
    av_->packet->stream_index = av_->stream->index;
    const int w = av_write_frame(av_->format, av_->packet);
    av_packet_unref(av_->packet);
    if (w < 0) return fail(ErrorCode::Io, path_ + ": writing: " + avError(w));
    ++stats_.frames;  // one packet a frame: no frames are held back (lag 0, no B-frames)
  }
}

Result<EncodedStats> StreamEncoder::close() {
  if (closed_) return stats_;
  closed_ = true;
  Status status;
  if (int r = avcodec_send_frame(av_->codec, nullptr); r >= 0) status = drain();
  if (av_->headerWritten) {
    if (int r = av_write_trailer(av_->format); r < 0 && status) status = fail(ErrorCode::Io, path_ + ": " + avError(r));
  }
  if (av_->format != nullptr && av_->format->pb != nullptr) avio_closep(&av_->format->pb);
  std::error_code ec;
  stats_.bytes = std::filesystem::file_size(path_, ec);
  if (!status) return std::unexpected(status.error());
  return stats_;
}

}  // namespace imp::media
