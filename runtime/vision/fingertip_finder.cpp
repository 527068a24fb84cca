#include "runtime/vision/fingertip_finder.hpp"

#include <algorithm>
#include <cstring>

namespace imp::vision {

Result<FingertipParams> FingertipParams::parse(const ParamNode& node) {
  if (auto s = node.checkKeys({"run_px", "window_px"}); !s) return std::unexpected(s.error());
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

namespace {

Fingertip tipOf(const RunHit& hit, bool fromWindow) {
  Fingertip tip;
  tip.found = hit.found;
  tip.px = Eigen::Vector2d(hit.x + (hit.length - 1) / 2.0, hit.y);
  tip.fromWindow = fromWindow;
  return tip;
}

}  // namespace

Fingertip FingertipFinder::searchFull(const ImageView& mask) const {
  const RunHit hit = findFirstRun(mask, params_.runPx, 0, 0, mask.width, mask.height);
  return hit.found ? tipOf(hit, false) : Fingertip{};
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
      Fingertip tip = tipOf(hit, true);
      previous_ = tip.px;
      return tip;
    }
  }
  Fingertip tip = searchFull(mask);
  hasPrevious_ = tip.found;
  if (tip.found) previous_ = tip.px;
  return tip;
}

}  // namespace imp::vision
