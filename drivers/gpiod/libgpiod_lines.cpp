// The only code that includes libgpiod (1.6 API, Debian 12): the lines a device
// requests, and the chips `imp devices` lists.
#include <gpiod.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "drivers/gpiod/gpio_lines.hpp"
#include "drivers/gpiod/gpio_probe.hpp"

namespace imp::drivers {
namespace {

class LibgpiodLines final : public GpioLines {
 public:
  LibgpiodLines(gpiod_chip* chip, std::vector<gpiod_line*> lines, GpioRequest request)
      : chip_(chip), lines_(std::move(lines)), request_(std::move(request)) {}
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

  Result<std::size_t> readEdges(std::vector<GpioEdge>& out) override {
    std::size_t n = 0;
    const timespec zero{0, 0};
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      for (;;) {
        const int ready = gpiod_line_event_wait(lines_[i], &zero);
        if (ready < 0) return fail(ErrorCode::Disconnected, describe() + ": event wait failed: " + std::strerror(errno));
        if (ready == 0) break;
        gpiod_line_event ev{};
        if (gpiod_line_event_read(lines_[i], &ev) != 0)
          return fail(ErrorCode::Disconnected, describe() + ": event read failed: " + std::strerror(errno));
        out.push_back({static_cast<TimestampNs>(ev.ts.tv_sec) * 1'000'000'000 + ev.ts.tv_nsec, static_cast<int>(i),
                       ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE});
        ++n;
      }
    }
    return n;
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
  gpiod_chip* chip_;
  std::vector<gpiod_line*> lines_;
  GpioRequest request_;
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
