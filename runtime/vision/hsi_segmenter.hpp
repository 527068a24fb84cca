#pragma once
// Key-colour segmentation in HSI (dissertation 3.3): a pixel belongs to the gloved
// hand when the single-Gaussian score exp(-dH - dS - dI) against the key colour is
// at least t. (The text's "<= t" is a slip: a pixel like the key colour scores ~1.)
//
// keyScore()/isKeyReference() are the direct float formula; the segmenter answers
// from a 2^24-bit RGB table (2 MiB) built from that same formula, so its mask is the
// reference mask bit for bit while a frame costs one table lookup per pixel.
#include <cstdint>
#include <vector>

#include "hal/image.hpp"
#include "hal/param_tree.hpp"

namespace imp::vision {

// Gonzalez & Woods RGB -> HSI, every component in [0, 1]: hue as a fraction of a
// turn (0 = red, 1/3 = green), 0 where the hue is undefined (grey).
struct Hsi {
  double h = 0, s = 0, i = 0;
};
Hsi rgbToHsi(std::uint8_t r, std::uint8_t g, std::uint8_t b);

struct KeyColorParams {
  double hue = 0.3686, saturation = 0.571, intensity = 0.34;  // the sim glove, RGB [40,170,70]
  double kh = 0.002, ks = 0.04, ki = 0.03;                      // variances: larger = more tolerant
  double threshold = 0.3;                                       // t: key where score >= t
  int closingPx = 0;  // morphological closing (hole filling, 4.2.4) kernel size; 0 = off

  // Reads `vision.segmentation` (key_hsi, weights, threshold, closing_px).
  static Result<KeyColorParams> parse(const ParamNode& node);
};

// Hue distance wraps: 0.95 and 0.05 are 0.1 apart.
double hueDistance(double a, double b);
double keyScore(const Hsi& hsi, const KeyColorParams& p);
bool isKeyReference(std::uint8_t r, std::uint8_t g, std::uint8_t b, const KeyColorParams& p);
// A whole mask through the formula, without building a table (no closing): for a
// live preview whose parameters change every frame, and the segmenter's reference.
Status segmentWithFormula(const ImageView& image, const ImageView& mask, const KeyColorParams& p);

// Bgr8/Rgb8 image -> Gray8 mask (255 = key) of the same size, written into the
// caller's buffer (pooled, one per eye): the segmenter holds only the table, so
// one instance serves both eyes and segment() may run on several threads.
class HsiSegmenter {
 public:
  explicit HsiSegmenter(const KeyColorParams& params);

  const KeyColorParams& params() const { return params_; }
  bool isKey(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    const std::uint32_t index = (std::uint32_t{r} << 16) | (std::uint32_t{g} << 8) | b;
    return (table_[index >> 6] >> (index & 63)) & 1u;
  }
  Status segment(const ImageView& image, const ImageView& mask) const;
  // The same through the reference formula per pixel: the baseline and the test oracle.
  Status segmentReference(const ImageView& image, const ImageView& mask) const;

 private:
  void close(const ImageView& mask) const;

  KeyColorParams params_;
  std::vector<std::uint64_t> table_;  // bit (r<<16 | g<<8 | b)
};

}  // namespace imp::vision
