#include "runtime/vision/hsi_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace imp::vision {

Hsi rgbToHsi(std::uint8_t r8, std::uint8_t g8, std::uint8_t b8) {
  const double r = r8 / 255.0, g = g8 / 255.0, b = b8 / 255.0;
  const double sum = r + g + b;
  Hsi out;
  out.i = sum / 3.0;
  if (sum <= 0) return out;  // black: no saturation, no hue
  out.s = 1.0 - 3.0 * std::min({r, g, b}) / sum;
  const double num = 0.5 * ((r - g) + (r - b));
  const double den = std::sqrt((r - g) * (r - g) + (r - b) * (g - b));
  if (den <= 0) return out;  // grey: hue undefined, taken as 0
  const double theta = std::acos(std::clamp(num / den, -1.0, 1.0)) / (2.0 * M_PI);
  out.h = b <= g ? theta : 1.0 - theta;
  if (out.h >= 1.0) out.h -= 1.0;
  return out;
}

double hueDistance(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 1.0 - d);
}

double keyScore(const Hsi& hsi, const KeyColorParams& p) {
  const double dh = hueDistance(hsi.h, p.hue);
  const double dH = dh * dh / p.kh;
  const double dS = (hsi.s - p.saturation) * (hsi.s - p.saturation) / p.ks;
  const double dI = (hsi.i - p.intensity) * (hsi.i - p.intensity) / p.ki;
  return std::exp(-(dH + dS + dI));
}

bool isKeyReference(std::uint8_t r, std::uint8_t g, std::uint8_t b, const KeyColorParams& p) {
  return keyScore(rgbToHsi(r, g, b), p) >= p.threshold;
}

Result<KeyColorParams> KeyColorParams::parse(const ParamNode& node) {
  if (auto s = node.checkKeys({"key_hsi", "weights", "threshold", "closing_px"}); !s) return std::unexpected(s.error());
  KeyColorParams p;
  auto keyNode = node.at("key_hsi");
  if (!keyNode) return std::unexpected(keyNode.error());
  auto key = (*keyNode)->asNumbers(3);
  if (!key) return std::unexpected(key.error());
  for (double v : *key)
    if (v < 0 || v > 1) return (*keyNode)->error("hue (turns), saturation and intensity must be in [0, 1]");
  auto weightsNode = node.at("weights");
  if (!weightsNode) return std::unexpected(weightsNode.error());
  auto weights = (*weightsNode)->asNumbers(3);
  if (!weights) return std::unexpected(weights.error());
  for (double v : *weights)
    if (!(v > 0)) return (*weightsNode)->error("kh, ks and ki must be > 0");
  auto t = node.get<double>("threshold");
  if (!t) return std::unexpected(t.error());
  if (!(*t > 0 && *t <= 1)) return node.at("threshold").value()->error("must be in (0, 1]");
  auto closing = node.getOr<int>("closing_px", 0);
  if (!closing) return std::unexpected(closing.error());
  if (*closing < 0 || *closing > 31) return node.at("closing_px").value()->error("must be in 0..31 (0 = off)");
  p.hue = (*key)[0];
  p.saturation = (*key)[1];
  p.intensity = (*key)[2];
  p.kh = (*weights)[0];
  p.ks = (*weights)[1];
  p.ki = (*weights)[2];
  p.threshold = *t;
  p.closingPx = *closing;
  return p;
}

HsiSegmenter::HsiSegmenter(const KeyColorParams& params) : params_(params), table_((1u << 24) / 64, 0) {
  // Each entry is the reference formula itself. Colours whose intensity (or
  // intensity + saturation) term alone already pushes the score below t/e skip the
  // hue's acos: the other terms are >= 0, so the score can only be lower and the
  // margin of e dwarfs any rounding. That keeps the build well under a second.
  const double bound = params_.threshold > 0 ? 1.0 - std::log(params_.threshold)
                                             : std::numeric_limits<double>::infinity();
  for (int r = 0; r < 256; ++r)
    for (int g = 0; g < 256; ++g)
      for (int b = 0; b < 256; ++b) {
        const double sum = r / 255.0 + g / 255.0 + b / 255.0;
        const double i = sum / 3.0;
        const double dI = (i - params_.intensity) * (i - params_.intensity) / params_.ki;
        if (dI > bound) continue;
        const auto r8 = static_cast<std::uint8_t>(r), g8 = static_cast<std::uint8_t>(g),
                   b8 = static_cast<std::uint8_t>(b);
        if (!isKeyReference(r8, g8, b8, params_)) continue;
        const std::uint32_t index = (std::uint32_t(r) << 16) | (std::uint32_t(g) << 8) | std::uint32_t(b);
        table_[index >> 6] |= std::uint64_t{1} << (index & 63);
      }
}

namespace {

Status checkImages(const ImageView& image, const ImageView& mask) {
  if (image.empty()) return fail(ErrorCode::InvalidArgument, "segmenter: empty image");
  if (image.format != PixelFormat::Bgr8 && image.format != PixelFormat::Rgb8)
    return fail(ErrorCode::Unsupported, std::string("segmenter: needs Bgr8 or Rgb8, got ") + toString(image.format));
  if (mask.format != PixelFormat::Gray8 || mask.width != image.width || mask.height != image.height || !mask.data)
    return fail(ErrorCode::InvalidArgument, "segmenter: the mask must be Gray8 of the image's size");
  return {};
}

}  // namespace

void HsiSegmenter::close(const ImageView& mask) const {
  if (params_.closingPx <= 0) return;
  // Off by default: OpenCV allocates its working rows here, which a hot path avoids.
  cv::Mat m(mask.height, mask.width, CV_8U, mask.data, mask.stride);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {params_.closingPx, params_.closingPx});
  cv::morphologyEx(m, m, cv::MORPH_CLOSE, kernel);
}

namespace {

// The reference loop: one decision per pixel through the float formula.
template <class IsKey>
void classify(const ImageView& image, const ImageView& mask, IsKey&& isKey) {
  const bool bgr = image.format == PixelFormat::Bgr8;
  const int ri = bgr ? 2 : 0, bi = bgr ? 0 : 2;
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* p = image.row(y);
    std::uint8_t* out = mask.row(y);
    for (int x = 0; x < image.width; ++x, p += 3)
      out[x] = static_cast<std::uint8_t>(-static_cast<int>(isKey(p[ri], p[1], p[bi])));
  }
}

std::uint64_t load64(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Bgr8 bytes b, g, r read little-endian are r<<16 | g<<8 | b, the table's index
// as it stands; Rgb8 reads the other way round and is swapped.
template <bool Bgr>
std::uint32_t tableIndex(std::uint64_t bits24) {
  const auto v = static_cast<std::uint32_t>(bits24 & 0xFFFFFF);
  if constexpr (Bgr) return v;
  return ((v & 0xFF) << 16) | (v & 0xFF00) | (v >> 16);
}

template <bool Bgr>
std::uint64_t lookup(const std::uint64_t* table, std::uint64_t bits24) {
  const std::uint32_t i = tableIndex<Bgr>(bits24);
  return (table[i >> 6] >> (i & 63)) & 1u;
}

// Eight pixels are three 64-bit loads and one 64-bit store: the byte-wise loop
// spent most of its time on the 24 loads and 8 stores. The eight bits land in the
// low bit of each byte lane, and * 0xFF turns each lane into 0 or 255 (no carries).
template <bool Bgr>
void classifyRow(const std::uint64_t* table, const std::uint8_t* p, std::uint8_t* out, int width) {
  int x = 0;
  for (; x + 8 <= width; x += 8, p += 24) {
    const std::uint64_t w0 = load64(p), w1 = load64(p + 8), w2 = load64(p + 16);
    const std::uint64_t lanes = lookup<Bgr>(table, w0) | lookup<Bgr>(table, w0 >> 24) << 8 |
                                lookup<Bgr>(table, (w0 >> 48) | (w1 << 16)) << 16 | lookup<Bgr>(table, w1 >> 8) << 24 |
                                lookup<Bgr>(table, w1 >> 32) << 32 | lookup<Bgr>(table, (w1 >> 56) | (w2 << 8)) << 40 |
                                lookup<Bgr>(table, w2 >> 16) << 48 | lookup<Bgr>(table, w2 >> 40) << 56;
    const std::uint64_t bytes = lanes * 0xFF;
    std::memcpy(out + x, &bytes, sizeof bytes);
  }
  for (; x < width; ++x, p += 3) {  // the row's last width % 8 pixels, without reading past them
    const std::uint64_t v = std::uint64_t{p[0]} | std::uint64_t{p[1]} << 8 | std::uint64_t{p[2]} << 16;
    out[x] = static_cast<std::uint8_t>(-static_cast<int>(lookup<Bgr>(table, v)));
  }
}

}  // namespace

Status HsiSegmenter::segment(const ImageView& image, const ImageView& mask) const {
  if (auto s = checkImages(image, mask); !s) return s;
  const bool bgr = image.format == PixelFormat::Bgr8;
  for (int y = 0; y < image.height; ++y) {
    if (bgr) classifyRow<true>(table_.data(), image.row(y), mask.row(y), image.width);
    else classifyRow<false>(table_.data(), image.row(y), mask.row(y), image.width);
  }
  close(mask);
  return {};
}

Status segmentWithFormula(const ImageView& image, const ImageView& mask, const KeyColorParams& p) {
  if (auto s = checkImages(image, mask); !s) return s;
  classify(image, mask, [&p](std::uint8_t r, std::uint8_t g, std::uint8_t b) { return isKeyReference(r, g, b, p); });
  return {};
}

Status HsiSegmenter::segmentReference(const ImageView& image, const ImageView& mask) const {
  if (auto s = segmentWithFormula(image, mask, params_); !s) return s;
  close(mask);
  return {};
}

}  // namespace imp::vision
