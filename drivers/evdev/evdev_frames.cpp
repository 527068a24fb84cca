#include "drivers/evdev/evdev_frames.hpp"

#include <linux/input-event-codes.h>

namespace imp::drivers {

std::optional<bool> keyLevel(const EvdevFrame& frame, std::uint16_t code) {
  std::optional<bool> level;
  for (const InputEvent& e : frame.events)
    if (e.type == EV_KEY && e.code == code) level = e.value != 0;
  return level;
}

std::int32_t relativeSum(const EvdevFrame& frame, std::uint16_t code) {
  std::int32_t sum = 0;
  for (const InputEvent& e : frame.events)
    if (e.type == EV_REL && e.code == code) sum += e.value;
  return sum;
}

Status EvdevFrameReader::read(EvdevSource& source, std::vector<EvdevFrame>& out) {
  for (;;) {
    InputEvent ev;
    auto r = source.next(mode_, ev);
    if (!r) {
      // Unplugged: what was half read went with the device.
      mode_ = EvdevMode::Normal;
      discardPartial();
      return std::unexpected(r.error());
    }
    if (*r == EvdevRead::Again) {
      if (mode_ == EvdevMode::Normal) return {};
      mode_ = EvdevMode::Normal;  // the sync is complete: on with the device's events
      continue;
    }
    if (*r == EvdevRead::Sync && mode_ == EvdevMode::Normal) {
      // `ev` is the SYN_DROPPED: the frame it cut short is incomplete, so it goes.
      ++drops_;
      discardPartial();
      mode_ = EvdevMode::Sync;
      continue;
    }
    if (*r == EvdevRead::Sync) partial_.resynced = true;
    apply(ev, out);
  }
}

void EvdevFrameReader::apply(const InputEvent& ev, std::vector<EvdevFrame>& out) {
  if (ev.type == EV_KEY || ev.type == EV_REL) {
    partial_.events.push_back(ev);
  } else if (ev.type == EV_SYN && ev.code == SYN_REPORT) {
    if (!partial_.events.empty()) {
      partial_.timestamp = ev.timestamp;
      out.push_back(std::move(partial_));
    }
    discardPartial();
  }
}

}  // namespace imp::drivers
