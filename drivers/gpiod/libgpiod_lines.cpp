// The only code that includes libgpiod (1.x API: 1.6 on Debian 12; drivers/CMakeLists.txt
// refuses 2.x, whose API differs): the lines a device
// requests, and the chips `imp devices` lists.
#include <gpiod.h>
#include <poll.h>
#include <sys/utsname.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>

#include "drivers/gpiod/gpio_clock.hpp"
#include "drivers/gpiod/gpio_lines.hpp"
#include "drivers/gpiod/gpio_probe.hpp"
#include "runtime/core/log.hpp"

namespace imp::drivers {
namespace {

// How long after its stamp (taken in the hard IRQ handler, lineevent_irq_handler) an
// edge may still be on its way into its FIFO (queued by the IRQ thread,
// lineevent_irq_thread): edges later than the read's start less this wait for the next
// read, so that the other line's earlier edges are merged before them. An allowance,
// not a kernel figure: a loaded non-RT kernel can exceed it, which shows up as lost edges.
constexpr TimestampNs kQueueLatencyNs = 5'000'000;

TimestampNs clockNs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<TimestampNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::optional<GpioEventClock> kernelEventClock() {
  utsname u{};
  if (uname(&u) != 0) return std::nullopt;
  return eventClockForKernel(u.release);
}

class LibgpiodLines final : public GpioLines {
 public:
  LibgpiodLines(gpiod_chip* chip, std::vector<gpiod_line*> lines, GpioRequest request)
      : chip_(chip), lines_(std::move(lines)), request_(std::move(request)), clock_(kernelEventClock()) {}
  ~LibgpiodLines() override {
    for (gpiod_line* l : lines_) gpiod_line_release(l);
    gpiod_chip_close(chip_);
  }

  Result<std::vector<bool>> levels() override {
    std::vector<bool> out;
    for (gpiod_line* l : lines_) {
      const int v = gpiod_line_get_value(l);
      if (v < 0) return fail(ErrorCode::Disconnected, describe() + ": read failed: " + std::strerror(errno));
      out.push_back(v != 0);
    }
    return out;
  }

  Result<bool> waitEdges(TimestampNs timeoutNs) override {
    std::vector<pollfd> fds;
    for (gpiod_line* l : lines_) fds.push_back({gpiod_line_event_get_fd(l), POLLIN, 0});
    const timespec timeout{static_cast<time_t>(timeoutNs / 1'000'000'000), static_cast<long>(timeoutNs % 1'000'000'000)};
    const int n = ppoll(fds.data(), fds.size(), &timeout, nullptr);
    if (n < 0 && errno != EINTR) return fail(ErrorCode::Disconnected, describe() + ": poll failed: " + std::strerror(errno));
    for (const pollfd& p : fds)
      if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) return fail(ErrorCode::Disconnected, describe() + ": chip gone");
    return n > 0;
  }

  Result<GpioRead> readEdges(std::vector<GpioEdge>& out) override {
    GpioRead read;
    read.completeUntil = clockNs(CLOCK_MONOTONIC) - kQueueLatencyNs;  // before the first line is read
    const TimestampNs realMinusMono = clockNs(CLOCK_REALTIME) - clockNs(CLOCK_MONOTONIC);
    const timespec zero{0, 0};
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      for (;;) {
        const int ready = gpiod_line_event_wait(lines_[i], &zero);
        if (ready < 0) return fail(ErrorCode::Disconnected, describe() + ": event wait failed: " + std::strerror(errno));
        if (ready == 0) break;
        gpiod_line_event ev{};
        if (gpiod_line_event_read(lines_[i], &ev) != 0)
          return fail(ErrorCode::Disconnected, describe() + ": event read failed: " + std::strerror(errno));
        const TimestampNs stamp = static_cast<TimestampNs>(ev.ts.tv_sec) * 1'000'000'000 + ev.ts.tv_nsec;
        out.push_back({toMonotonic(stamp, eventClock(stamp, realMinusMono), realMinusMono), static_cast<int>(i),
                       ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE});
        ++read.edges;
      }
    }
    return read;
  }

  std::string describe() const override {
    // append(), not operator+: GCC 12 -Wrestrict false positive on the latter.
    std::string s = request_.chip;
    s.append(" lines");
    for (unsigned o : request_.offsets) s.append(" ").append(std::to_string(o));
    if (request_.activeLow) s.append(" (active low)");
    return s;
  }

 private:
  // The kernel's version says which clock it stamps with; the first edge checks it (a
  // vendor kernel may carry the change, or not, against its number) and settles it.
  GpioEventClock eventClock(TimestampNs stamp, TimestampNs realMinusMono) {
    if (checked_) return *clock_;
    // Clocks within seconds of each other (a board without an RTC before NTP) cannot be
    // told apart by a stamp, and then it does not matter much which one it is.
    constexpr TimestampNs kTellApartNs = 10'000'000'000;
    if (realMinusMono > -kTellApartNs && realMinusMono < kTellApartNs) return clock_.value_or(GpioEventClock::Monotonic);
    const TimestampNs mono = clockNs(CLOCK_MONOTONIC);
    const GpioEventClock seen = nearestClock(stamp, mono, mono + realMinusMono);
    if (clock_ && *clock_ != seen)
      log::get("gpiod")->warn("{}: the kernel's version says {} event stamps, the first edge says {}; using the latter",
                              describe(), *clock_ == GpioEventClock::Realtime ? "realtime" : "monotonic",
                              seen == GpioEventClock::Realtime ? "realtime" : "monotonic");
    clock_ = seen;
    checked_ = true;
    return seen;
  }

  gpiod_chip* chip_;
  std::vector<gpiod_line*> lines_;
  GpioRequest request_;
  std::optional<GpioEventClock> clock_;
  bool checked_ = false;
};

std::string orEmpty(const char* s) { return s != nullptr ? s : ""; }

class LibgpiodChips final : public GpioChips {
 public:
  std::vector<std::string> names() override {
    std::vector<std::string> out;
    std::error_code ec;
    for (std::filesystem::directory_iterator it("/dev", ec), end; !ec && it != end; it.increment(ec))
      if (const std::string n = it->path().filename().string(); n.starts_with("gpiochip")) out.push_back(n);
    return out;
  }

  Result<GpioChipInfo> read(const std::string& name) override {
    gpiod_chip* chip = gpiod_chip_open_by_name(name.c_str());
    if (chip == nullptr)
      return fail(ErrorCode::Io, "cannot open: " + std::string(std::strerror(errno)) +
                                     (errno == EACCES ? " (not in group plugdev? see systemd/70-imp.rules)" : ""));
    GpioChipInfo info;
    info.name = orEmpty(gpiod_chip_name(chip));
    info.label = orEmpty(gpiod_chip_label(chip));
    info.lineCount = gpiod_chip_num_lines(chip);
    for (unsigned i = 0; i < info.lineCount; ++i) {  // one line-info ioctl each: cheap
      gpiod_line* line = gpiod_chip_get_line(chip, i);
      if (line == nullptr) continue;
      info.lines.push_back({i, orEmpty(gpiod_line_name(line)), orEmpty(gpiod_line_consumer(line)),
                            gpiod_line_is_used(line), gpiod_line_direction(line) == GPIOD_LINE_DIRECTION_OUTPUT,
                            gpiod_line_active_state(line) == GPIOD_LINE_ACTIVE_STATE_LOW});
    }
    gpiod_chip_close(chip);
    return info;
  }
};

}  // namespace

std::unique_ptr<GpioChips> libgpiodChips() { return std::make_unique<LibgpiodChips>(); }

Result<std::unique_ptr<GpioLines>> openLibgpiodLines(const GpioRequest& r) {
  gpiod_chip* chip = gpiod_chip_open_lookup(r.chip.c_str());
  if (chip == nullptr) return fail(ErrorCode::Disconnected, "GPIO chip '" + r.chip + "': " + std::strerror(errno));
  std::vector<gpiod_line*> lines;
  int flags = 0;
  if (r.activeLow) flags |= GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW;
  if (r.pullUp) flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP;
  for (unsigned offset : r.offsets) {
    gpiod_line* line = gpiod_chip_get_line(chip, offset);
    if (line == nullptr || gpiod_line_request_both_edges_events_flags(line, r.consumer.c_str(), flags) != 0) {
      const std::string why = std::strerror(errno);
      for (gpiod_line* l : lines) gpiod_line_release(l);
      gpiod_chip_close(chip);
      return fail(ErrorCode::Io, "GPIO chip '" + r.chip + "' line " + std::to_string(offset) + ": " + why);
    }
    lines.push_back(line);
  }
  return std::unique_ptr<GpioLines>(new LibgpiodLines(chip, std::move(lines), r));
}

}  // namespace imp::drivers
