#include "runtime/media/video_reader.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <memory>

#include "runtime/media/stream_encoder.hpp"

namespace imp::media {
namespace {

struct Reader {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  int stream = -1;
  ~Reader() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    avformat_close_input(&format);
  }
};

Status openReader(Reader& r, const std::string& path, DecodedVideo& out) {
  if (int e = avformat_open_input(&r.format, path.c_str(), nullptr, nullptr); e < 0)
    return fail(ErrorCode::Io, path + ": cannot open: " + avError(e));
  if (int e = avformat_find_stream_info(r.format, nullptr); e < 0)
    return fail(ErrorCode::Io, path + ": no stream info: " + avError(e));
  r.stream = av_find_best_stream(r.format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (r.stream < 0) return fail(ErrorCode::InvalidArgument, path + ": no video stream");
  const AVCodecParameters* par = r.format->streams[r.stream]->codecpar;
  const AVCodec* decoder = avcodec_find_decoder(par->codec_id);
  if (decoder == nullptr) return fail(ErrorCode::Unsupported, path + ": no decoder for its codec");
  r.codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(r.codec, par);
  r.codec->thread_count = 1;
  if (int e = avcodec_open2(r.codec, decoder, nullptr); e < 0)
    return fail(ErrorCode::Io, path + ": opening the decoder: " + avError(e));
  r.frame = av_frame_alloc();
  r.packet = av_packet_alloc();
  out.codec = decoder->name;
  out.container = r.format->iformat->name;
  out.width = par->width;
  out.height = par->height;
  return {};
}

// Chroma brought back to full size by interpolation, as a browser's video renderer does, not
// by repeating each sample (SWS_POINT): what the decoded frame is compared with is the picture
// people see, and point sampling alone cost 4:2:0 video some dB of PSNR against the source.
constexpr int kToBgrFlags = SWS_BILINEAR | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT;

void takeFrame(Reader& r, DecodedVideo& out, bool keep) {
  const AVRational tb = r.format->streams[r.stream]->time_base;
  const std::int64_t pts = r.frame->best_effort_timestamp;
  out.timesS.push_back(pts == AV_NOPTS_VALUE ? 0.0 : static_cast<double>(pts) * av_q2d(tb));
  if (!keep) return;
  cv::Mat bgr(r.frame->height, r.frame->width, CV_8UC3);
  r.sws = sws_getCachedContext(r.sws, r.frame->width, r.frame->height, static_cast<AVPixelFormat>(r.frame->format),
                               bgr.cols, bgr.rows, AV_PIX_FMT_BGR24, kToBgrFlags, nullptr, nullptr, nullptr);
  std::uint8_t* dst[1] = {bgr.data};
  const int dstStride[1] = {static_cast<int>(bgr.step)};
  sws_scale(r.sws, r.frame->data, r.frame->linesize, 0, r.frame->height, dst, dstStride);
  out.frames.push_back(bgr);
}

void receiveAll(Reader& r, DecodedVideo& out, bool keep) {
  while (avcodec_receive_frame(r.codec, r.frame) == 0) {
    takeFrame(r, out, keep);
    av_frame_unref(r.frame);
  }
}

}  // namespace

Result<DecodedVideo> decodeVideo(const std::string& path, bool keepFrames) {
  DecodedVideo out;
  Reader r;
  if (auto s = openReader(r, path, out); !s) return std::unexpected(s.error());
  for (;;) {
    const int e = av_read_frame(r.format, r.packet);
    if (e < 0) {
      out.truncated = e != AVERROR_EOF;
      break;
    }
    if (r.packet->stream_index == r.stream && avcodec_send_packet(r.codec, r.packet) >= 0) receiveAll(r, out, keepFrames);
    av_packet_unref(r.packet);
  }
  avcodec_send_packet(r.codec, nullptr);
  receiveAll(r, out, keepFrames);
  return out;
}

}  // namespace imp::media
