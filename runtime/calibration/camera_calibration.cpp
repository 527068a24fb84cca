#include "runtime/calibration/camera_calibration.hpp"

#include <filesystem>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/core/file_write.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/tracking/apriltag_detector.hpp"

namespace imp::calibration {
namespace {

constexpr int kMinTagsPerImage = 2;

// The target's points found in one image, keyed so that two views can be matched.
struct TargetView {
  std::map<int, std::pair<cv::Point3f, cv::Point2f>> points;  // key: point id
};

Result<cv::Mat> readGray(const std::string& path, cv::Size& size) {
  if (!std::filesystem::exists(path)) return fail(ErrorCode::NotFound, "no such file");
  cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (img.empty()) return fail(ErrorCode::InvalidArgument, "not an image OpenCV can read");
  if (size.area() == 0) size = img.size();
  if (img.size() != size)
    return fail(ErrorCode::InvalidArgument, "size " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                                                " differs from the first image's " + std::to_string(size.width) +
                                                "x" + std::to_string(size.height));
  return img;
}

Result<TargetView> findChessboard(const cv::Mat& gray, const CalibrationTarget& t) {
  std::vector<cv::Point2f> corners;
  const cv::Size pattern(t.cols, t.rows);
  if (!cv::findChessboardCorners(gray, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return fail(ErrorCode::NotFound, "chessboard " + std::to_string(t.cols) + "x" + std::to_string(t.rows) + " not found");
  cv::cornerSubPix(gray, corners, {5, 5}, {-1, -1}, cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 40, 1e-3));
  TargetView v;
  for (int r = 0; r < t.rows; ++r)
    for (int c = 0; c < t.cols; ++c)
      v.points[r * t.cols + c] = {cv::Point3f(static_cast<float>(c * t.square), static_cast<float>(r * t.square), 0),
                                  corners[static_cast<std::size_t>(r * t.cols + c)]};
  return v;
}

Result<TargetView> findTags(const cv::Mat& gray, const product::Board& board, tracking::AprilTagDetector& detector) {
  cv::Mat copy = gray.clone();
  auto found = detector.detect(toView(copy, PixelFormat::Gray8));
  if (!found) return std::unexpected(found.error());
  TargetView v;
  int tags = 0;
  for (const auto& d : **found) {
    const product::BoardTag* tag = board.find(d.id);
    if (tag == nullptr) continue;
    ++tags;
    for (int c = 0; c < 4; ++c)
      v.points[d.id * 4 + c] = {cv::Point3f(static_cast<float>(tag->corners[c].x()), static_cast<float>(tag->corners[c].y()), 0),
                                cv::Point2f(static_cast<float>(d.cornersPx[c].x()), static_cast<float>(d.cornersPx[c].y()))};
  }
  if (tags < kMinTagsPerImage)
    return fail(ErrorCode::NotFound, std::to_string(tags) + " board tags found (need " + std::to_string(kMinTagsPerImage) + ")");
  return v;
}

class TargetFinder {
 public:
  explicit TargetFinder(const CalibrationTarget& t) : target_(t) {
    if (t.board) detector_ = *tracking::AprilTagDetector::create({.family = t.board->family(), .decimate = 1.0f});
  }
  Result<TargetView> find(const std::string& path, cv::Size& size) {
    auto gray = readGray(path, size);
    if (!gray) return std::unexpected(gray.error());
    return target_.board ? findTags(*gray, *target_.board, *detector_) : findChessboard(*gray, target_);
  }

 private:
  const CalibrationTarget& target_;
  std::unique_ptr<tracking::AprilTagDetector> detector_;
};

CameraIntrinsics toIntrinsics(const cv::Mat& K, const cv::Mat& D, cv::Size size) {
  CameraIntrinsics out;
  out.width = size.width;
  out.height = size.height;
  cv::cv2eigen(K, out.K);
  for (int i = 0; i < 5; ++i) out.distortion[i] = i < static_cast<int>(D.total()) ? D.at<double>(i) : 0.0;
  return out;
}

std::string tooFew(std::size_t usable, const char* what, const std::vector<RejectedImage>& rejected) {
  std::string m = "only " + std::to_string(usable) + " usable " + what + " (need >= 3)";
  for (std::size_t i = 0; i < rejected.size() && i < 5; ++i) m += "; " + rejected[i].path + ": " + rejected[i].reason;
  if (rejected.size() > 5) m += "; ... " + std::to_string(rejected.size() - 5) + " more";
  return m;
}

void split(const TargetView& v, std::vector<cv::Point3f>& object, std::vector<cv::Point2f>& image) {
  object.clear();
  image.clear();
  for (const auto& [id, p] : v.points) object.push_back(p.first), image.push_back(p.second);
}

}  // namespace

Status checkTarget(const CalibrationTarget& t) {
  if (t.board) {
    for (const auto& tag : t.board->tags())
      for (const auto& c : tag.corners)
        if (std::abs(c.z()) > 1e-9)
          return fail(ErrorCode::InvalidArgument, "calibration needs a planar board: tag " + std::to_string(tag.id) + " is off z = 0");
    return {};
  }
  if (t.cols < 2 || t.rows < 2 || t.square <= 0)
    return fail(ErrorCode::InvalidArgument, "a chessboard needs >= 2 x 2 inner corners and a square size > 0");
  return {};
}

Result<MonoResult> calibrateCamera(const std::vector<std::string>& images, const CalibrationTarget& target,
                                   const Progress& progress) {
  if (auto s = checkTarget(target); !s) return std::unexpected(s.error());
  TargetFinder finder(target);
  MonoResult result;
  cv::Size size;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(images.size()), images[i]);
    auto view = finder.find(images[i], size);
    if (!view) {
      result.rejected.push_back({images[i], view.error().message});
      continue;
    }
    object.emplace_back();
    image.emplace_back();
    split(*view, object.back(), image.back());
  }
  if (object.size() < 3)
    return fail(ErrorCode::InvalidArgument, tooFew(object.size(), "images", result.rejected));
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  result.rmsPx = cv::calibrateCamera(object, image, size, K, D, rvecs, tvecs);
  result.intrinsics = toIntrinsics(K, D, size);
  result.usedImages = static_cast<int>(object.size());
  return result;
}

Result<StereoResult> calibrateStereo(const std::vector<std::string>& left, const std::vector<std::string>& right,
                                     const CalibrationTarget& target, const Progress& progress) {
  if (left.size() != right.size())
    return fail(ErrorCode::InvalidArgument, "stereo calibration needs as many left as right images (" +
                                                std::to_string(left.size()) + " vs " + std::to_string(right.size()) + ")");
  if (auto s = checkTarget(target); !s) return std::unexpected(s.error());
  TargetFinder finder(target);
  StereoResult result;
  cv::Size size;
  std::vector<std::vector<cv::Point3f>> object, objectL, objectR;
  std::vector<std::vector<cv::Point2f>> imageL, imageR, monoL, monoR;
  for (std::size_t i = 0; i < left.size(); ++i) {
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(left.size()), left[i]);
    auto l = finder.find(left[i], size);
    auto r = finder.find(right[i], size);
    if (!l) result.rejected.push_back({left[i], l.error().message});
    if (!r) result.rejected.push_back({right[i], r.error().message});
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> p;
    if (l) split(*l, o, p), objectL.push_back(o), monoL.push_back(p);
    if (r) split(*r, o, p), objectR.push_back(o), monoR.push_back(p);
    if (!l || !r) continue;
    // Points seen in both images of the pair.
    object.emplace_back(), imageL.emplace_back(), imageR.emplace_back();
    for (const auto& [id, pl] : l->points) {
      auto it = r->points.find(id);
      if (it == r->points.end()) continue;
      object.back().push_back(pl.first), imageL.back().push_back(pl.second), imageR.back().push_back(it->second.second);
    }
    if (object.back().size() < 8) {
      result.rejected.push_back({left[i], "fewer than 8 target points seen in both images"});
      object.pop_back(), imageL.pop_back(), imageR.pop_back();
    }
  }
  if (object.size() < 3 || objectL.size() < 3 || objectR.size() < 3)
    return fail(ErrorCode::InvalidArgument, tooFew(object.size(), "stereo pairs", result.rejected));
  // Each eye on its own first, then everything refined together.
  cv::Mat K1, D1, K2, D2, R, T, E, F;
  std::vector<cv::Mat> rv, tv;
  result.leftRmsPx = cv::calibrateCamera(objectL, monoL, size, K1, D1, rv, tv);
  result.rightRmsPx = cv::calibrateCamera(objectR, monoR, size, K2, D2, rv, tv);
  result.rmsPx = cv::stereoCalibrate(object, imageL, imageR, K1, D1, K2, D2, size, R, T, E, F, cv::CALIB_USE_INTRINSIC_GUESS,
                                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-9));
  result.calibration.left = toIntrinsics(K1, D1, size);
  result.calibration.right = toIntrinsics(K2, D2, size);
  cv::cv2eigen(R, result.calibration.R);
  cv::cv2eigen(T, result.calibration.T);
  result.usedPairs = static_cast<int>(object.size());
  return result;
}

Status writeMono(const std::string& path, const CameraIntrinsics& intr, double avgReprojectionErrorPx) {
  std::string text;
  try {  // written in memory, then put in place as every file is (file_write.hpp)
    cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) return fail(ErrorCode::Io, path + ": cannot open for writing");
    cv::Mat K, D;
    cv::eigen2cv(intr.K, K);
    cv::eigen2cv(intr.distortion, D);
    fs << "image_width" << intr.width << "image_height" << intr.height << "camera_matrix" << K
       << "distortion_coefficients" << D << "avg_reprojection_error" << avgReprojectionErrorPx;
    text = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    return fail(ErrorCode::Io, path + ": " + e.msg);
  }
  return files::writeAtomically(path, text);
}

}  // namespace imp::calibration
