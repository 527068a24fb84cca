#pragma once
// A session's timeline (runtime/study/README.md): one JSON object per line, appended
// with one write() per line and never rewritten, so a session killed at any moment
// leaves every line it wrote but at most a torn last one - which is what the reader
// forgives. The kernel holds what write() returned; a SIGKILL loses nothing of it.
// A task's end is also fdatasync'ed: a power cut loses at most the lines since.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hal/clock.hpp"
#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::study {

class Timeline {
 public:
  // Opens `path` for appending (created if missing). An existing timeline is continued:
  // its lines are counted so `seq` goes on without a gap.
  static Result<Timeline> open(const std::string& path);
  Timeline(Timeline&& other) noexcept;
  Timeline& operator=(Timeline&& other) noexcept;
  Timeline(const Timeline&) = delete;
  Timeline& operator=(const Timeline&) = delete;
  ~Timeline();

  // One line: seq, t (session seconds), frame (the frame loop's frame index, for replay),
  // mono_ns, wall, kind, then `fields`' members in their order.
  Status write(double tS, std::uint64_t frame, std::string_view kind, const json::Json& fields = json::Json::object());
  // Makes what was written durable (fdatasync).
  Status sync();

  std::uint64_t lines() const { return seq_; }
  const std::string& path() const { return path_; }

  // Why lines are being lost, while they are: set by a write that failed (a full disk),
  // cleared by the next that succeeds. A failed write leaves no torn line (what it put
  // down is cut off again), and the next line that goes down after a failure is a
  // "write_failed" line saying how many were lost and why (issue 30: the timeline stopped
  // with a torn line while every reply said ok).
  const std::optional<std::string>& failure() const { return failure_; }
  // While failing: the write_failed line alone, for a writer with nothing else to write.
  Status retry(double tS, std::uint64_t frame);

 private:
  Timeline(int fd, std::string path, std::uint64_t seq) : fd_(fd), path_(std::move(path)), seq_(seq) {}
  Status append(const std::string& text);
  Status writeLine(double tS, std::uint64_t frame, std::string_view kind, const json::Json& fields);
  int fd_ = -1;
  std::string path_;
  std::uint64_t seq_ = 0;
  std::optional<std::string> failure_;
  std::uint64_t lost_ = 0;
};

// "2026-12-16T13:40:00.123Z" for a CLOCK_REALTIME reading in ns.
std::string isoWallTime(std::int64_t realtimeNs);

}  // namespace imp::study
