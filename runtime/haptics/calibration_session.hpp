#pragma once
// The interactive part of the haptic calibration (dissertation §6.3.2): the board's
// corners are asked for one at a time; the user puts the stylus tip on the one shown
// and presses the sample button (as often as liked: the samples are averaged), then
// the next button - which, on a point with no sample, skips it as unreachable. A plain
// state machine over device readings, so the command, the bench and the tests drive
// it alike; it never reads the simulator's ground truth.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/haptic_device.hpp"
#include "runtime/core/product/board.hpp"
#include "runtime/haptics/calibration_fit.hpp"

namespace imp::haptics {

struct CalibrationPoint {
  std::string name;  // "tag 3 corner 1"
  Eigen::Vector3d board = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> samples;  // tip positions, device base frame
  bool skipped = false;
};

struct SessionSettings {
  std::uint32_t sampleButton = 1u << 0, nextButton = 1u << 1;
  // Move on by itself after this many samples of a point (0: only on the next button).
  int samplesPerPoint = 0;
};

// Every corner of every tag of the board, tag by tag, in AprilTag corner order.
std::vector<CalibrationPoint> boardCorners(const product::Board& board);

class CalibrationSession {
 public:
  enum class Event { None, Sampled, Skipped, Advanced, Finished };
  CalibrationSession(std::vector<CalibrationPoint> points, SessionSettings settings);

  // One device reading; reacts to button presses (their rising edges) only.
  Event update(const HapticState& state);
  bool done() const { return current_ >= points_.size(); }
  std::size_t currentIndex() const { return current_; }
  const CalibrationPoint* current() const { return done() ? nullptr : &points_[current_]; }
  const std::vector<CalibrationPoint>& points() const { return points_; }
  // One pair per sampled point: the mean of its samples against its board position.
  std::vector<PointPair> pairs() const;
  int sampleCount() const;

 private:
  Event advance(bool skipped);

  std::vector<CalibrationPoint> points_;
  SessionSettings settings_;
  std::size_t current_ = 0;
  std::uint32_t lastButtons_ = 0;
  bool seenFirst_ = false;
};

}  // namespace imp::haptics
