#include "runtime/console/timeline_feed.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>

namespace imp::console {

void TimelineFeed::push(FeedEntry::Kind kind, std::string text) {
  keptBytes_ += text.size();
  entries_.push_back({kind, next_++, std::move(text)});
  while (entries_.size() > 1 && (entries_.size() > kMaxLines || keptBytes_ > kMaxKeptBytes)) {
    keptBytes_ -= entries_.front().text.size();
    entries_.pop_front();
  }
}

void TimelineFeed::follow(const std::string& sessionDir, const std::string& timelinePath) {
  std::lock_guard lock(mutex_);
  if (sessionDir == dir_ && timelinePath == path_) return;
  dir_ = sessionDir, path_ = timelinePath;
  offset_ = 0;
  partial_.clear();
  sessionIndex_ = next_;
  push(FeedEntry::Kind::Session, dir_);
  grew_.notify_all();
}

void TimelineFeed::poll() {
  std::string path;
  std::uint64_t offset = 0;
  {
    std::lock_guard lock(mutex_);
    path = path_, offset = offset_;
  }
  if (path.empty()) return;
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // not written yet: the session starts with the next frame
  std::string read;
  char chunk[16384];
  for (ssize_t n; (n = pread(fd, chunk, sizeof chunk, static_cast<off_t>(offset + read.size()))) > 0;)
    read.append(chunk, static_cast<std::size_t>(n));
  close(fd);
  if (read.empty()) return;
  std::lock_guard lock(mutex_);
  if (path != path_ || offset != offset_) return;  // followed another meanwhile
  offset_ += read.size();
  partial_ += read;
  std::size_t start = 0;
  for (std::size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1)
    if (nl > start) push(FeedEntry::Kind::Line, partial_.substr(start, nl - start));
  partial_.erase(0, start);
  if (partial_.size() > kMaxLineBytes) partial_.clear();
  grew_.notify_all();
}

std::vector<FeedEntry> TimelineFeed::since(std::uint64_t after, std::chrono::milliseconds wait) const {
  std::unique_lock lock(mutex_);
  grew_.wait_for(lock, wait, [&] { return next_ - 1 > after; });
  std::vector<FeedEntry> out;
  for (const FeedEntry& e : entries_)
    if (e.index > after) out.push_back(e);
  return out;
}

std::uint64_t TimelineFeed::lastIndex() const {
  std::lock_guard lock(mutex_);
  return next_ - 1;
}

std::uint64_t TimelineFeed::sessionStart() const {
  std::lock_guard lock(mutex_);
  const std::uint64_t oldest = entries_.empty() ? next_ : entries_.front().index;
  return std::max(sessionIndex_, oldest) - 1;
}

std::string TimelineFeed::sessionDir() const {
  std::lock_guard lock(mutex_);
  return dir_;
}

}  // namespace imp::console
