#include "runtime/haptics/calibration_session.hpp"

namespace imp::haptics {

std::vector<CalibrationPoint> boardCorners(const product::Board& board) {
  std::vector<CalibrationPoint> points;
  for (const product::BoardTag& tag : board.tags())
    for (int c = 0; c < 4; ++c)
      points.push_back({"tag " + std::to_string(tag.id) + " corner " + std::to_string(c),
                        tag.corners[static_cast<std::size_t>(c)], {}, false});
  return points;
}

CalibrationSession::CalibrationSession(std::vector<CalibrationPoint> points, SessionSettings settings)
    : points_(std::move(points)), settings_(settings) {}

CalibrationSession::Event CalibrationSession::advance(bool skipped) {
  points_[current_].skipped = skipped;
  ++current_;
  if (done()) return Event::Finished;
  return skipped ? Event::Skipped : Event::Advanced;
}

CalibrationSession::Event CalibrationSession::update(const HapticState& state) {
  // A button held down when the session begins is not a press.
  const std::uint32_t pressed = seenFirst_ ? state.buttons & ~lastButtons_ : 0;
  seenFirst_ = true;
  lastButtons_ = state.buttons;
  if (done() || pressed == 0) return Event::None;
  CalibrationPoint& point = points_[current_];
  if ((pressed & settings_.sampleButton) != 0) {
    point.samples.push_back(state.T_base_tip.translation());
    if (settings_.samplesPerPoint > 0 && static_cast<int>(point.samples.size()) >= settings_.samplesPerPoint)
      return advance(false);
    return Event::Sampled;
  }
  if ((pressed & settings_.nextButton) != 0) return advance(point.samples.empty());
  return Event::None;
}

std::vector<PointPair> CalibrationSession::pairs() const {
  std::vector<PointPair> out;
  for (const CalibrationPoint& p : points_) {
    if (p.samples.empty()) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& s : p.samples) mean += s;
    out.push_back({mean / static_cast<double>(p.samples.size()), p.board});
  }
  return out;
}

int CalibrationSession::sampleCount() const {
  int n = 0;
  for (const CalibrationPoint& p : points_) n += static_cast<int>(p.samples.size());
  return n;
}

}  // namespace imp::haptics
