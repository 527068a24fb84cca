#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "runtime/vision/fingertip_finder.hpp"
#include "runtime/vision/hsi_segmenter.hpp"

namespace imp::vision {
namespace {

// One table for the suite: building it evaluates the formula on the whole RGB cube.
const HsiSegmenter& defaultSegmenter() {
  static const HsiSegmenter segmenter{KeyColorParams{}};
  return segmenter;
}

TEST(HsiConversion, PrimariesAndGrey) {
  const Hsi red = rgbToHsi(255, 0, 0), green = rgbToHsi(0, 255, 0), blue = rgbToHsi(0, 0, 255);
  EXPECT_NEAR(red.h, 0.0, 1e-12);
  EXPECT_NEAR(green.h, 1.0 / 3, 1e-12);
  EXPECT_NEAR(blue.h, 2.0 / 3, 1e-12);
  EXPECT_NEAR(red.s, 1.0, 1e-12);
  EXPECT_NEAR(red.i, 1.0 / 3, 1e-12);
  const Hsi grey = rgbToHsi(128, 128, 128);
  EXPECT_EQ(grey.h, 0.0);
  EXPECT_EQ(grey.s, 0.0);
  EXPECT_NEAR(grey.i, 128 / 255.0, 1e-12);
  const Hsi black = rgbToHsi(0, 0, 0);
  EXPECT_EQ(black.i, 0.0);
  EXPECT_EQ(black.s, 0.0);
  // The sim glove: hue ~ 133 degrees.
  const Hsi glove = rgbToHsi(40, 170, 70);
  EXPECT_NEAR(glove.h * 360, 132.7, 0.1);
  EXPECT_NEAR(glove.s, 0.571, 0.001);
}

TEST(HsiSegmentation, KeyColourScoresOneAndIsKey) {
  const KeyColorParams p;
  EXPECT_GT(keyScore(rgbToHsi(40, 170, 70), p), 0.95);
  EXPECT_TRUE(isKeyReference(40, 170, 70, p));
  EXPECT_TRUE(isKeyReference(33, 139, 57, p));    // the shaded palm
  EXPECT_FALSE(isKeyReference(96, 84, 72, p));    // the desk
  EXPECT_FALSE(isKeyReference(225, 225, 228, p)); // the prototype's body
}

TEST(HsiSegmentation, TableEqualsReferenceOnRandomPixels) {
  const HsiSegmenter& seg = defaultSegmenter();
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  int keys = 0;
  for (int i = 0; i < 2'000'000; ++i) {
    const auto r = static_cast<std::uint8_t>(byte(rng)), g = static_cast<std::uint8_t>(byte(rng)),
               b = static_cast<std::uint8_t>(byte(rng));
    const bool ref = isKeyReference(r, g, b, seg.params());
    ASSERT_EQ(seg.isKey(r, g, b), ref) << int(r) << "," << int(g) << "," << int(b);
    keys += ref;
  }
  EXPECT_GT(keys, 100);  // the test would be vacuous otherwise
  // Pixels near the key colour, where the decision boundary lies.
  std::normal_distribution<double> near(0, 25);
  for (int i = 0; i < 500'000; ++i) {
    auto c = [&](int v) { return static_cast<std::uint8_t>(std::clamp(static_cast<int>(v + near(rng)), 0, 255)); };
    const std::uint8_t r = c(40), g = c(170), b = c(70);
    ASSERT_EQ(seg.isKey(r, g, b), isKeyReference(r, g, b, seg.params())) << int(r) << "," << int(g) << "," << int(b);
  }
}

// The strongest form of "bit for bit": every one of the 2^24 colours.
// The table against the dissertation's formula written out here, independently of
// rgbToHsi/keyScore (hue from atan2 rather than acos, the score's exponent summed in
// one line): on a grid over the RGB cube and around the key colour. Colours whose
// score lies within 1e-9 of the threshold are skipped - there the two roundings may
// honestly differ.
double independentScore(int r8, int g8, int b8, const KeyColorParams& p) {
  const double r = r8 / 255.0, g = g8 / 255.0, b = b8 / 255.0, sum = r + g + b;
  const double i = sum / 3, s = sum > 0 ? 1 - 3 * std::min({r, g, b}) / sum : 0;
  double h = 0;
  if (!(r == g && g == b)) h = std::atan2(std::sqrt(3.0) * (g - b), 2 * r - g - b) / (2 * M_PI);
  if (h < 0) h += 1;
  const double dh = std::min(std::abs(h - p.hue), 1 - std::abs(h - p.hue));
  return std::exp(-(dh * dh / p.kh + (s - p.saturation) * (s - p.saturation) / p.ks +
                    (i - p.intensity) * (i - p.intensity) / p.ki));
}

TEST(HsiSegmentation, TableAgreesWithTheFormulaWrittenOutIndependently) {
  const HsiSegmenter& seg = defaultSegmenter();
  const KeyColorParams& p = seg.params();
  int compared = 0, keys = 0;
  auto check = [&](int r, int g, int b) {
    const double score = independentScore(r, g, b, p);
    if (std::abs(score - p.threshold) < 1e-9) return;
    const bool expected = score >= p.threshold;
    ASSERT_EQ(seg.isKey(static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)),
              expected)
        << r << "," << g << "," << b << " scores " << score;
    ++compared;
    keys += expected;
  };
  for (int r = 0; r < 256; r += 5)
    for (int g = 0; g < 256; g += 5)
      for (int b = 0; b < 256; b += 5) check(r, g, b);
  for (int dr = -40; dr <= 40; dr += 2)
    for (int dg = -40; dg <= 40; dg += 2)
      for (int db = -40; db <= 40; db += 2) check(40 + dr, 170 + dg, 70 + db);
  EXPECT_GT(compared, 200000);  // of 52^3 grid + 41^3 near-key colours
  EXPECT_GT(keys, 1000);  // the boundary was crossed, not only far-off colours compared
  // One colour by hand: the glove [40, 170, 70] has i = 280/765 = 0.366, s = 1 - 3*40/280 = 0.571
  // and hue atan2(sqrt3 * (170 - 70), 2*40 - 170 - 70) = atan2(173.2, -160) = 132.7 degrees
  // = 0.3686 turns: the key colour itself, so it scores close to 1.
  EXPECT_GT(independentScore(40, 170, 70, p), 0.9);
}

TEST(HsiSegmentation, TableEqualsReferenceOnEveryColour) {
  const HsiSegmenter& seg = defaultSegmenter();
  std::size_t mismatches = 0;
  for (int r = 0; r < 256; ++r)
    for (int g = 0; g < 256; ++g)
      for (int b = 0; b < 256; ++b) {
        const auto r8 = static_cast<std::uint8_t>(r), g8 = static_cast<std::uint8_t>(g), b8 = static_cast<std::uint8_t>(b);
        mismatches += seg.isKey(r8, g8, b8) != isKeyReference(r8, g8, b8, seg.params());
      }
  EXPECT_EQ(mismatches, 0u);
}

TEST(HsiSegmentation, HueDistanceWrapsAround) {
  EXPECT_NEAR(hueDistance(0.95, 0.05), 0.1, 1e-12);
  EXPECT_NEAR(hueDistance(0.05, 0.95), 0.1, 1e-12);
  EXPECT_NEAR(hueDistance(0.2, 0.7), 0.5, 1e-12);
  // A red key colour (hue 0): reds just below and just above the wrap both match.
  KeyColorParams red;
  const Hsi pure = rgbToHsi(200, 30, 30);
  red.hue = pure.h;
  red.saturation = pure.s;
  red.intensity = pure.i;
  const Hsi above = rgbToHsi(200, 40, 30), below = rgbToHsi(200, 30, 40);
  EXPECT_LT(above.h, 0.1);
  EXPECT_GT(below.h, 0.9);
  EXPECT_TRUE(isKeyReference(200, 40, 30, red));
  EXPECT_TRUE(isKeyReference(200, 30, 40, red));
  const HsiSegmenter seg(red);
  EXPECT_TRUE(seg.isKey(200, 40, 30));
  EXPECT_TRUE(seg.isKey(200, 30, 40));
  EXPECT_FALSE(seg.isKey(30, 200, 30));
}

TEST(HsiSegmentation, ImageMaskEqualsReferenceBitForBitInBothChannelOrders) {
  const HsiSegmenter& seg = defaultSegmenter();
  const int w = 64, h = 48;
  std::vector<std::uint8_t> pixels(w * h * 3), a(w * h), b(w * h);
  std::mt19937 rng(3);
  std::normal_distribution<double> near(0, 30);
  for (auto& p : pixels) p = static_cast<std::uint8_t>(std::clamp(static_cast<int>(110 + near(rng)), 0, 255));
  for (int i = 0; i < w * h; i += 3) {  // a third of the pixels near the glove
    pixels[i * 3 + 0] = 70;
    pixels[i * 3 + 1] = static_cast<std::uint8_t>(150 + (i % 40));
    pixels[i * 3 + 2] = 40;
  }
  for (PixelFormat f : {PixelFormat::Bgr8, PixelFormat::Rgb8}) {
    const ImageView img{w, h, w * 3, f, pixels.data()};
    ASSERT_TRUE(seg.segment(img, {w, h, w, PixelFormat::Gray8, a.data()}));
    ASSERT_TRUE(seg.segmentReference(img, {w, h, w, PixelFormat::Gray8, b.data()}));
    EXPECT_EQ(a, b);
    EXPECT_GT(std::count(a.begin(), a.end(), 255), 0);
  }
  const ImageView gray{w, h, w, PixelFormat::Gray8, a.data()};
  EXPECT_FALSE(seg.segment(gray, {w, h, w, PixelFormat::Gray8, b.data()}));
  EXPECT_FALSE(seg.segment({w, h, w * 3, PixelFormat::Bgr8, pixels.data()}, {w - 1, h, w, PixelFormat::Gray8, b.data()}));
}

// The table loop takes eight pixels at a time: widths that are not a multiple of
// eight, rows with padding and an image that ends at its buffer's last byte (ASan
// would see a read past it) must still give the reference mask.
TEST(HsiSegmentation, OddWidthsAndPaddedRowsEqualTheReference) {
  const HsiSegmenter& seg = defaultSegmenter();
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int w : {1, 7, 8, 9, 61, 803}) {
    const int h = 5;
    for (std::size_t pad : {std::size_t{0}, std::size_t{5}}) {
      const std::size_t stride = static_cast<std::size_t>(w) * 3 + pad;
      std::vector<std::uint8_t> pixels(stride * (h - 1) + static_cast<std::size_t>(w) * 3);
      for (std::size_t i = 0; i < pixels.size(); ++i)
        pixels[i] = i % 4 == 0 ? static_cast<std::uint8_t>(byte(rng)) : static_cast<std::uint8_t>(i % 3 == 1 ? 165 : 55);
      std::vector<std::uint8_t> a(static_cast<std::size_t>(w) * h), b(a.size());
      for (PixelFormat f : {PixelFormat::Bgr8, PixelFormat::Rgb8}) {
        const ImageView img{w, h, stride, f, pixels.data()};
        ASSERT_TRUE(seg.segment(img, {w, h, static_cast<std::size_t>(w), PixelFormat::Gray8, a.data()}));
        ASSERT_TRUE(seg.segmentReference(img, {w, h, static_cast<std::size_t>(w), PixelFormat::Gray8, b.data()}));
        ASSERT_EQ(a, b) << "width " << w << " pad " << pad << " " << toString(f);
      }
    }
  }
}

// ---- fingertip --------------------------------------------------------------

// The seed's rule alone: the centre of the first run (no refinement along the finger).
FingertipParams seedRule(int windowPx = 200) { return FingertipParams{6, windowPx, Eigen::Vector2d(0, -1)}; }

struct Mask {
  int w = 800, h = 600;
  std::vector<std::uint8_t> px = std::vector<std::uint8_t>(800 * 600, 0);
  ImageView view() { return {w, h, static_cast<std::size_t>(w), PixelFormat::Gray8, px.data()}; }
  // A finger: a vertical bar `width` wide whose top row is `top`, centred on x.
  void finger(int x, int top, int width = 16, int length = 120) {
    for (int y = top; y < std::min(h, top + length); ++y)
      for (int dx = -width / 2; dx < width - width / 2; ++dx) px[y * w + x + dx] = 255;
  }
  void clear() { std::fill(px.begin(), px.end(), 0); }
};

TEST(Fingertip, FirstRunOfKFromTheTopLeft) {
  Mask m;
  m.finger(400, 300);
  // A speck of noise above: shorter than k, ignored.
  for (int x = 100; x < 103; ++x) m.px[100 * m.w + x] = 255;
  FingertipFinder finder(seedRule());
  const Fingertip tip = finder.process(m.view());
  ASSERT_TRUE(tip.found);
  EXPECT_FALSE(tip.fromWindow);  // no previous tip: the whole frame
  EXPECT_DOUBLE_EQ(tip.px.y(), 300);
  EXPECT_DOUBLE_EQ(tip.px.x(), 399.5);  // centre of columns 392..407
}

TEST(Fingertip, WindowHitThenWindowMissFallsBackToFullFrameThenLost) {
  Mask m;
  FingertipFinder finder(seedRule());
  m.finger(400, 300);
  ASSERT_TRUE(finder.process(m.view()).found);
  // Small motion: found inside the window around the previous tip.
  m.clear();
  m.finger(430, 320);
  Fingertip tip = finder.process(m.view());
  ASSERT_TRUE(tip.found);
  EXPECT_TRUE(tip.fromWindow);
  EXPECT_DOUBLE_EQ(tip.px.x(), 429.5);
  EXPECT_DOUBLE_EQ(tip.px.y(), 320);
  // A jump far away: the window is empty, the full frame finds it.
  m.clear();
  m.finger(150, 450);
  tip = finder.process(m.view());
  ASSERT_TRUE(tip.found);
  EXPECT_FALSE(tip.fromWindow);
  EXPECT_DOUBLE_EQ(tip.px.x(), 149.5);
  EXPECT_DOUBLE_EQ(tip.px.y(), 450);
  // The finger moved up past the window's top: the run on the window's top row is
  // not the tip, so the full frame is searched.
  m.clear();
  m.finger(150, 300, 16, 300);
  tip = finder.process(m.view());
  ASSERT_TRUE(tip.found);
  EXPECT_FALSE(tip.fromWindow);
  EXPECT_DOUBLE_EQ(tip.px.y(), 300);
  // No finger: lost, and the next search is the full frame.
  m.clear();
  EXPECT_FALSE(finder.process(m.view()).found);
  m.finger(600, 100);
  tip = finder.process(m.view());
  ASSERT_TRUE(tip.found);
  EXPECT_FALSE(tip.fromWindow);
}

TEST(Fingertip, WindowAndFullFrameAgreeWhenTheTipIsInside) {
  Mask m;
  FingertipFinder windowed(seedRule()), full(seedRule(0));
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> step(-20, 20);
  int x = 400, y = 300;
  for (int i = 0; i < 50; ++i) {
    m.clear();
    x = std::clamp(x + step(rng), 50, 750);
    y = std::clamp(y + step(rng), 50, 450);
    m.finger(x, y);
    const Fingertip a = windowed.process(m.view()), b = full.process(m.view());
    ASSERT_TRUE(a.found && b.found);
    EXPECT_EQ(a.px, b.px);
    EXPECT_EQ(a.fromWindow, i > 0);
  }
}

// A finger pointing up and to the left, as in the scripted presses: the first run is
// on its upper edge, well behind the tip; following the blob to its left-up extreme
// lands on the tip.
TEST(Fingertip, RefinementFollowsALeaningFingerToItsTip) {
  Mask m;
  const Eigen::Vector2d tip(300, 280), knuckle(420, 330);  // about 23 degrees above horizontal
  const double radius = 8;
  const Eigen::Vector2d axisEnd = tip + (knuckle - tip).normalized() * radius;  // capsule: tip on its surface
  for (int y = 0; y < m.h; ++y)
    for (int x = 0; x < m.w; ++x) {
      const Eigen::Vector2d p(x, y), ab = knuckle - axisEnd;
      const double s = std::clamp((p - axisEnd).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((p - (axisEnd + s * ab)).norm() <= radius) m.px[y * m.w + x] = 255;
    }
  FingertipFinder seed(seedRule()), refined(FingertipParams{6, 200, (tip - knuckle).normalized(), 0});
  const Fingertip a = seed.process(m.view()), b = refined.process(m.view());
  ASSERT_TRUE(a.found && b.found);
  EXPECT_GT((a.px - tip).norm(), 5.0);
  EXPECT_LT((b.px - tip).norm(), 1.5) << b.px.transpose();
  // A direction a little off the finger's costs a little: the cap is round.
  FingertipFinder diagonal(FingertipParams{6, 200, Eigen::Vector2d(-1, -1).normalized(), 0});
  EXPECT_LT((diagonal.process(m.view()).px - tip).norm(), 6.0);
  // Also from the window, on the next frame.
  const Fingertip c = refined.process(m.view());
  EXPECT_TRUE(c.fromWindow);
  EXPECT_EQ(c.px, b.px);
}

// The knuckles can stand higher in the image than the finger near its tip: the first
// run of k then lies on them, and the finger joins them only further down. The tip
// is still found, by following the blob up again from where it reaches furthest.
TEST(Fingertip, TipBelowAHigherKnuckleIsFollowedUpFromTheFurthestRow) {
  Mask m;
  const Eigen::Vector2d tip(300, 310), knuckle(450, 330), palm(450, 330);
  const double radius = 8, palmRadius = 30;
  const Eigen::Vector2d axisEnd = tip + (knuckle - tip).normalized() * radius;
  for (int y = 0; y < m.h; ++y)
    for (int x = 0; x < m.w; ++x) {
      const Eigen::Vector2d p(x, y), ab = knuckle - axisEnd;
      const double s = std::clamp((p - axisEnd).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((p - (axisEnd + s * ab)).norm() <= radius || (p - palm).norm() <= palmRadius) m.px[y * m.w + x] = 255;
    }
  const RunHit first = findFirstRun(m.view(), 6, 0, 0, 800, 600);
  ASSERT_TRUE(first.found);
  EXPECT_GT(first.x, 400);  // on the knuckles, not the finger
  FingertipFinder finder(FingertipParams{6, 200, (tip - knuckle).normalized(), 0});
  const Fingertip found = finder.process(m.view());
  ASSERT_TRUE(found.found);
  EXPECT_LT((found.px - tip).norm(), 1.5) << found.px.transpose();
}

// k from the fingertip's width: it follows the distance, and run_px stands in
// without a distance or without a width.
ParamNode tipNode(std::initializer_list<std::pair<const char*, const char*>> keys) {
  ParamNode node = ParamNode::map("tip.yaml", 1, "fingertip");
  int line = 1;
  for (auto [k, v] : keys) node.add(k, ParamNode::scalar(v, "tip.yaml", ++line, std::string("fingertip.") + k));
  return node;
}

TEST(Fingertip, RunLengthFollowsThePrototypeDistance) {
  auto p = FingertipParams::parse(tipNode({{"width_m", "0.016"}, {"run_fraction", "0.4"}, {"run_px", "9"}}));
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->runPxAt(560, 0.6), 6);   // 0.4 * 0.016 m * 560 px / 0.6 m = 5.97
  EXPECT_EQ(p->runPxAt(560, 0.3), 12);  // twice as near, twice as wide
  EXPECT_EQ(p->runPxAt(560, 5.0), 2);   // never below 2: one pixel of noise is no finger
  EXPECT_EQ(p->runPxAt(560, 0), 9);     // no distance: run_px
  FingertipParams fixed;
  fixed.runPx = 7;
  EXPECT_EQ(fixed.runPxAt(560, 0.3), 7);  // no width: run_px
  for (auto [key, value] : {std::pair{"width_m", "-0.01"}, std::pair{"run_fraction", "0"}, std::pair{"run_fraction", "1.5"}}) {
    auto r = FingertipParams::parse(tipNode({{key, value}}));
    ASSERT_FALSE(r) << key << ": " << value;
    EXPECT_NE(r.error().message.find(std::string("fingertip.") + key), std::string::npos) << r.error().message;
  }
}

TEST(Fingertip, RunsAtTheImageBorderAndBadMasks) {
  Mask m;
  for (int x = 794; x < 800; ++x) m.px[599 * m.w + x] = 255;  // bottom-right corner, exactly k
  const RunHit hit = findFirstRun(m.view(), 6, 0, 0, 800, 600);
  ASSERT_TRUE(hit.found);
  EXPECT_EQ(hit.x, 794);
  EXPECT_EQ(hit.y, 599);
  EXPECT_FALSE(findFirstRun(m.view(), 7, 0, 0, 800, 600).found);
  EXPECT_FALSE(findFirstRun(m.view(), 6, -50, -50, 10, 10).found);  // clipped to the image
  FingertipFinder finder(seedRule());
  EXPECT_FALSE(finder.process(ImageView{}).found);
}

}  // namespace
}  // namespace imp::vision
