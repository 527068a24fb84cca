#include "runtime/core/presented_frame_slot.hpp"

#include <cstring>

namespace imp {
namespace {

void copyEye(const ImageView& from, std::vector<std::uint8_t>& to) {
  const std::size_t row = static_cast<std::size_t>(from.width) * static_cast<std::size_t>(bytesPerPixel(from.format));
  to.resize(row * static_cast<std::size_t>(from.height));
  for (int y = 0; y < from.height; ++y) std::memcpy(to.data() + row * static_cast<std::size_t>(y), from.row(y), row);
}

}  // namespace

void PresentedFrameCopy::assign(const PresentedFrame& frame) {
  width = frame.left.width;
  height = frame.left.height;
  format = frame.left.format;
  copyEye(frame.left, leftBytes);
  if (frame.right.empty()) rightBytes.assign(leftBytes.size(), 0);  // an eye gone: black, not the other eye
  else copyEye(frame.right, rightBytes);
  presentedNs = frame.presentedNs;
  captureNs = frame.captureNs;
  sequence = frame.sequence;
  index = frame.index;
  timeS = frame.timeS;
  valid = !frame.left.empty();
}

void PresentedFrameSlot::publish(const PresentedFrame& frame) {
  if (frame.left.empty()) return;
  const TimestampNs asked = lastAsked_.load(std::memory_order_relaxed);
  if (asked == 0 || monotonicNowNs() - asked > kWatchNs) return;  // nobody is watching
  buffer_.back().assign(frame);
  buffer_.publish();
  published_.fetch_add(1, std::memory_order_acq_rel);
}

bool PresentedFrameSlot::latest(PresentedFrameCopy& out, std::uint64_t afterIndex) {
  lastAsked_.store(monotonicNowNs(), std::memory_order_relaxed);
  std::lock_guard lock(readers_);
  buffer_.refresh();
  const PresentedFrameCopy& front = buffer_.front();
  if (!front.valid) return false;
  if (afterIndex != UINT64_MAX && front.index <= afterIndex) return false;
  out = front;  // vector copy-assignment reuses out's capacity
  return true;
}

}  // namespace imp
