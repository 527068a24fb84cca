#pragma once
// Who may do what on the console (issue 28). One operator token per daemon start, random,
// in a file only the daemon's user reads (0600); a page sends it in a header, never in a URL
// (URLs end up in logs and browser history). Without it a page observes: it reads and marks.
// Requests from another host than this one are refused without it altogether. Every client
// address is rate-limited.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>

#include "hal/clock.hpp"
#include "hal/result.hpp"

namespace imp::console {

inline constexpr std::string_view kTokenHeader = "X-IMP-Token";

class OperatorToken {
 public:
  // A fresh token (32 hex digits from the kernel's random source), written to `path` (0600).
  static Result<OperatorToken> create(const std::string& path);
  // Compared in constant time: the header's length and bytes tell nothing of the token.
  bool matches(std::string_view presented) const;
  const std::string& path() const { return path_; }

 private:
  OperatorToken(std::string value, std::string path) : value_(std::move(value)), path_(std::move(path)) {}
  std::string value_, path_;
};

// 127.0.0.0/8 and ::1 (and IPv4 mapped into IPv6).
bool isLoopback(std::string_view address);

// A token bucket per client address: `perSecond` requests a second, bursts up to `burst`.
// The map is bounded: past kMaxClients addresses the oldest are forgotten.
class RateLimiter {
 public:
  static constexpr std::size_t kMaxClients = 256;
  RateLimiter(double perSecond, double burst) : rate_(perSecond), burst_(burst) {}
  bool allow(const std::string& address, TimestampNs now);

 private:
  struct Bucket {
    double tokens = 0;
    TimestampNs at = 0;
  };
  double rate_, burst_;
  std::mutex mutex_;
  std::map<std::string, Bucket, std::less<>> buckets_;
};

}  // namespace imp::console
