#pragma once
// The live timeline of the console (issue 28): the running session's timeline.jsonl followed
// as it grows, its newest lines kept (at most kMaxLines and kMaxKeptBytes of text: an hour's
// session must not grow the daemon by more than 1 MB, issue 28) for every page's server-sent
// events; a page that opens later gets the newest of them, the session page has all. The
// file is what pages see - the same lines in the same order the session wrote, nothing
// rebuilt - and following it costs the frame loop nothing.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

namespace imp::console {

struct FeedEntry {
  enum class Kind { Session, Line } kind = Kind::Line;
  std::uint64_t index = 0;  // increases over the feed's life; a page resumes after the last it saw
  std::string text;         // Session: the session's folder (empty: none runs); Line: one timeline line
};

class TimelineFeed {
 public:
  static constexpr std::size_t kMaxLines = 4096;
  static constexpr std::size_t kMaxKeptBytes = 256 * 1024;
  static constexpr std::size_t kMaxLineBytes = 64 * 1024;  // a longer line is not the session's

  // Starts with a Session entry of no session: every page hears first which session runs.
  TimelineFeed() { push(FeedEntry::Kind::Session, ""); }

  // The timeline to follow (empty: none); a different one starts a Session entry and is
  // read from its first line.
  void follow(const std::string& sessionDir, const std::string& timelinePath);
  // Reads what the file gained since the last poll (the console's feed thread).
  void poll();
  // Entries after `after`, waiting up to `wait` for one (empty when none came). A page that
  // fell behind the kept lines gets the oldest kept first: `after` is then behind `front`.
  std::vector<FeedEntry> since(std::uint64_t after, std::chrono::milliseconds wait) const;
  std::uint64_t lastIndex() const;
  // Where a page that just opened starts: before the current session's Session entry (or
  // before the oldest kept line of it).
  std::uint64_t sessionStart() const;
  std::string sessionDir() const;

 private:
  void push(FeedEntry::Kind kind, std::string text);  // with the lock held

  mutable std::mutex mutex_;
  mutable std::condition_variable grew_;
  std::deque<FeedEntry> entries_;
  std::size_t keptBytes_ = 0;  // text of entries_
  std::uint64_t next_ = 1;
  std::string dir_, path_;
  std::uint64_t offset_ = 0;  // bytes of path_ read
  std::string partial_;       // a line not yet ended by '\n'
  std::uint64_t sessionIndex_ = 0;  // of the newest Session entry
};

}  // namespace imp::console
