#include "runtime/tracking/stereo_tracker.hpp"

#include "runtime/core/lens_model.hpp"

namespace imp::tracking {

const char* toString(TrackingMode mode) {
  switch (mode) {
    case TrackingMode::Stereo: return "stereo";
    case TrackingMode::MonoLeft: return "mono-left";
    case TrackingMode::MonoRight: return "mono-right";
    case TrackingMode::Lost: return "lost";
  }
  return "?";
}

StereoTracker::StereoTracker(product::Board board, const StereoCalibration& calibration, TrackerSettings settings)
    : board_(std::move(board)), calibration_(calibration), settings_(settings) {
  views_[0] = {calibration.left.K, Eigen::Isometry3d::Identity()};
  views_[1] = {calibration.right.K, calibration.T_camR_camL()};
  observations_.reserve(board_.tags().size() * 8);
  sightings_.reserve(board_.tags().size() * 2);
}

void StereoTracker::predictTags(int view, std::vector<TagDetection>& out) const {
  out.clear();
  if (result_.lost) return;
  const CameraIntrinsics& intr = view == 0 ? calibration_.left : calibration_.right;
  const Eigen::Isometry3d T_cam_board = views_[view].T_view_left * result_.T_camL_board;
  for (const product::BoardTag& tag : board_.tags()) {
    const Eigen::Isometry3d T_cam_tag = T_cam_board * tag.T_board_tag;
    // Tag z points out of its face: seen from the front when it points back at the camera.
    if (T_cam_tag.linear().col(2).dot(T_cam_tag.translation()) >= 0) continue;
    TagDetection d;
    d.id = tag.id;
    bool inside = true;
    for (int c = 0; c < 4 && inside; ++c) {
      const Eigen::Vector3d p = T_cam_board * tag.corners[c];
      inside = p.z() > 0;
      if (inside) d.cornersPx[c] = calibration::projectDistorted(intr, p);
      inside = inside && d.cornersPx[c].x() >= 0 && d.cornersPx[c].y() >= 0 && d.cornersPx[c].x() < intr.width &&
               d.cornersPx[c].y() < intr.height;
    }
    if (inside) out.push_back(d);
  }
}

void StereoTracker::collect(std::span<const TagDetection> detections, int view, std::vector<int>& ids) {
  const CameraIntrinsics& intr = view == 0 ? calibration_.left : calibration_.right;
  for (const TagDetection& d : detections) {
    const product::BoardTag* tag = board_.find(d.id);
    if (tag == nullptr) continue;  // not part of this board
    TagSighting s{tag, view, {}, 0};
    for (int c = 0; c < 4; ++c) {
      s.pixels[c] = calibration::undistortPixel(intr, d.cornersPx[c]);
      observations_.push_back({tag->corners[c], s.pixels[c], view});
    }
    const Eigen::Vector2d a = s.pixels[2] - s.pixels[0], b = s.pixels[3] - s.pixels[1];
    s.areaPx = 0.5 * std::abs(a.x() * b.y() - a.y() * b.x());
    sightings_.push_back(s);
    ids.push_back(d.id);
  }
}

// The linear solution of the largest tag (in both views for stereo), moved to the board frame.
Result<Eigen::Isometry3d> StereoTracker::linearStart(bool stereo, int monoView) {
  const TagSighting* best = nullptr;
  const TagSighting* partner = nullptr;
  for (const TagSighting& s : sightings_) {
    if (!stereo && s.view != monoView) continue;
    const TagSighting* other = nullptr;
    if (stereo)
      for (const TagSighting& o : sightings_)
        if (o.view != s.view && o.tag == s.tag) other = &o;
    if (stereo && other == nullptr) continue;
    if (best == nullptr || s.areaPx > best->areaPx) best = &s, partner = other;
  }
  if (best == nullptr) {  // stereo, but no tag in both images: start from the best single view
    for (const TagSighting& s : sightings_)
      if (best == nullptr || s.areaPx > best->areaPx) best = &s;
  }
  const double h = best->tag->size / 2;
  const Eigen::Vector2d plane[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  PlanarObservation obs[8];
  int n = 0;
  for (const TagSighting* s : {best, partner}) {
    if (s == nullptr) continue;
    for (int c = 0; c < 4; ++c) obs[n++] = {plane[c], s->pixels[c], s->view};
  }
  Result<Eigen::Isometry3d> T_view_tag =
      partner != nullptr ? solveMultiViewLinear(views_, std::span(obs, n))
                         : solveMonoLinear(views_[best->view].K, std::span(obs, n));
  if (!T_view_tag) return T_view_tag;
  // The mono solution is in its own camera's frame; bring it to the left camera.
  const Eigen::Isometry3d T_left_tag =
      partner != nullptr ? *T_view_tag : views_[best->view].T_view_left.inverse() * *T_view_tag;
  return Eigen::Isometry3d(T_left_tag * best->tag->T_board_tag.inverse());
}

const TrackingResult& StereoTracker::track(std::span<const TagDetection> left, std::span<const TagDetection> right) {
  observations_.clear();
  sightings_.clear();
  result_.tagsLeft.clear();
  result_.tagsRight.clear();
  collect(left, 0, result_.tagsLeft);
  collect(right, 1, result_.tagsRight);
  const bool seenLeft = !result_.tagsLeft.empty(), seenRight = !result_.tagsRight.empty();
  if (!seenLeft && !seenRight) {  // Fig. 3.1: nothing to do; hold the last pose
    result_.mode = TrackingMode::Lost;
    result_.lost = true;
    return result_;
  }
  const bool stereo = seenLeft && seenRight;
  const int monoView = seenLeft ? 0 : 1;
  auto start = linearStart(stereo, monoView);
  if (!start) {
    result_.mode = TrackingMode::Lost;
    result_.lost = true;
    return result_;
  }
  result_.mode = stereo ? TrackingMode::Stereo : (seenLeft ? TrackingMode::MonoLeft : TrackingMode::MonoRight);
  if (settings_.refine) {
    const LmResult refined = refinePose(views_, observations_, *start, settings_.lm);
    result_.T_camL_board = refined.T_left_board;
    result_.rmsPx = refined.rmsPx;
    result_.iterations = refined.iterations;
  } else {
    result_.T_camL_board = *start;
    result_.rmsPx = reprojectionRms(views_, observations_, *start);
    result_.iterations = 0;
  }
  result_.lost = false;
  result_.everTracked = true;
  return result_;
}

}  // namespace imp::tracking
