#pragma once
// The simulated room's surfaces, made up from a seed: wood for the desk, painted plaster
// with framed pictures for the back wall, a printed label for a box, book spines. They
// give image-based rendering something to get right or wrong (edges, text, texture at
// every depth) where a flat colour would hide every error. Same seed, same pixels.
#include <opencv2/core.hpp>

#include <cstdint>

#include "sim_devices/scenario_values.hpp"

namespace imp::sim {

// Planks along the texture's x with grain and a few knots.
cv::Mat woodTexture(cv::Size size, const Rgb& base, double grain, std::uint64_t seed);
// Plaster of colour `base` with `pictures` framed pictures hung side by side.
cv::Mat wallTexture(cv::Size size, const Rgb& base, int pictures, std::uint64_t seed);
// A coloured box face with a white label: a word and a barcode.
cv::Mat labelTexture(cv::Size size, const Rgb& base, std::uint64_t seed);
// A book's spine (the texture's y is up the spine): bands and a rotated title.
cv::Mat spineTexture(cv::Size size, const Rgb& base, std::uint64_t seed);

}  // namespace imp::sim
