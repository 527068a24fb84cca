#pragma once
// A few composited frames of a run side by side in one PNG (out/contact_sheet.png), so
// a run can be judged at a glance: the product registered, the LCD's state, the hand.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hal/display.hpp"

namespace imp::app {

class ContactSheet {
 public:
  // Keeps `count` frames evenly spread over `totalFrames` (0: the first `count`).
  ContactSheet(std::uint64_t totalFrames, int count = 6);
  void offer(const CompositedFrame& frame, std::uint64_t index, double timeS);
  Status write(const std::string& path) const;
  std::size_t size() const { return tiles_.size(); }

 private:
  std::uint64_t every_;
  int count_;
  std::vector<cv::Mat> tiles_;
};

}  // namespace imp::app
