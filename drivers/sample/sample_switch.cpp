#include "drivers/sample/sample_switch.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>

#include "hal/switch_debouncer.hpp"

namespace imp::drivers::sample {
namespace {

// A line's meaning: true = press, false = release, nothing = not a switch line.
std::optional<bool> parseLine(const std::string& line) {
  if (line == "press" || line == "1" || line == "p") return true;
  if (line == "release" || line == "0" || line == "r") return false;
  return std::nullopt;
}

class SampleSwitch final : public Switch {
 public:
  SampleSwitch(std::string name, std::string path, int fd, TimestampNs debounceNs)
      : life_(std::move(name)), path_(std::move(path)), fd_(fd), debounceNs_(debounceNs), debouncer_(debounceNs) {}
  ~SampleSwitch() override {
    if (fd_ > STDIN_FILENO) ::close(fd_);
  }
  SampleSwitch(const SampleSwitch&) = delete;
  SampleSwitch& operator=(const SampleSwitch&) = delete;

  DeviceState state() const override { return life_.state(); }
  Status start() override { return life_.toRunning(); }
  Status stop() override { return life_.toStopped(); }
  std::string describe() const override {
    return "sample switch reading " + (path_ == "-" ? std::string("stdin") : path_) + ", debounce " +
           std::to_string(debounceNs_ / 1'000'000) + " ms, " + std::to_string(ignoredLines_) + " lines ignored";
  }
  SwitchInfo info() const override { return {debounceNs_}; }
  bool pressed() const override { return debouncer_.pressed(); }

  // Reads what is there (never blocks), one edge per switch line.
  Result<std::size_t> poll(std::vector<SwitchEvent>& out) override {
    if (auto s = life_.require(DeviceState::Running, "poll"); !s) return std::unexpected(s.error());
    if (auto s = readAvailable(); !s) return std::unexpected(s.error());
    std::size_t added = 0;
    for (std::size_t end; (end = pending_.find('\n')) != std::string::npos; pending_.erase(0, end + 1)) {
      const std::optional<bool> level = parseLine(pending_.substr(0, end));
      if (!level) {
        ++ignoredLines_;
        continue;
      }
      if (auto ev = debouncer_.onRawEdge(monotonicNowNs(), *level)) out.push_back(*ev), ++added;
    }
    if (auto ev = debouncer_.settle(monotonicNowNs())) out.push_back(*ev), ++added;
    return added;
  }

 private:
  Status readAvailable() {
    char buf[256];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n > 0) {
        pending_.append(buf, static_cast<std::size_t>(n));
        if (pending_.size() > 4096) pending_.erase(0, pending_.size() - 4096);  // a runaway writer
        continue;
      }
      if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK) return {};  // no writer, or nothing yet
      if (errno == EINTR) continue;
      return fail(ErrorCode::Io, path_ + ": read failed: " + std::strerror(errno));
    }
  }

  Lifecycle life_;
  std::string path_;
  int fd_;
  TimestampNs debounceNs_;
  SwitchDebouncer debouncer_;
  std::string pending_;  // bytes after the last complete line
  std::uint64_t ignoredLines_ = 0;
};

}  // namespace

Result<SampleSwitchConfig> parseSampleSwitchConfig(const ParamNode& p) {
  if (auto s = p.checkKeys({"backend", "required", "path", "debounce_ms"}); !s) return std::unexpected(s.error());
  SampleSwitchConfig c;
  auto path = p.getOr<std::string>("path", c.path);
  if (!path) return std::unexpected(path.error());
  if (path->empty()) return p.at("path").value()->error("must name a FIFO, a file or '-' for stdin");
  auto debounce = p.getOr<double>("debounce_ms", 5.0);
  if (!debounce) return std::unexpected(debounce.error());
  if (!(*debounce >= 0 && *debounce <= 1000)) return p.at("debounce_ms").value()->error("must be within [0, 1000] ms");
  c.path = *path;
  c.debounceNs = static_cast<TimestampNs>(*debounce * 1e6);
  return c;
}

Result<std::unique_ptr<Switch>> openSampleSwitch(const std::string& name, const SampleSwitchConfig& config) {
  int fd = STDIN_FILENO;
  if (config.path != "-") {
    struct stat st {};
    if (::stat(config.path.c_str(), &st) != 0)
      return fail(ErrorCode::NotFound, config.path + ": " + std::strerror(errno) + " (make it with mkfifo)");
    if (!S_ISFIFO(st.st_mode) && !S_ISREG(st.st_mode))
      return fail(ErrorCode::InvalidArgument, config.path + ": neither a FIFO nor a regular file");
    fd = ::open(config.path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return fail(ErrorCode::Io, config.path + ": cannot open: " + std::strerror(errno));
  } else if (::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK) != 0) {
    return fail(ErrorCode::Io, std::string("stdin: cannot make it non-blocking: ") + std::strerror(errno));
  }
  return std::make_unique<SampleSwitch>(name, config.path, fd, config.debounceNs);
}

}  // namespace imp::drivers::sample
