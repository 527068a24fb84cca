#pragma once
// The live side of key-colour calibration (dissertation 3.3.1: "the user is requested
// to manually tune up the required parameters, while the application shows a preview
// of the current filtered video"). What the preview's trackbars and keys do, as plain
// state over images: `imp calibrate color --live` only adds the window around it, so
// all of this is tested without one.
#include <optional>
#include <string>

#include "runtime/calibration/color_calibration.hpp"

namespace imp::calibration {

// Trackbars are integers. The weights span decades (a clean glove wants 1e-4, a
// shaded one 1e-1), so theirs is logarithmic: each step is the same factor.
inline constexpr int kTrackbarSteps = 1000;
inline constexpr double kWeightMin = 1e-5, kWeightMax = 1.0;
int weightToTrackbar(double k);
double trackbarToWeight(int position);
// t in (0, 1]: linear, 0.001 per step; position 0 reads as the smallest step.
int thresholdToTrackbar(double t);
double trackbarToThreshold(int position);

struct TrackbarPositions {
  int kh = 0, ks = 0, ki = 0, t = 0;
  bool operator==(const TrackbarPositions&) const = default;
};
TrackbarPositions toTrackbars(const vision::KeyColorParams& p);
// The key colour and closing stay as in `base`; the four tunables come from the bars.
vision::KeyColorParams fromTrackbars(const vision::KeyColorParams& base, const TrackbarPositions& bars);

struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};
// An error naming the rectangle and the image size when it does not fit inside.
Status checkRect(const PixelRect& r, int imageWidth, int imageHeight);
// The sample mask for a rectangle of glove pixels (Gray8, image-sized): 255 inside,
// 0 background, and 64 (neither) in a band half the rectangle's size around it -
// the glove goes on outside the rectangle, and counting it as background would make
// the false-positive rate describe the glove instead of the scene.
void markRectangle(const ImageView& mask, const PixelRect& r);

// One tuning session: the current parameters, the pixels sampled so far (each
// space adds the rectangle of the frame on screen, so several poses of the glove
// pool), and what the last key did.
class LiveColorCalibration {
 public:
  enum class Action { None, Sampled, SampleFailed, Save, Quit };

  LiveColorCalibration(const vision::KeyColorParams& start, const PixelRect& rect,
                       const ColorCalibrationOptions& options = {});

  // space: sample the rectangle of `frame` (Bgr8/Rgb8) and re-estimate from every
  // sample so far; s: the caller saves params(); q or Esc: quit. Other keys: None.
  Action onKey(int key, const ImageView& frame);
  // The user moved a trackbar: the weights and t follow it, the key colour stays.
  void onTrackbars(const TrackbarPositions& bars);

  const vision::KeyColorParams& params() const { return params_; }
  const PixelRect& rect() const { return rect_; }
  // Hit and false-positive rates of params() on the pooled sample (zeros before one).
  ColorCalibrationResult evaluation() const;
  int samples() const { return samples_; }
  // One line for the preview: samples, rates, or why the last sample failed.
  std::string statusLine() const;

 private:
  Action sample(const ImageView& frame);

  vision::KeyColorParams params_;
  PixelRect rect_;
  ColorCalibrationOptions options_;
  ColorSample pooled_;
  int samples_ = 0;
  std::string lastError_;
};

}  // namespace imp::calibration
