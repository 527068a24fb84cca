#include "runtime/calibration/color_calibration.hpp"

#include <algorithm>
#include <cmath>

#include "runtime/core/sample_series.hpp"

namespace imp::calibration {
namespace {

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

// Median and robust sigma (1.4826 MAD): a rectangle drawn around the glove also
// holds some background, which a mean and variance would follow.
std::pair<double, double> robust(const std::vector<double>& v) {
  const double m = median(v);
  std::vector<double> dev(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) dev[i] = std::abs(v[i] - m);
  return {m, 1.4826 * median(dev)};
}

// The reference formula, not a table: the table equals it and would cost a build per step.
double rate(const std::vector<std::uint8_t>& rgb, const vision::KeyColorParams& p) {
  if (rgb.empty()) return 0;
  std::size_t hits = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) hits += vision::isKeyReference(rgb[i], rgb[i + 1], rgb[i + 2], p);
  return static_cast<double>(hits) / static_cast<double>(rgb.size() / 3);
}

}  // namespace

Status ColorSample::add(const ImageView& image, const ImageView& mask) {
  if (image.empty() || (image.format != PixelFormat::Bgr8 && image.format != PixelFormat::Rgb8))
    return fail(ErrorCode::InvalidArgument, "colour calibration needs a Bgr8 or Rgb8 image");
  if (mask.format != PixelFormat::Gray8 || mask.width != image.width || mask.height != image.height)
    return fail(ErrorCode::InvalidArgument, "colour calibration: the mask must be Gray8 of the image's size");
  const bool bgr = image.format == PixelFormat::Bgr8;
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* p = image.row(y);
    const std::uint8_t* m = mask.row(y);
    for (int x = 0; x < image.width; ++x, p += 3) {
      if (m[x] != 0 && m[x] < 128) continue;
      auto& out = m[x] >= 128 ? glove : background;
      out.insert(out.end(), {bgr ? p[2] : p[0], p[1], bgr ? p[0] : p[2]});
    }
  }
  return {};
}

Result<ColorCalibrationResult> calibrateColor(const ColorSample& sample, const ColorCalibrationOptions& options) {
  const std::size_t n = sample.glove.size() / 3;
  if (n < 50) return fail(ErrorCode::InvalidArgument, "colour calibration: fewer than 50 glove pixels in the sample");
  if (!(options.threshold > 0 && options.threshold < 1))
    return fail(ErrorCode::InvalidArgument, "colour calibration: the threshold must be in (0, 1)");
  std::vector<vision::Hsi> hsi(n);
  double cx = 0, cy = 0;  // the hue's circular mean, to unwrap hues around it
  for (std::size_t i = 0; i < n; ++i) {
    hsi[i] = vision::rgbToHsi(sample.glove[3 * i], sample.glove[3 * i + 1], sample.glove[3 * i + 2]);
    cx += std::cos(2 * M_PI * hsi[i].h);
    cy += std::sin(2 * M_PI * hsi[i].h);
  }
  const double around = std::atan2(cy, cx) / (2 * M_PI);
  std::vector<double> h(n), s(n), in(n);
  for (std::size_t i = 0; i < n; ++i) {
    double d = hsi[i].h - around;
    d -= std::round(d);  // into [-0.5, 0.5]: the wrap at red is not a jump
    h[i] = around + d;
    s[i] = hsi[i].s;
    in[i] = hsi[i].i;
  }
  auto [hm, hs] = robust(h);
  auto [sm, ss] = robust(s);
  auto [im, is] = robust(in);
  // Floors: a clean (or simulated) glove has almost no spread, and a zero weight
  // would make the key a single colour.
  hs = std::max(hs, 0.01);
  ss = std::max(ss, 0.02);
  is = std::max(is, 0.02);
  ColorCalibrationResult result;
  vision::KeyColorParams& p = result.params;
  p.hue = hm - std::floor(hm);
  p.saturation = std::clamp(sm, 0.0, 1.0);
  p.intensity = std::clamp(im, 0.0, 1.0);
  p.threshold = options.threshold;
  // One axis alone `sigmas` away scores exactly t: k = (sigmas * sigma)^2 / -ln t.
  const double scale = options.sigmas * options.sigmas / -std::log(options.threshold);
  p.kh = scale * hs * hs;
  p.ks = scale * ss * ss;
  p.ki = scale * is * is;
  result.glovePixels = n;
  result.backgroundPixels = sample.background.size() / 3;
  // The robust spread describes the glove's bulk; shading and its blended edges make
  // the tails. Widen towards the target hit rate while each step adds less than the
  // allowed false-positive rate: background pixels that are really glove (outside a
  // rectangle) are a fixed pool, real background only grows once the key is too wide.
  auto scaled = [&](double f) {
    vision::KeyColorParams q = p;
    q.kh *= f;
    q.ks *= f;
    q.ki *= f;
    return q;
  };
  result.hitRate = rate(sample.glove, p);
  result.falsePositiveRate = rate(sample.background, p);
  while (result.hitRate < options.targetHitRate && result.widenSteps < 10) {
    const vision::KeyColorParams wider = scaled(1.6);
    const double hit = rate(sample.glove, wider), fp = rate(sample.background, wider);
    if (fp - result.falsePositiveRate > options.maxFalsePositive) break;
    p = wider;
    result.hitRate = hit;
    result.falsePositiveRate = fp;
    ++result.widenSteps;
  }
  // Too much background taken for glove: narrow while the glove is still found.
  while (result.widenSteps == 0 && result.falsePositiveRate > options.maxFalsePositive && result.shrinkSteps < 8) {
    const vision::KeyColorParams narrower = scaled(0.6);
    const double hit = rate(sample.glove, narrower), fp = rate(sample.background, narrower);
    if (hit < options.targetHitRate) break;
    p = narrower;
    result.hitRate = hit;
    result.falsePositiveRate = fp;
    ++result.shrinkSteps;
  }
  return result;
}

ColorCalibrationResult evaluateColor(const ColorSample& sample, const vision::KeyColorParams& params) {
  ColorCalibrationResult result;
  result.params = params;
  result.glovePixels = sample.glove.size() / 3;
  result.backgroundPixels = sample.background.size() / 3;
  result.hitRate = rate(sample.glove, params);
  result.falsePositiveRate = rate(sample.background, params);
  return result;
}

}  // namespace imp::calibration
