#pragma once
// The index fingertip (dissertation 4.2.5): the participant points with the index
// finger extended, up and to the left of the rest of the hand, so the tip is the
// centre of the first horizontal run of k key pixels met scanning rows from the
// top-left. Under slow motion the search first covers a 200x200 window centred on
// the previous tip (10 -> 1.6 ms in the seed) and falls back to the whole frame.
#include <Eigen/Core>
#include <optional>

#include "hal/image.hpp"
#include "hal/param_tree.hpp"

namespace imp::vision {

struct FingertipParams {
  int runPx = 6;        // k: finger thickness near the tip, pixels
  int windowPx = 200;   // side of the tracking window; 0 = always the full frame
  // The first run lies on the finger's upper edge, which is the tip only for a finger
  // pointing straight up. From that run the blob is followed to its extreme in this
  // image direction (x right, y down): the direction the participant points in; (0, -1)
  // keeps the seed's answer, the centre of the first run.
  Eigen::Vector2d tipDirection = Eigen::Vector2d(-1, -1).normalized();
  // A finger that also points into the scene shows its rounded end beyond the
  // projected tip (by r(1 - cos a)): the extreme is moved back this far along it.
  double tipInsetPx = 0;
  // The fingertip's real width, metres; 0 = k is run_px. Otherwise k follows the
  // distance (4.2.5 tunes k to the finger's thickness in pixels, which halves when
  // the participant steps back): k = run_fraction * width_m * fx / Z, Z the
  // prototype's depth in the camera, where the finger works. run_px stays k while
  // no pose is known.
  double widthM = 0;
  // The share of the width the first run must span. Less than 1: the rows through
  // the rounded tip are narrower than the finger, and a full-width k skips them and
  // may meet the knuckles first (they stand higher than the finger in some poses).
  double runFraction = 0.4;
  // Reads `vision.fingertip` (run_px, width_m, run_fraction, window_px, tip_direction,
  // tip_inset_px).
  static Result<FingertipParams> parse(const ParamNode& node);
  // k for a camera with focal length fx (pixels) and the prototype at depth z (m).
  int runPxAt(double fx, double depthM) const;
};

struct Fingertip {
  bool found = false;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // the tip, pixels
  bool fromWindow = false;                       // found inside the tracking window
};

// The scan itself: the first run of `k` key (255) pixels in rows [y0, y1) limited to
// columns [x0, x1) of a Gray8 mask. Exposed for the benchmark and the tests.
struct RunHit {
  bool found = false;
  int x = 0, y = 0;  // first pixel of the run
  int length = 0;    // the run's full length inside the columns (>= k)
};
RunHit findFirstRun(const ImageView& mask, int k, int x0, int y0, int x1, int y1);
// From the run, follows the connected key pixels row by row, down and then up from
// the row that reaches furthest (within the columns [x0, x1), at most `maxRows` rows
// each way), to where the blob reaches furthest along `direction`: the mean of the
// pixels within 1.5 px of the furthest, moved onto it and half a pixel out to the
// silhouette's edge. Pixel coordinates; direction (0, -1) gives the run's centre.
Eigen::Vector2d extremeAlong(const ImageView& mask, const RunHit& run, const Eigen::Vector2d& direction, int x0,
                             int x1, int maxRows);

// The tracking window, in pixels (x1, y1 exclusive; may reach past the image).
struct SearchWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// One per eye: it remembers the previous tip.
class FingertipFinder {
 public:
  explicit FingertipFinder(FingertipParams params) : params_(params) {}
  Fingertip process(const ImageView& mask);
  Fingertip searchFull(const ImageView& mask) const;
  // Where the next process() searches first; none before a tip was found.
  std::optional<SearchWindow> window() const;
  // The number of rows extremeAlong() may follow the finger from its first run.
  int reachRows() const { return 4 * params_.runPx; }
  void reset() { hasPrevious_ = false; }
  // k for the next frames (from FingertipParams::runPxAt as the distance changes).
  void setRunPx(int k) { params_.runPx = k; }
  const FingertipParams& params() const { return params_; }

 private:
  Fingertip searchAndRemember(const ImageView& mask);

  FingertipParams params_;
  bool hasPrevious_ = false;
  Eigen::Vector2d previous_ = Eigen::Vector2d::Zero();
};

}  // namespace imp::vision
