#pragma once
// The index fingertip (dissertation 4.2.5): the participant points with the index
// finger extended, up and to the left of the rest of the hand, so the tip is the
// centre of the first horizontal run of k key pixels met scanning rows from the
// top-left. Under slow motion the search first covers a 200x200 window centred on
// the previous tip (10 -> 1.6 ms in the seed) and falls back to the whole frame.
#include <Eigen/Core>

#include "hal/image.hpp"
#include "hal/param_tree.hpp"

namespace imp::vision {

struct FingertipParams {
  int runPx = 6;        // k: finger thickness near the tip, pixels
  int windowPx = 200;   // side of the tracking window; 0 = always the full frame
  // The first run lies on the finger's upper edge, which is the tip only for a finger
  // pointing straight up. From that run the blob is followed down to its extreme
  // point in this image direction (x right, y down); (0, -1) keeps the seed's answer,
  // the centre of the first run.
  Eigen::Vector2d tipDirection = Eigen::Vector2d(-1, -1).normalized();
  // A finger that also points into the scene shows its rounded end beyond the
  // projected tip (by r(1 - cos a)): the extreme is moved back this far along it.
  double tipInsetPx = 0;
  // Reads `vision.fingertip` (run_px, window_px, tip_direction, tip_inset_px).
  static Result<FingertipParams> parse(const ParamNode& node);
};

struct Fingertip {
  bool found = false;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // centre of the run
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
// From the run, follows the connected key pixels down row by row (within the
// columns [x0, x1) and at most `maxRows` rows) to the point that lies furthest
// along `direction`; returns it in pixel coordinates.
Eigen::Vector2d extremeAlong(const ImageView& mask, const RunHit& run, const Eigen::Vector2d& direction, int x0,
                             int x1, int maxRows);

// One per eye: it remembers the previous tip.
class FingertipFinder {
 public:
  explicit FingertipFinder(FingertipParams params) : params_(params) {}
  Fingertip process(const ImageView& mask);
  Fingertip searchFull(const ImageView& mask) const;
  void reset() { hasPrevious_ = false; }
  const FingertipParams& params() const { return params_; }

 private:
  Fingertip searchAndRemember(const ImageView& mask);
  // The tip lies within a few finger widths below the first run; the palm further
  // down is not the finger, and tracing it would cost more than the search.
  int reachRows() const { return 4 * params_.runPx; }

  FingertipParams params_;
  bool hasPrevious_ = false;
  Eigen::Vector2d previous_ = Eigen::Vector2d::Zero();
};

}  // namespace imp::vision
