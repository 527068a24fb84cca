#include "sim_devices/procedural_textures.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

namespace imp::sim {
namespace {

cv::Scalar bgrOf(const Rgb& c, double gain = 1.0) {
  return cv::Scalar(std::min(255.0, c[2] * gain), std::min(255.0, c[1] * gain), std::min(255.0, c[0] * gain));
}

// Smooth noise in [-1, 1]: random values on a coarse grid, upsampled bicubically.
cv::Mat smoothNoise(cv::Size size, int cellPx, cv::RNG& rng) {
  cv::Mat coarse(std::max(2, size.height / cellPx + 2), std::max(2, size.width / cellPx + 2), CV_32F);
  rng.fill(coarse, cv::RNG::UNIFORM, -1.0, 1.0);
  cv::Mat fine;
  cv::resize(coarse, fine, size, 0, 0, cv::INTER_CUBIC);
  return fine;
}

cv::Scalar randomColour(cv::RNG& rng, int lo = 30, int hi = 230) {
  return cv::Scalar(rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi));
}

// One picture: a gradient ground with discs, bars and a horizon, in a dark frame.
void drawPicture(cv::Mat& wall, const cv::Rect& r, cv::RNG& rng) {
  const int frame = std::max(3, r.width / 14);
  cv::rectangle(wall, r, cv::Scalar(40, 45, 55), cv::FILLED);
  const cv::Rect inner(r.x + frame, r.y + frame, r.width - 2 * frame, r.height - 2 * frame);
  cv::Mat art = wall(inner);
  const cv::Scalar top = randomColour(rng), bottom = randomColour(rng);
  for (int y = 0; y < art.rows; ++y) art.row(y).setTo(top + (bottom - top) * (static_cast<double>(y) / art.rows));
  const int horizon = rng.uniform(art.rows / 3, 2 * art.rows / 3);
  cv::rectangle(art, cv::Rect(0, horizon, art.cols, art.rows - horizon), randomColour(rng, 20, 140), cv::FILLED);
  for (int i = 0; i < 5; ++i)
    cv::circle(art, {rng.uniform(0, art.cols), rng.uniform(0, art.rows)}, rng.uniform(art.cols / 20 + 2, art.cols / 5 + 3),
               randomColour(rng), cv::FILLED, cv::LINE_AA);
  for (int i = 0; i < 3; ++i) {
    const int x = rng.uniform(0, art.cols), w = rng.uniform(3, art.cols / 8 + 4);
    cv::rectangle(art, cv::Rect(x, rng.uniform(0, horizon), w, art.rows), randomColour(rng), cv::FILLED);
  }
}

}  // namespace

cv::Mat woodTexture(cv::Size size, const Rgb& base, double grain, std::uint64_t seed) {
  cv::RNG rng(seed);
  const cv::Mat warp = smoothNoise(size, 48, rng);
  const cv::Mat tone = smoothNoise(size, 160, rng);
  const int plank = std::max(8, size.height / 6);
  cv::Mat out(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y) {
    const double plankTone = 0.06 * std::sin(1.7 * (y / plank) + 0.5);  // each plank its own shade
    for (int x = 0; x < size.width; ++x) {
      const double ring = std::sin(0.35 * (y % plank) + 9.0 * warp.at<float>(y, x) + 0.004 * x);
      const double g = 1.0 + grain * (0.12 * ring + 0.08 * tone.at<float>(y, x)) + plankTone;
      const double seam = (y % plank) < 2 ? 0.55 : 1.0;
      cv::Vec3b& p = out.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<std::uint8_t>(base[2 - c] * g * seam);
    }
  }
  for (int i = 0; i < 6; ++i) {  // knots
    const cv::Point centre(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const int r = rng.uniform(4, std::max(6, size.height / 40));
    cv::ellipse(out, centre, {3 * r, r}, 0, 0, 360, bgrOf(base, 0.55), cv::FILLED, cv::LINE_AA);
    cv::ellipse(out, centre, {5 * r, 2 * r}, 0, 0, 360, bgrOf(base, 0.75), 2, cv::LINE_AA);
  }
  return out;
}

cv::Mat wallTexture(cv::Size size, const Rgb& base, int pictures, std::uint64_t seed) {
  cv::RNG rng(seed ^ 0x9e3779b97f4a7c15ULL);
  const cv::Mat plaster = smoothNoise(size, 24, rng);
  cv::Mat out(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double g = 1.0 + 0.04 * plaster.at<float>(y, x);
      cv::Vec3b& p = out.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<std::uint8_t>(base[2 - c] * g);
    }
  if (pictures <= 0) return out;
  const int slot = size.width / pictures;
  for (int i = 0; i < pictures; ++i) {  // one picture per slot, hung at eye height and above
    const int w = rng.uniform(slot * 5 / 10, slot * 8 / 10);
    const int h = rng.uniform(size.height / 4, size.height * 2 / 5);
    const int x = i * slot + rng.uniform(0, slot - w);
    const int y = rng.uniform(size.height / 10, size.height / 2 - h / 3);
    drawPicture(out, cv::Rect(x, y, w, h) & cv::Rect(0, 0, size.width, size.height), rng);
  }
  return out;
}

cv::Mat labelTexture(cv::Size size, const Rgb& base, std::uint64_t seed) {
  cv::RNG rng(seed ^ 0x51ed2701ULL);
  cv::Mat out(size, CV_8UC3, bgrOf(base));
  const cv::Rect label(size.width / 6, size.height / 4, size.width * 2 / 3, size.height / 2);
  cv::rectangle(out, label, cv::Scalar(235, 235, 232), cv::FILLED);
  const double scale = label.height / 60.0;
  cv::putText(out, "IMP-" + std::to_string(rng.uniform(10, 99)), {label.x + label.width / 12, label.y + label.height / 2},
              cv::FONT_HERSHEY_DUPLEX, scale, cv::Scalar(30, 30, 30), std::max(1, label.height / 30), cv::LINE_AA);
  for (int x = label.x + label.width / 12; x < label.x + label.width * 11 / 12; x += 2 + rng.uniform(0, 4))
    cv::line(out, {x, label.y + label.height * 2 / 3}, {x, label.y + label.height * 9 / 10}, cv::Scalar(20, 20, 20),
             rng.uniform(1, 3));
  return out;
}

cv::Mat spineTexture(cv::Size size, const Rgb& base, std::uint64_t seed) {
  cv::RNG rng(seed ^ 0xb00cULL);
  cv::Mat out(size, CV_8UC3, bgrOf(base));
  const cv::Scalar band = bgrOf(base, rng.uniform(0, 2) == 0 ? 0.5 : 1.6);
  const int bandH = std::max(2, size.height / 14);
  for (int y : {size.height / 10, size.height * 8 / 10}) cv::rectangle(out, cv::Rect(0, y, size.width, bandH), band, cv::FILLED);
  // The title runs up the spine: write it on the transposed image and turn it back.
  cv::Mat sideways(size.width, size.height, CV_8UC3);
  cv::rotate(out, sideways, cv::ROTATE_90_COUNTERCLOCKWISE);
  static const char* kWords[] = {"Optics", "Haptics", "Vision", "Design", "Usability", "Geometry", "Kinematics"};
  const double scale = size.width / 40.0;
  cv::putText(sideways, kWords[rng.uniform(0, 7)], {sideways.cols / 5, sideways.rows * 2 / 3}, cv::FONT_HERSHEY_SIMPLEX,
              scale, band, std::max(1, size.width / 20), cv::LINE_AA);
  cv::rotate(sideways, out, cv::ROTATE_90_CLOCKWISE);
  return out;
}

}  // namespace imp::sim
