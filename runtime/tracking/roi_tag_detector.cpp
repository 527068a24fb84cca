#include "runtime/tracking/roi_tag_detector.hpp"

#include <algorithm>
#include <cmath>

namespace imp::tracking {

Result<std::unique_ptr<RoiTagDetector>> RoiTagDetector::create(const DetectorSettings& detector, const RoiSettings& roi) {
  auto d = AprilTagDetector::create(detector);
  if (!d) return std::unexpected(d.error());
  auto roiDetector = std::unique_ptr<RoiTagDetector>(new RoiTagDetector(std::move(*d), roi));
  roiDetector->decimate_ = detector.decimate;
  return roiDetector;
}

Result<const std::vector<TagDetection>*> RoiTagDetector::fullFrame(const ImageView& gray) {
  auto found = detector_->detect(gray);
  if (!found) return found;
  ++stats_.fullFrames;
  searchedPixels_ = static_cast<std::size_t>(gray.width) * static_cast<std::size_t>(gray.height);
  previous_ = **found;
  return &previous_;
}

// The tag's corners' box, grown by the margin.
void RoiTagDetector::addRegion(const TagDetection& t, int width, int height) {
  double x0 = t.cornersPx[0].x(), x1 = x0, y0 = t.cornersPx[0].y(), y1 = y0;
  for (const auto& c : t.cornersPx) x0 = std::min(x0, c.x()), x1 = std::max(x1, c.x()), y0 = std::min(y0, c.y()), y1 = std::max(y1, c.y());
  const double m = std::max<double>(settings_.marginMinPx, settings_.marginFraction * std::max(x1 - x0, y1 - y0));
  regions_.push_back({std::max(0, static_cast<int>(x0 - m)), std::max(0, static_cast<int>(y0 - m)),
                      std::min(width, static_cast<int>(std::ceil(x1 + m)) + 1),
                      std::min(height, static_cast<int>(std::ceil(y1 + m)) + 1)});
}

// One box per previous tag and per expected tag not among them; overlapping boxes are
// merged so a pixel is searched once.
void RoiTagDetector::buildRegions(int width, int height, bool withScanTile, std::span<const TagDetection> expected) {
  regions_.clear();
  if (withScanTile) {
    const bool acquiring = previous_.empty();
    const int cols = std::max(1, acquiring ? settings_.acquireCols : settings_.scanCols);
    const int rows = std::max(1, acquiring ? settings_.acquireRows : settings_.scanRows);
    const int k = nextTile_++ % (cols * rows), cx = k % cols, cy = k / cols, o = settings_.scanOverlapPx;
    regions_.push_back({std::max(0, cx * width / cols - o), std::max(0, cy * height / rows - o),
                        std::min(width, (cx + 1) * width / cols + o), std::min(height, (cy + 1) * height / rows + o)});
    ++stats_.tilesScanned;
  }
  for (const TagDetection& t : previous_) addRegion(t, width, height);
  for (const TagDetection& t : expected)
    if (std::none_of(previous_.begin(), previous_.end(), [&](const TagDetection& p) { return p.id == t.id; }))
      addRegion(t, width, height);
  // Region origins on the decimation grid, so the decimated pixels are the ones the
  // full-frame search sees and the corners come out the same.
  const int grid = std::max(1, static_cast<int>(std::ceil(decimate_)));
  for (Region& r : regions_) r.x0 -= r.x0 % grid, r.y0 -= r.y0 % grid;
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < regions_.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < regions_.size() && !merged; ++j) {
        Region& a = regions_[i];
        const Region& b = regions_[j];
        if (a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1) {
          a = {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
          regions_.erase(regions_.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
      }
  }
}

Result<const std::vector<TagDetection>*> RoiTagDetector::detect(const ImageView& gray, bool allowFullFrame,
                                                                bool scanTile, std::span<const TagDetection> expected) {
  if (gray.format != PixelFormat::Gray8 || gray.empty())
    return fail(ErrorCode::InvalidArgument, "AprilTag detection needs a non-empty GRAY8 image");
  const auto every = static_cast<std::uint64_t>(std::max(0, settings_.fullFrameEvery));
  const bool periodic = every > 0 && ++calls_ % every == static_cast<std::uint64_t>(std::max(0, settings_.fullFramePhase)) % every;
  // Acquiring (no tag known) searches the whole frame even in tile search: a frame with
  // nothing tracked has nothing to draw, so its budget is free, and the board is found
  // at once instead of a sweep of tiles later.
  const bool mayFull = allowFullFrame && !settings_.tileSearch;
  if (allowFullFrame && previous_.empty()) return fullFrame(gray);
  if (mayFull && periodic) return fullFrame(gray);
  if (!allowFullFrame && (previous_.empty() || periodic)) ++stats_.fullFramesDeferred;
  // Tile search scans a tile in place of each periodic whole-frame search; the tracker's
  // predictions find the tags entering view in between.
  const bool tileNow = !settings_.tileSearch || previous_.empty() ? scanTile : periodic;
  buildRegions(gray.width, gray.height, !mayFull && tileNow, expected);
  current_.clear();
  searchedPixels_ = 0;
  for (const Region& r : regions_) {
    const ImageView sub{r.x1 - r.x0, r.y1 - r.y0, gray.stride, PixelFormat::Gray8, gray.row(r.y0) + r.x0};
    searchedPixels_ += static_cast<std::size_t>(sub.width) * static_cast<std::size_t>(sub.height);
    auto found = detector_->detect(sub);
    if (!found) return found;
    for (TagDetection d : **found) {
      for (auto& c : d.cornersPx) c += Eigen::Vector2d(r.x0, r.y0);
      bool duplicate = false;
      for (const TagDetection& e : current_) duplicate = duplicate || e.id == d.id;
      if (!duplicate) current_.push_back(d);
    }
  }
  // A tag of the last frame that its region did not give back: search everything.
  for (const TagDetection& p : previous_) {
    bool kept = false;
    for (const TagDetection& c : current_) kept = kept || c.id == p.id;
    if (!kept && mayFull) {
      ++stats_.fallbacks;
      return fullFrame(gray);
    }
  }
  ++stats_.roiFrames;
  previous_.swap(current_);
  return &previous_;
}

}  // namespace imp::tracking
