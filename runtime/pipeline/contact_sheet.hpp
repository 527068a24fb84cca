#pragma once
// A few composited frames of a run side by side in one PNG (out/contact_sheet.png), so
// a run can be judged at a glance: the product registered, the LCD's state, the hand.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hal/display.hpp"

namespace imp::pipeline {

// The tiles are spread over the frames the run really presented, however it ended (a run
// stopped by Ctrl-C at frame 27 of 300 spread them over 300 and kept one): every
// `stride_`-th frame is kept; when twice `count` are kept, every other is dropped and the
// stride doubles. The sheet shows `count` of them, evenly spread.
class ContactSheet {
 public:
  explicit ContactSheet(int count = 6);
  void offer(const CompositedFrame& frame, std::uint64_t index, double timeS);
  Status write(const std::string& path) const;
  // The frames the sheet shows.
  std::size_t size() const { return shown().size(); }
  std::vector<std::uint64_t> shownFrames() const;

 private:
  struct Tile {
    std::uint64_t index;
    cv::Mat image;
  };
  std::vector<const Tile*> shown() const;

  std::size_t count_;
  std::uint64_t stride_ = 1, offered_ = 0;
  std::vector<Tile> kept_;
};

}  // namespace imp::pipeline
