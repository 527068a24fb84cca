#include "runtime/tracking/apriltag_detector.hpp"

#include <apriltag.h>
#include <tag16h5.h>
#include <tag25h9.h>
#include <tag36h11.h>

namespace imp::tracking {

struct AprilTagDetector::Impl {
  apriltag_family_t* family = nullptr;
  void (*destroyFamily)(apriltag_family_t*) = nullptr;
  apriltag_detector_t* detector = nullptr;
  std::vector<TagDetection> detections;
  // libapriltag reports corners with pixel centres at +0.5; we use OpenCV's integer centres.
  static constexpr double kCentreOffset = 0.5;

  ~Impl() {
    if (detector) apriltag_detector_destroy(detector);
    if (family) destroyFamily(family);
  }
};

AprilTagDetector::AprilTagDetector(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AprilTagDetector::~AprilTagDetector() = default;

Result<std::unique_ptr<AprilTagDetector>> AprilTagDetector::create(const DetectorSettings& s) {
  auto impl = std::make_unique<Impl>();
  if (s.family == "tag36h11") {
    impl->family = tag36h11_create();
    impl->destroyFamily = tag36h11_destroy;
  } else if (s.family == "tag25h9") {
    impl->family = tag25h9_create();
    impl->destroyFamily = tag25h9_destroy;
  } else if (s.family == "tag16h5") {
    impl->family = tag16h5_create();
    impl->destroyFamily = tag16h5_destroy;
  } else {
    return fail(ErrorCode::InvalidArgument,
                "unknown AprilTag family '" + s.family + "' (known: tag36h11, tag25h9, tag16h5)");
  }
  if (s.decimate < 1.0f || s.threads < 1 || s.minWhiteBlackDiff < 0 || s.minWhiteBlackDiff > 255)
    return fail(ErrorCode::InvalidArgument,
                "AprilTag decimate must be >= 1, threads >= 1 and min_white_black_diff 0..255");
  impl->detector = apriltag_detector_create();
  apriltag_detector_add_family(impl->detector, impl->family);
  impl->detector->quad_decimate = s.decimate;
  impl->detector->nthreads = s.threads;
  impl->detector->decode_sharpening = s.sharpening;
  impl->detector->quad_sigma = s.blurSigma;
  impl->detector->refine_edges = s.refineEdges;
  impl->detector->qtp.min_white_black_diff = s.minWhiteBlackDiff;
  return std::unique_ptr<AprilTagDetector>(new AprilTagDetector(std::move(impl)));
}

Result<const std::vector<TagDetection>*> AprilTagDetector::detect(const ImageView& gray) {
  if (gray.format != PixelFormat::Gray8 || gray.empty())
    return fail(ErrorCode::InvalidArgument, "AprilTag detection needs a non-empty GRAY8 image");
  image_u8_t image{gray.width, gray.height, static_cast<int32_t>(gray.stride), gray.data};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &image);
  impl_->detections.clear();
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    TagDetection d;
    d.id = det->id;
    d.hamming = det->hamming;
    d.decisionMargin = det->decision_margin;
    for (int c = 0; c < 4; ++c)
      d.cornersPx[c] = {det->p[c][0] - Impl::kCentreOffset, det->p[c][1] - Impl::kCentreOffset};
    impl_->detections.push_back(d);
  }
  apriltag_detections_destroy(found);
  return &impl_->detections;
}

}  // namespace imp::tracking
