// The only code that includes libevdev: opening an input device by path or by name and
// USB ids, its events on CLOCK_MONOTONIC, reads through libevdev_next_event(), and a
// reopen after an unplug.
#include <fcntl.h>
#include <libevdev/libevdev.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <filesystem>
#include <vector>

#include "drivers/evdev/evdev_source.hpp"
#include "runtime/core/device_order.hpp"

namespace imp::drivers {
namespace {

constexpr TimestampNs kReopenEveryNs = 1'000'000'000;

struct Opened {
  int fd = -1;
  libevdev* dev = nullptr;
};

void closeOpened(Opened& o) {
  if (o.dev) libevdev_free(o.dev);
  if (o.fd >= 0) ::close(o.fd);
  o = {};
}

Result<Opened> openNode(const std::string& path) {
  Opened o;
  o.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (o.fd < 0) {
    const int e = errno;
    return fail(e == ENOENT ? ErrorCode::Disconnected : ErrorCode::Io,
                path + ": " + std::strerror(e) + (e == EACCES ? " (not in group input? see systemd/70-imp.rules)" : ""));
  }
  if (const int rc = libevdev_new_from_fd(o.fd, &o.dev); rc < 0) {
    closeOpened(o);
    return fail(ErrorCode::Io, path + ": not an input device: " + std::strerror(-rc));
  }
  return o;
}

// Every event node, in number order; the first that matches.
Result<std::pair<Opened, std::string>> findNode(const EvdevSpec& spec) {
  std::vector<std::string> nodes;
  std::error_code ec;
  for (std::filesystem::directory_iterator it("/dev/input", ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().starts_with("event")) nodes.push_back(it->path().string());
  std::sort(nodes.begin(), nodes.end(), deviceOrderLess);
  int unreadable = 0;
  for (const std::string& path : nodes) {
    auto o = openNode(path);
    if (!o) {
      ++unreadable;
      continue;
    }
    const EvdevIdentity id{path, libevdev_get_name(o->dev) ? libevdev_get_name(o->dev) : "",
                           libevdev_get_id_vendor(o->dev), libevdev_get_id_product(o->dev)};
    if (evdevMatches(id, spec)) return std::pair{*o, path};
    closeOpened(*o);
  }
  std::string why = "no input device matches " + describeSpec(spec);
  if (unreadable > 0) why += " (" + std::to_string(unreadable) + " nodes could not be opened: permissions? see systemd/70-imp.rules)";
  return fail(ErrorCode::Disconnected, why);
}

class LibevdevSource final : public EvdevSource {
 public:
  explicit LibevdevSource(EvdevSpec spec) : spec_(std::move(spec)) {}
  ~LibevdevSource() override { closeOpened(open_); }

  Status open() {
    if (spec_.path.empty()) {
      auto found = findNode(spec_);
      if (!found) return std::unexpected(found.error());
      open_ = found->first;
      node_ = found->second;
    } else {
      auto opened = openNode(spec_.path);
      if (!opened) return std::unexpected(opened.error());
      open_ = *opened;
      node_ = spec_.path;
    }
    // Input events are stamped CLOCK_REALTIME unless the client asks otherwise
    // (evdev.c: a new client's clk_type is EV_CLK_REAL; EVIOCSCLOCKID, linux/input.h,
    // sets CLOCK_MONOTONIC) - the runtime's one clock.
    if (const int rc = libevdev_set_clock_id(open_.dev, CLOCK_MONOTONIC); rc < 0) {
      closeOpened(open_);
      return fail(ErrorCode::Io, node_ + ": cannot set CLOCK_MONOTONIC event stamps: " + std::strerror(-rc));
    }
    if (spec_.grab && libevdev_grab(open_.dev, LIBEVDEV_GRAB) < 0) {
      closeOpened(open_);
      return fail(ErrorCode::Io, node_ + ": another reader has grabbed it (EVIOCGRAB)");
    }
    return {};
  }

  Result<EvdevRead> next(EvdevMode mode, InputEvent& event) override {
    if (open_.dev == nullptr) {
      if (auto s = reopen(); !s) return std::unexpected(s.error());
    }
    if (!replay_.empty()) {
      const bool dropped = replay_.front().event.type == EV_SYN && replay_.front().event.code == SYN_DROPPED;
      if (mode == EvdevMode::Normal && !dropped) {
        replay_.clear();  // as libevdev: sync events not read in sync mode are discarded
      } else {
        const Replay r = replay_.front();
        replay_.pop_front();
        event = r.event;
        return r.status;
      }
    }
    input_event ev{};
    const int rc = libevdev_next_event(open_.dev, mode == EvdevMode::Sync ? LIBEVDEV_READ_FLAG_SYNC : LIBEVDEV_READ_FLAG_NORMAL, &ev);
    if (rc == -EAGAIN) return EvdevRead::Again;
    if (rc < 0) {  // -ENODEV: unplugged. Close now, reopen later.
      closeOpened(open_);
      lastTry_ = monotonicNowNs();
      return fail(ErrorCode::Disconnected, describe() + ": read failed (" + std::strerror(-rc) + "; unplugged?)");
    }
    event = {static_cast<TimestampNs>(ev.input_event_sec) * 1'000'000'000 + static_cast<TimestampNs>(ev.input_event_usec) * 1000,
             ev.type, ev.code, ev.value};
    return rc == LIBEVDEV_READ_STATUS_SYNC ? EvdevRead::Sync : EvdevRead::Success;
  }

  std::string describe() const override { return "input device " + describeSpec(spec_) + (node_.empty() ? "" : " at " + node_); }

 private:
  Status reopen() {
    const TimestampNs now = monotonicNowNs();
    if (now - lastTry_ < kReopenEveryNs) return fail(ErrorCode::Disconnected, describe() + ": unplugged");
    lastTry_ = now;
    if (auto s = open(); !s) return fail(ErrorCode::Disconnected, s.error().message);
    // The device's keys may have changed while it was away: said as libevdev says a
    // lost stretch - a SYN_DROPPED, then in sync mode the state (every key's level) and a
    // SYN_REPORT, then -EAGAIN.
    replay_.push_back({EvdevRead::Sync, {now, EV_SYN, SYN_DROPPED, 0}});
    for (unsigned code = 0; code <= KEY_MAX; ++code)
      if (libevdev_has_event_code(open_.dev, EV_KEY, code))
        replay_.push_back({EvdevRead::Sync, {now, EV_KEY, static_cast<std::uint16_t>(code),
                                             libevdev_get_event_value(open_.dev, EV_KEY, code)}});
    replay_.push_back({EvdevRead::Sync, {now, EV_SYN, SYN_REPORT, 0}});
    replay_.push_back({EvdevRead::Again, {}});
    return {};
  }

  struct Replay {
    EvdevRead status;
    InputEvent event;
  };

  EvdevSpec spec_;
  Opened open_;
  std::string node_;
  TimestampNs lastTry_ = 0;
  std::deque<Replay> replay_;  // what a reopen reports before the device's own events
};

}  // namespace

std::optional<std::uint16_t> evdevCodeFromName(std::uint16_t type, const std::string& name) {
  const int code = libevdev_event_code_from_name(type, name.c_str());
  if (code < 0) return std::nullopt;
  return static_cast<std::uint16_t>(code);
}

Result<std::unique_ptr<EvdevSource>> openLibevdevSource(const EvdevSpec& spec) {
  auto source = std::make_unique<LibevdevSource>(spec);
  if (auto s = source->open(); !s) return std::unexpected(s.error());
  return std::unique_ptr<EvdevSource>(std::move(source));
}

}  // namespace imp::drivers
