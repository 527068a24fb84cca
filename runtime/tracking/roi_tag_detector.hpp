#pragma once
// Detection that looks where the tags were: around each tag of the previous frame
// (its corners' box, grown by a margin), merged into few regions, the detector runs
// on views into the same image - no copy. When a tag seen before is missing from
// its region, or every `fullFrameEvery` frames (new tags), the whole frame is
// searched instead. Tags the tracker expects but the last frame did not show (the
// hand moved off them) are searched around their predicted corners too. The same idea
// as the fingertip's 200 px window (§4.2.5); the detector and thus the corner accuracy
// are the same as full-frame.
#include <memory>
#include <span>
#include <vector>

#include "runtime/tracking/apriltag_detector.hpp"

namespace imp::tracking {

struct RoiSettings {
  double marginFraction = 0.6;  // of the tag's size, on every side
  int marginMinPx = 16;
  int fullFrameEvery = 15;      // frames; 0 = only when a tag is lost
  // The whole frame only to acquire (config `search: tiles`): each periodic search is one
  // scan tile instead, and a lost tag is left to the tracker's predicted boxes - so no
  // tracked frame pays for a whole-frame search (the CPU budget at 90 Hz). Tags entering
  // view are found in their predicted boxes; the tiles are the safety net.
  bool tileSearch = false;
  // Which frame of that period: the frame loop gives the two eyes different phases so
  // that their full searches do not fall on the same frame (the frame's cost peak).
  int fullFramePhase = 0;
  // When the full frame may not be searched (the frame loop's deadline), one tile of a
  // cols x rows grid is searched each frame beside the regions, in turn, so new and
  // lost tags are still found within cols*rows frames. Tags up to 2*overlap px fit a tile.
  int scanCols = 8, scanRows = 6;
  int scanOverlapPx = 48;
  // While no tag is known (acquiring), coarser tiles: a quarter of the frame each, so the
  // board is found within a few frames rather than a sweep of the fine grid.
  int acquireCols = 2, acquireRows = 2;
};

struct RoiStats {
  std::uint64_t roiFrames = 0, fullFrames = 0, fallbacks = 0;
  std::uint64_t fullFramesDeferred = 0;  // full searches the caller did not allow
  std::uint64_t tilesScanned = 0;        // scan tiles searched instead
};

class RoiTagDetector {
 public:
  static Result<std::unique_ptr<RoiTagDetector>> create(const DetectorSettings& detector, const RoiSettings& roi = {});

  // `allowFullFrame` false (the frame loop's degrade policy, when a full-frame search
  // would overrun the frame's deadline): only the regions are searched; tags lost from
  // them stay lost until a frame that allows the full search.
  // `scanTile` false (with allowFullFrame false): the regions only, no scan tile this
  // frame - the frame loop scans the two eyes' tiles on alternate frames.
  // `expected` (StereoTracker::predictTags): tags predicted in view; those the last
  // frame did not have are searched in their predicted boxes as well. Not finding them
  // there is no reason for a full search - they may still be covered.
  Result<const std::vector<TagDetection>*> detect(const ImageView& gray, bool allowFullFrame = true, bool scanTile = true,
                                                  std::span<const TagDetection> expected = {});
  void reset() { previous_.clear(); }
  // Pixels the last detect() searched (regions, tile or the whole frame): the frame loop
  // scales the cost of a partial search up to predict a full one.
  std::size_t searchedPixels() const { return searchedPixels_; }
  const RoiStats& stats() const { return stats_; }

 private:
  RoiTagDetector(std::unique_ptr<AprilTagDetector> d, RoiSettings s) : detector_(std::move(d)), settings_(s) {}
  Result<const std::vector<TagDetection>*> fullFrame(const ImageView& gray);
  struct Region {
    int x0, y0, x1, y1;  // inclusive-exclusive pixel box
  };
  void buildRegions(int width, int height, bool withScanTile, std::span<const TagDetection> expected);
  void addRegion(const TagDetection& t, int width, int height);

  std::unique_ptr<AprilTagDetector> detector_;
  RoiSettings settings_;
  std::vector<TagDetection> previous_, current_;
  std::vector<Region> regions_;
  std::uint64_t calls_ = 0;
  int nextTile_ = 0;
  std::size_t searchedPixels_ = 0;
  float decimate_ = 1.0f;
  RoiStats stats_;
};

}  // namespace imp::tracking
