#include "runtime/study/timeline.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "runtime/core/file_write.hpp"

namespace imp::study {
namespace {

// Lines already in an existing timeline: a continued session keeps its numbering.
std::uint64_t countLines(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return 0;  // a device (/dev/full) reads forever
  std::ifstream in(path);
  std::uint64_t n = 0;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) ++n;
  return n;
}

std::int64_t realtimeNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

std::string isoWallTime(std::int64_t realtimeNs) {
  const std::time_t secs = static_cast<std::time_t>(realtimeNs / 1'000'000'000);
  const int millis = static_cast<int>((realtimeNs / 1'000'000) % 1000);
  std::tm utc{};
  gmtime_r(&secs, &utc);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday,
                utc.tm_hour, utc.tm_min, utc.tm_sec, millis);
  return buf;
}

Result<Timeline> Timeline::open(const std::string& path) {
  const std::uint64_t existing = countLines(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return fail(ErrorCode::Io, path + ": cannot open the timeline: " + std::strerror(errno));
  return Timeline(fd, path, existing);
}

Timeline::Timeline(Timeline&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)), seq_(other.seq_) {
  other.fd_ = -1;
}

Timeline& Timeline::operator=(Timeline&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    seq_ = other.seq_;
    other.fd_ = -1;
  }
  return *this;
}

Timeline::~Timeline() {
  if (fd_ >= 0) ::close(fd_);
}

// One write() per line: O_APPEND makes it land whole at the end, never interleaved. A
// write cut short (the disk filled mid-line) is cut off again, so the file never holds a
// torn line in its middle.
Status Timeline::append(const std::string& text) {
  struct stat before {};
  const bool sized = ::fstat(fd_, &before) == 0 && S_ISREG(before.st_mode);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : ENOSPC;
      const bool torn = done > 0 && (!sized || ::ftruncate(fd_, before.st_size) != 0);
      return fail(ErrorCode::Io, path_ + ": " + files::writeFailureReason(path_, e) +
                                     (torn ? " (a torn line is left: the reader names it)" : ""));
    }
    done += static_cast<std::size_t>(n);
  }
  return {};
}

Status Timeline::writeLine(double tS, std::uint64_t frame, std::string_view kind, const json::Json& fields) {
  json::Json line = {{"seq", seq_ + 1},
                     {"t", json::fixed(tS, 3)},
                     {"frame", frame},
                     {"mono_ns", monotonicNowNs()},
                     {"wall", isoWallTime(realtimeNowNs())},
                     {"kind", std::string(kind)}};
  if (fields.is_object())
    for (const auto& [key, value] : fields.items()) line[key] = value;
  if (auto s = append(json::formatJson(line, json::Layout::Wire) + "\n"); !s) return s;
  ++seq_;
  return {};
}

Status Timeline::retry(double tS, std::uint64_t frame) {
  if (!failure_) return {};
  if (auto s = writeLine(tS, frame, "write_failed", {{"lines_lost", lost_}, {"error", *failure_}}); !s) return s;
  failure_.reset();
  lost_ = 0;
  return {};
}

Status Timeline::write(double tS, std::uint64_t frame, std::string_view kind, const json::Json& fields) {
  if (fd_ < 0) return fail(ErrorCode::InvalidState, "the timeline is closed");
  if (failure_)  // first the word that lines were lost, then the line
    if (auto s = retry(tS, frame); !s) {
      ++lost_;
      return fail(ErrorCode::Io, s.error().message + " (" + std::to_string(lost_) + " timeline lines lost so far)");
    }
  if (auto s = writeLine(tS, frame, kind, fields); !s) {
    failure_ = s.error().message;
    ++lost_;
    return s;
  }
  return {};
}

Status Timeline::sync() {
  if (fd_ >= 0 && ::fdatasync(fd_) != 0) return fail(ErrorCode::Io, path_ + ": fdatasync: " + std::strerror(errno));
  return {};
}

}  // namespace imp::study
