#include "runtime/vision/fingertip_finder.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "runtime/vision/mask_rows.hpp"

namespace imp::vision {
namespace {
constexpr int kMaxRunPx = 200;
}  // namespace

Result<FingertipParams> FingertipParams::parse(const ParamNode& node) {
  if (auto s = node.checkKeys({"run_px", "width_m", "run_fraction", "window_px", "tip_direction", "tip_inset_px"}); !s) return std::unexpected(s.error());
  FingertipParams p;
  auto run = node.getOr<int>("run_px", p.runPx);
  if (!run) return std::unexpected(run.error());
  if (*run < 1 || *run > kMaxRunPx) return node.at("run_px").value()->error("must be in 1..200");
  auto window = node.getOr<int>("window_px", p.windowPx);
  if (!window) return std::unexpected(window.error());
  if (*window < 0) return node.at("window_px").value()->error("must be >= 0 (0 = full frame only)");
  if (*window > 0 && *window < 2 * *run) return node.at("window_px").value()->error("must be 0 or >= 2 * run_px");
  p.runPx = *run;
  p.windowPx = *window;
  if (const ParamNode* dir = node.find("tip_direction")) {
    auto d = dir->asNumbers(2);
    if (!d) return std::unexpected(d.error());
    const Eigen::Vector2d v((*d)[0], (*d)[1]);
    if (v.norm() < 1e-9 || v.y() > 0) return dir->error("expected a non-zero image direction pointing up (y <= 0)");
    p.tipDirection = v.normalized();
  }
  auto inset = node.getOr<double>("tip_inset_px", 0.0);
  if (!inset) return std::unexpected(inset.error());
  if (*inset < 0 || *inset > 50) return node.at("tip_inset_px").value()->error("must be in [0, 50]");
  p.tipInsetPx = *inset;
  auto width = node.getOr<double>("width_m", 0.0);
  if (!width) return std::unexpected(width.error());
  if (*width < 0 || *width > 0.05) return node.at("width_m").value()->error("must be in [0, 0.05] m (0 = use run_px)");
  p.widthM = *width;
  auto fraction = node.getOr<double>("run_fraction", p.runFraction);
  if (!fraction) return std::unexpected(fraction.error());
  if (!(*fraction > 0 && *fraction <= 1)) return node.at("run_fraction").value()->error("must be in (0, 1]");
  p.runFraction = *fraction;
  return p;
}

int FingertipParams::runPxAt(double fx, double depthM) const {
  if (widthM <= 0 || !(fx > 0) || !(depthM > 0)) return runPx;
  // At least 2: a single pixel of noise is never a finger. At most what parse allows.
  return std::clamp(static_cast<int>(std::lround(runFraction * widthM * fx / depthM)), 2, kMaxRunPx);
}

RunHit findFirstRun(const ImageView& mask, int k, int x0, int y0, int x1, int y1) {
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  x1 = std::min(mask.width, x1);
  y1 = std::min(mask.height, y1);
  for (int y = y0; y < y1; ++y) {
    const std::uint8_t* row = mask.row(y);
    for (int x = rows::nextKey(row, x0, x1); x < x1; ) {
      const int end = rows::runEnd(row, x, x1);
      if (end - x >= k) return RunHit{true, x, y, end - x};
      x = rows::nextKey(row, end, x1);
    }
  }
  return {};
}

namespace {

// The trace stops this far (pixels along the direction) short of the best reach:
// noise bumps an edge by a pixel or two, a finger falls away faster.
constexpr double kGiveUpPx = 6.0;

struct Span {
  int y, a, b;  // the component's key pixels in row y run from a to b (inclusive)
};

// The component's span in `row` that is 8-connected to [a, b] in the row before:
// from the first key pixel in [a-1, b+1] (extended left) to the end of the last
// run that still starts within b+1. False when the component does not go on.
bool nextSpan(const std::uint8_t* row, int x0, int x1, int& a, int& b) {
  const int lo = std::max(x0, a - 1), hi = std::min(x1 - 1, b + 1);
  const int first = rows::nextKey(row, lo, hi + 1);
  if (first > hi) return false;
  int end = rows::runEnd(row, first, x1);
  for (int next = rows::nextKey(row, end, hi + 1); next <= hi; next = rows::nextKey(row, end, hi + 1))
    end = rows::runEnd(row, next, x1);
  a = rows::runStart(row, x0, first);
  b = end - 1;
  return true;
}

// How far along d a span reaches: only one of its ends can be the furthest.
double reach(const Span& s, const Eigen::Vector2d& d) { return d.x() * (d.x() < 0 ? s.a : s.b) + d.y() * s.y; }

// Follows the component from `from` away in `step` (+1 down, -1 up) while it goes on,
// for at most maxRows rows and until it falls `giveUp` short of the best reach.
int trace(const ImageView& mask, const Span& from, const Eigen::Vector2d& d, int x0, int x1, int step, int maxRows,
          double giveUp, Span* out, double& best) {
  int a = from.a, b = from.b, n = 0;
  for (int y = from.y + step, rowsLeft = maxRows; rowsLeft > 0 && y >= 0 && y < mask.height; y += step, --rowsLeft) {
    if (!nextSpan(mask.row(y), x0, x1, a, b)) break;
    out[n++] = Span{y, a, b};
    const double r = reach(out[n - 1], d);
    if (r > best) best = r;
    else if (r < best - giveUp) break;  // past the tip the component only falls away
  }
  return n;
}

}  // namespace

Eigen::Vector2d extremeAlong(const ImageView& mask, const RunHit& run, const Eigen::Vector2d& d, int x0, int x1,
                             int maxRows) {
  x0 = std::max(0, x0);
  x1 = std::min(mask.width, x1);
  const Eigen::Vector2d centre(run.x + (run.length - 1) / 2.0, run.y);
  if (d.x() == 0) return centre;  // straight up: the seed's answer, the first run is the extreme already
  constexpr int kMaxRows = 128;
  maxRows = std::clamp(maxRows, 1, kMaxRows);
  Span spans[2 * kMaxRows + 1];
  spans[0] = Span{run.y, run.x, run.x + run.length - 1};
  double best = reach(spans[0], d);
  const int down = trace(mask, spans[0], d, x0, x1, +1, maxRows, kGiveUpPx, spans + 1, best);
  // Up again from the row that reaches furthest: the rows of the rounded tip above
  // it are narrower than k, or join the first run only further down (the first run
  // may lie on the knuckles when they stand higher than the finger).
  int top = 0;
  while (reach(spans[top], d) < best) ++top;
  int n = down + 1;
  n += trace(mask, spans[top], d, x0, x1, -1, maxRows, kGiveUpPx, spans + n, best);
  // The pixels that reach within kBand of the furthest, averaged: on a round cap
  // the single furthest pixel jumps sideways with each noisy edge pixel, the band's
  // mean stays on the finger's axis.
  constexpr double kBand = 1.5;
  double count = 0, sumX = 0, sumY = 0;
  for (int i = top; i < n; ++i) {  // rows above `top` come again, whole, from the trace up
    const Span& s = spans[i];
    // d.x x + d.y y >= best - kBand, solved for x within [a, b].
    const double bound = (best - kBand - d.y() * s.y) / d.x();
    const double lo = d.x() > 0 ? std::max<double>(s.a, std::ceil(bound)) : s.a;
    const double hi = d.x() < 0 ? std::min<double>(s.b, std::floor(bound)) : s.b;
    if (hi < lo) continue;
    const double c = hi - lo + 1;
    count += c;
    sumX += (lo + hi) / 2 * c;
    sumY += s.y * c;
  }
  const Eigen::Vector2d mean(sumX / count, sumY / count);
  // Onto the furthest reach, and half a pixel beyond it: pixel centres lie on average
  // half a pixel inside the silhouette's edge.
  return mean + (best - d.dot(mean) + 0.5) * d;
}

namespace {

Fingertip tipAt(const Eigen::Vector2d& px, bool fromWindow, const FingertipParams& p) {
  Fingertip tip;
  tip.found = true;
  tip.px = px - p.tipInsetPx * p.tipDirection;
  tip.fromWindow = fromWindow;
  return tip;
}

}  // namespace

Fingertip FingertipFinder::searchFull(const ImageView& mask) const {
  const RunHit hit = findFirstRun(mask, params_.runPx, 0, 0, mask.width, mask.height);
  if (!hit.found) return {};
  return tipAt(extremeAlong(mask, hit, params_.tipDirection, 0, mask.width, reachRows()), false, params_);
}

std::optional<SearchWindow> FingertipFinder::window() const {
  if (!hasPrevious_ || params_.windowPx <= 0) return std::nullopt;
  const int half = params_.windowPx / 2;
  const int x0 = static_cast<int>(previous_.x()) - half, y0 = static_cast<int>(previous_.y()) - half;
  return SearchWindow{x0, y0, x0 + params_.windowPx, y0 + params_.windowPx};
}

Fingertip FingertipFinder::process(const ImageView& mask) {
  if (mask.empty() || mask.format != PixelFormat::Gray8) return {};
  if (const auto w = window()) {
    const int x0 = w->x0, y0 = w->y0;
    const RunHit hit = findFirstRun(mask, params_.runPx, x0, y0, w->x1, w->y1);
    // A run on the window's top row, or cut by its left edge, may belong to a finger
    // that continues outside: then the window cannot tell where the tip is.
    const bool clipped = hit.found && ((hit.y == y0 && y0 > 0) || (hit.x == x0 && x0 > 0));
    if (hit.found && !clipped) {
      Fingertip tip = tipAt(extremeAlong(mask, hit, params_.tipDirection, x0, x0 + params_.windowPx, reachRows()), true, params_);
      const int x1 = x0 + params_.windowPx - 1;
      if ((tip.px.x() <= x0 && x0 > 0) || (tip.px.x() >= x1 && x1 < mask.width - 1)) return searchAndRemember(mask);
      previous_ = tip.px;
      return tip;
    }
  }
  return searchAndRemember(mask);
}

Fingertip FingertipFinder::searchAndRemember(const ImageView& mask) {
  Fingertip tip = searchFull(mask);
  hasPrevious_ = tip.found;
  if (tip.found) previous_ = tip.px;
  return tip;
}

}  // namespace imp::vision
