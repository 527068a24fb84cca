#include "runtime/console/access.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace imp::console {

Result<OperatorToken> OperatorToken::create(const std::string& path) {
  unsigned char raw[16];
  if (getrandom(raw, sizeof raw, 0) != static_cast<ssize_t>(sizeof raw))
    return fail(ErrorCode::Io, std::string("operator token: getrandom: ") + std::strerror(errno));
  static constexpr char kHex[] = "0123456789abcdef";
  std::string value;
  for (unsigned char b : raw) value += {kHex[b >> 4], kHex[b & 15]};
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0) return fail(ErrorCode::Io, path + ": cannot write the operator token: " + std::strerror(errno));
  // An older file of another mode keeps it through O_CREAT: set it.
  const bool ok = fchmod(fd, 0600) == 0 && write(fd, (value + "\n").data(), value.size() + 1) == static_cast<ssize_t>(value.size() + 1);
  const std::string why = std::strerror(errno);
  close(fd);
  if (!ok) return fail(ErrorCode::Io, path + ": cannot write the operator token: " + why);
  return OperatorToken(value, path);
}

bool OperatorToken::matches(std::string_view presented) const {
  unsigned char diff = presented.size() == value_.size() ? 0 : 1;
  for (std::size_t i = 0; i < value_.size(); ++i)
    diff |= static_cast<unsigned char>(value_[i] ^ (i < presented.size() ? presented[i] : 0));
  return diff == 0;
}

bool isLoopback(std::string_view a) {
  if (a.starts_with("::ffff:")) a.remove_prefix(7);
  return a == "::1" || a.starts_with("127.");
}

bool RateLimiter::allow(const std::string& address, TimestampNs now) {
  std::lock_guard lock(mutex_);
  auto it = buckets_.find(address);
  if (it == buckets_.end()) {
    if (buckets_.size() >= kMaxClients) {
      auto oldest = std::min_element(buckets_.begin(), buckets_.end(),
                                     [](const auto& x, const auto& y) { return x.second.at < y.second.at; });
      buckets_.erase(oldest);
    }
    it = buckets_.emplace(address, Bucket{burst_, now}).first;
  }
  Bucket& b = it->second;
  b.tokens = std::min(burst_, b.tokens + nsToSeconds(now - b.at) * rate_);
  b.at = now;
  if (b.tokens < 1) return false;
  b.tokens -= 1;
  return true;
}

}  // namespace imp::console
