#include "runtime/vision/fingertip_finder.hpp"

#include <algorithm>
#include <cstring>

namespace imp::vision {

Result<FingertipParams> FingertipParams::parse(const ParamNode& node) {
  if (auto s = node.checkKeys({"run_px", "window_px", "tip_direction", "tip_inset_px"}); !s) return std::unexpected(s.error());
  FingertipParams p;
  auto run = node.getOr<int>("run_px", p.runPx);
  if (!run) return std::unexpected(run.error());
  if (*run < 1 || *run > 200) return node.at("run_px").value()->error("must be in 1..200");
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
  return p;
}

RunHit findFirstRun(const ImageView& mask, int k, int x0, int y0, int x1, int y1) {
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  x1 = std::min(mask.width, x1);
  y1 = std::min(mask.height, y1);
  for (int y = y0; y < y1; ++y) {
    const std::uint8_t* row = mask.row(y);
    int x = x0;
    while (x < x1) {
      // memchr skips background many bytes at a time: most of a row is not hand.
      const void* next = std::memchr(row + x, 0xFF, static_cast<std::size_t>(x1 - x));
      if (next == nullptr) break;
      x = static_cast<int>(static_cast<const std::uint8_t*>(next) - row);
      const int start = x;
      while (x < x1 && row[x] != 0) ++x;
      if (x - start >= k) return RunHit{true, start, y, x - start};
    }
  }
  return {};
}

Eigen::Vector2d extremeAlong(const ImageView& mask, const RunHit& run, const Eigen::Vector2d& d, int x0, int x1,
                             int maxRows) {
  x0 = std::max(0, x0);
  x1 = std::min(mask.width, x1);
  const Eigen::Vector2d centre(run.x + (run.length - 1) / 2.0, run.y);
  if (d.x() == 0) return centre;  // straight up: the first run is the extreme already
  // Only a row's left end (pointing left) or right end (pointing right) can be the extreme.
  const bool left = d.x() < 0;
  int a = run.x, b = run.x + run.length - 1;  // the component's span in the current row
  Eigen::Vector2d best(left ? a : b, run.y);
  double bestScore = d.dot(best);
  const double giveUp = 2.0 * run.length + 4;  // past the tip the score only falls away
  const int yEnd = std::min(mask.height, run.y + maxRows);
  for (int y = run.y + 1; y < yEnd; ++y) {
    const std::uint8_t* row = mask.row(y);
    // The run in this row that touches [a-1, b+1]: 8-connected to the one above.
    int x = std::max(x0, a - 1);
    const int xMax = std::min(x1 - 1, b + 1);
    while (x <= xMax && row[x] == 0) ++x;
    if (x > xMax) break;  // the component ends
    int na = x;
    while (na > x0 && row[na - 1] != 0) --na;
    int nb = x;
    for (;;) {  // to the right end of the last run that still touches the span above
      while (nb + 1 < x1 && row[nb + 1] != 0) ++nb;
      int next = nb + 2;
      while (next <= xMax && row[next] == 0) ++next;
      if (next > xMax) break;
      nb = next;
    }
    a = na;
    b = nb;
    const Eigen::Vector2d p(left ? a : b, y);
    const double score = d.dot(p);
    if (score > bestScore) {
      bestScore = score;
      best = p;
    } else if (score < bestScore - giveUp) {
      break;
    }
  }
  return best;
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

Fingertip FingertipFinder::process(const ImageView& mask) {
  if (mask.empty() || mask.format != PixelFormat::Gray8) return {};
  if (hasPrevious_ && params_.windowPx > 0) {
    const int half = params_.windowPx / 2;
    const int x0 = static_cast<int>(previous_.x()) - half, y0 = static_cast<int>(previous_.y()) - half;
    const RunHit hit = findFirstRun(mask, params_.runPx, x0, y0, x0 + params_.windowPx, y0 + params_.windowPx);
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
