#pragma once
// The fixed set of stereo buffers behind a camera backend (V4L2, simulated, replayed):
// allocated once at configure(), lent out by acquire() and recycled when the lease
// ends, as V4L2 mmap buffers are dequeued and queued back. Nothing is allocated per
// frame. The ground-truth masks are the simulator's; real cameras leave them empty.
#include <opencv2/core.hpp>

#include <mutex>
#include <vector>

#include "hal/ground_truth.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/core/image_mat.hpp"

namespace imp {

class FramePool final : public FrameRecycler {
 public:
  struct Slot {
    int index = 0;
    cv::Mat left, right;          // CV_8UC3 (BGR)
    cv::Mat maskLeft, maskRight;  // CV_8U ground-truth hand masks (sim only)
    FrameTruth truth;
    StereoFrame frame;
  };

  void allocate(int count, cv::Size size, bool withTruth) {
    std::lock_guard lock(mutex_);
    slots_.assign(static_cast<std::size_t>(count), Slot{});
    lent_.assign(static_cast<std::size_t>(count), false);
    for (int i = 0; i < count; ++i) {
      Slot& s = slots_[static_cast<std::size_t>(i)];
      s.index = i;
      s.left.create(size, CV_8UC3);
      s.right.create(size, CV_8UC3);
      if (withTruth) {
        s.maskLeft.create(size, CV_8U);
        s.maskRight.create(size, CV_8U);
      }
      s.frame.left = view(s.left);
      s.frame.right = view(s.right);
      s.frame.truth = withTruth ? &s.truth : nullptr;
    }
  }

  // A free slot, now lent to the caller; nullptr when every buffer is out.
  Slot* take() {
    std::lock_guard lock(mutex_);
    for (std::size_t i = 0; i < slots_.size(); ++i)
      if (!lent_[i]) {
        lent_[i] = true;
        return &slots_[i];
      }
    return nullptr;
  }

  FrameLease lend(Slot* slot) { return FrameLease(this, slot->index, &slot->frame); }

  void recycle(int slot) override {
    std::lock_guard lock(mutex_);
    if (slot >= 0 && static_cast<std::size_t>(slot) < lent_.size()) lent_[static_cast<std::size_t>(slot)] = false;
  }

  int size() const { return static_cast<int>(slots_.size()); }

  static ImageView view(cv::Mat& m) { return toView(m, m.channels() == 3 ? PixelFormat::Bgr8 : PixelFormat::Gray8); }

 private:
  std::mutex mutex_;
  std::vector<Slot> slots_;
  std::vector<bool> lent_;
};

}  // namespace imp
