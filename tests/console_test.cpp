// The web console's parts apart from HTTP (issue 28): the live view's slot (the loop never
// waits, frames nobody took are overwritten, nothing is copied while nobody watches), the
// followed timeline, the operator token and rate limits, the API's checks before the daemon.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "runtime/console/access.hpp"
#include "runtime/console/console_api.hpp"
#include "runtime/console/live_view.hpp"
#include "runtime/console/session_pages.hpp"
#include "runtime/console/timeline_feed.hpp"
#include "tests/scratch_dir.hpp"

namespace imp::console {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

fs::path freshDir(const std::string& name) { return test::scratchDir("imp_console_" + name); }

struct Eyes {
  std::vector<std::uint8_t> left, right;
  CompositedFrame frame(std::uint8_t shade) {
    left.assign(64 * 48 * 3, shade), right.assign(64 * 48 * 3, static_cast<std::uint8_t>(255 - shade));
    CompositedFrame f;
    f.left = {64, 48, 64 * 3, PixelFormat::Rgb8, left.data()};
    f.right = {64, 48, 64 * 3, PixelFormat::Rgb8, right.data()};
    return f;
  }
};

TEST(LiveView, NothingIsCopiedWhileNobodyWatchesAndANewerFrameOverwritesAnUntakenOne) {
  FrameSlotLiveView live(1000);
  Eyes eyes;
  live.offer(eyes.frame(10));
  EXPECT_EQ(live.copied(), 0u) << "no page asked";
  EXPECT_FALSE(live.next(0, 20ms)) << "nothing offered while it waited";
  live.offer(eyes.frame(20));
  std::this_thread::sleep_for(2ms);
  live.offer(eyes.frame(200));  // nobody took frame 20
  EXPECT_EQ(live.copied(), 2u);
  auto jpeg = live.next(0, 100ms);
  ASSERT_TRUE(jpeg);
  EXPECT_EQ(jpeg->seq, 2u) << "the newest frame, not the one nobody took";
  const cv::Mat both = cv::imdecode(std::vector<std::uint8_t>(jpeg->bytes->begin(), jpeg->bytes->end()), cv::IMREAD_COLOR);
  ASSERT_EQ(both.cols, 128) << "both eyes side by side";
  EXPECT_NEAR(both.at<cv::Vec3b>(24, 10)[0], 200, 3);
  EXPECT_NEAR(both.at<cv::Vec3b>(24, 100)[0], 55, 3);
  EXPECT_FALSE(live.next(jpeg->seq, 20ms)) << "no newer frame";
  auto again = live.next(0, 20ms);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->bytes, jpeg->bytes) << "encoded once for every page";
}

TEST(LiveView, AScaledViewIsEncodedSmallerOnTheReadersSide) {
  FrameSlotLiveView live(1000, 75, 0.5);
  Eyes eyes;
  (void)live.next(0, 1ms);  // a page asks
  live.offer(eyes.frame(200));
  auto jpeg = live.next(0, 100ms);
  ASSERT_TRUE(jpeg);
  const cv::Mat both = cv::imdecode(std::vector<std::uint8_t>(jpeg->bytes->begin(), jpeg->bytes->end()), cv::IMREAD_COLOR);
  EXPECT_EQ(both.cols, 64) << "two 32-pixel eyes";
  EXPECT_EQ(both.rows, 24);
  EXPECT_NEAR(both.at<cv::Vec3b>(12, 5)[0], 200, 3);
  EXPECT_NEAR(both.at<cv::Vec3b>(12, 50)[0], 55, 3);
}

TEST(LiveView, TheRateCapSkipsFramesAndTheLoopNeverWaits) {
  FrameSlotLiveView live(10);  // at most every 90 ms
  Eyes eyes;
  (void)live.next(0, 1ms);  // a page asks
  const TimestampNs t0 = monotonicNowNs();
  for (int i = 0; i < 50; ++i) live.offer(eyes.frame(static_cast<std::uint8_t>(i)));
  EXPECT_LT(nsToSeconds(monotonicNowNs() - t0), 0.05) << "50 offers took longer than 50 ms";
  EXPECT_EQ(live.offered(), 50u);
  EXPECT_EQ(live.copied(), 1u);
}

// Issue 28: a console open for an hour of session grew the daemon by 1.5 MB, the feed's 4096
// kept lines. What it keeps is bounded in bytes too; the newest lines are the ones kept.
TEST(TimelineFeed, KeepsTheNewestLinesWithinItsByteBound) {
  const fs::path d = freshDir("feed_bound");
  TimelineFeed feed;
  feed.follow((d / "A01").string(), (d / "A01.jsonl").string());
  const std::string note(300, 'n');
  constexpr int kLines = 3000;  // 3000 x ~320 bytes: well past the bound, under kMaxLines
  {
    std::ofstream out(d / "A01.jsonl");
    for (int i = 1; i <= kLines; ++i) out << "{\"seq\": " << i << ", \"note\": \"" << note << "\"}\n";
  }
  feed.poll();
  const auto kept = feed.since(feed.sessionStart(), 0ms);
  ASSERT_FALSE(kept.empty());
  std::size_t bytes = 0;
  for (const FeedEntry& e : kept) bytes += e.text.size();
  EXPECT_LE(bytes, TimelineFeed::kMaxKeptBytes);
  EXPECT_GT(bytes, TimelineFeed::kMaxKeptBytes - 400) << "as many as fit";
  EXPECT_LT(kept.size(), static_cast<std::size_t>(kLines));
  EXPECT_EQ(kept.back().text.rfind("{\"seq\": 3000,", 0), 0u) << "the newest line is kept";
  EXPECT_EQ(feed.lastIndex(), kept.back().index);
}

TEST(TimelineFeed, FollowsTheFileLineByLineAndStartsAnewWithEachSession) {
  const fs::path d = freshDir("feed");
  TimelineFeed feed;
  auto first = feed.since(0, 0ms);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].kind, FeedEntry::Kind::Session);
  EXPECT_EQ(first[0].text, "") << "no session yet";
  feed.follow((d / "A01").string(), (d / "A01.jsonl").string());
  feed.poll();  // no file yet: nothing
  std::ofstream(d / "A01.jsonl") << "{\"seq\": 1}\n{\"seq\": 2";
  feed.poll();
  std::ofstream(d / "A01.jsonl", std::ios::app) << "}\n{\"seq\": 3}\n";
  feed.poll();
  const auto entries = feed.since(feed.sessionStart(), 0ms);
  ASSERT_EQ(entries.size(), 4u);
  EXPECT_EQ(entries[0].text, (d / "A01").string());
  EXPECT_EQ(entries[2].text, "{\"seq\": 2}") << "a line torn between two reads is one line";
  EXPECT_EQ(entries[3].text, "{\"seq\": 3}");
  std::thread writer([&] {
    std::this_thread::sleep_for(50ms);
    std::ofstream(d / "A01.jsonl", std::ios::app) << "{\"seq\": 4}\n";
    feed.poll();
  });
  const auto later = feed.since(entries.back().index, 2000ms);
  writer.join();
  ASSERT_EQ(later.size(), 1u) << "a waiting page is woken by the new line";
  feed.follow((d / "A02").string(), (d / "A02.jsonl").string());
  EXPECT_EQ(feed.since(feed.sessionStart(), 0ms).size(), 1u) << "a page opened now starts at the new session";
}

TEST(Access, TheTokenIsAFreshSecretInA0600FileComparedWhole) {
  const fs::path d = freshDir("token");
  std::ofstream(d / "token") << "old";
  chmod((d / "token").c_str(), 0644);
  auto a = OperatorToken::create((d / "token").string());
  ASSERT_TRUE(a) << a.error().message;
  struct stat st {};
  ASSERT_EQ(stat((d / "token").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  std::ifstream in(d / "token");
  std::string value;
  std::getline(in, value);
  EXPECT_EQ(value.size(), 32u);
  EXPECT_TRUE(a->matches(value));
  EXPECT_FALSE(a->matches(value.substr(0, 31)));
  EXPECT_FALSE(a->matches(value + "0"));
  EXPECT_FALSE(a->matches(""));
  auto b = OperatorToken::create((d / "token2").string());
  ASSERT_TRUE(b);
  EXPECT_FALSE(b->matches(value)) << "a new start, a new token";
}

TEST(Access, LoopbackAndTheRateLimit) {
  EXPECT_TRUE(isLoopback("127.0.0.1"));
  EXPECT_TRUE(isLoopback("::1"));
  EXPECT_TRUE(isLoopback("::ffff:127.0.0.1"));
  EXPECT_FALSE(isLoopback("10.0.0.2"));
  EXPECT_FALSE(isLoopback("::ffff:192.168.1.4"));
  RateLimiter limit(10, 5);
  int allowed = 0;
  for (int i = 0; i < 20; ++i) allowed += limit.allow("a", 1'000'000'000);
  EXPECT_EQ(allowed, 5) << "the burst";
  EXPECT_TRUE(limit.allow("b", 1'000'000'000)) << "per address";
  EXPECT_TRUE(limit.allow("a", 1'100'000'001)) << "refilled at 10 a second";
  EXPECT_FALSE(limit.allow("a", 1'100'000'002));
  for (int i = 0; i < 1000; ++i) limit.allow("x" + std::to_string(i), 2'000'000'000);
  EXPECT_TRUE(limit.allow("a", 2'000'000'000)) << "the map stays bounded and forgets the oldest";
}

TEST(ConsoleApi, ChecksBeforeTheDaemonAndPassesItsRefusalOn) {
  std::vector<json::Json> seen;
  const Dispatcher daemon = [&](const json::Json& r) {
    seen.push_back(r);
    return r["cmd"] == "next-task" ? std::string(R"({"ok": false, "error": "next-task: no study session is running"})")
                                   : std::string(R"({"ok": true, "queued": "mark", "mark": 0})");
  };
  const auto field = [](const ApiReply& r) { return json::parseJson(r.body, "reply")->value("field", ""); };
  EXPECT_EQ(postRequest("{", true, daemon).status, 400);
  EXPECT_EQ(field(postRequest("{", true, daemon)), "body");
  EXPECT_EQ(field(postRequest(R"({"cmd": "mark", "note": 1})", true, daemon)), "note");
  EXPECT_EQ(field(postRequest(R"({"cmd": "fly"})", true, daemon)), "cmd");
  const ApiReply observer = postRequest(R"({"cmd": "next-task"})", false, daemon);
  EXPECT_EQ(observer.status, 403);
  EXPECT_EQ(field(observer), "X-IMP-Token");
  EXPECT_TRUE(seen.empty()) << "nothing refused here reaches the daemon";
  const ApiReply refused = postRequest(R"({"cmd": "next-task"})", true, daemon);
  EXPECT_EQ(refused.status, 409);
  EXPECT_NE(refused.body.find("no study session is running"), std::string::npos);
  EXPECT_EQ(postRequest(R"({"cmd": "mark", "type": "slip", "note": "x"})", false, daemon).status, 200) << "observers mark";
  ASSERT_EQ(seen.size(), 2u);
}

TEST(SessionPages, ListsASessionsLinesAndOnlyItsOwnBrowserVideos) {
  const fs::path out = freshDir("pages");
  const fs::path s = out / "studies" / "oven" / "sessions" / "A01";
  fs::create_directories(s);
  std::ofstream(s / "timeline.jsonl") << R"({"seq": 1, "t": 0, "kind": "session_start"})" "\n"
                                      << R"({"seq": 2, "t": 1, "kind": "state"})" "\n"
                                      << R"({"seq": 3, "t": 2, "kind": "mark", "note": "x"})" "\n{\"seq\": 4, \"t";
  std::ofstream(s / "left.webm") << "webm";
  std::ofstream(s / "left.avi") << "avi";
  std::ofstream(s / "right.mp4") << "mp4";
  auto page = sessionPage(out.string(), "oven", "A01");
  ASSERT_TRUE(page) << page.error().message;
  ASSERT_EQ((*page)["events"].size(), 2u) << "no state lines, no torn line";
  auto videos = (*page)["videos"].get<std::vector<std::string>>();
  std::sort(videos.begin(), videos.end());
  EXPECT_EQ(videos, (std::vector<std::string>{"left.webm", "right.mp4"})) << "WebM and MP4, not the AVI";
  EXPECT_TRUE(sessionVideo(out.string(), "oven", "A01", "right.mp4"));
  EXPECT_EQ(listSessions(out.string()).size(), 1u);
  EXPECT_TRUE(sessionVideo(out.string(), "oven", "A01", "left.webm"));
  for (const auto& [study, participant, file] : std::vector<std::array<std::string, 3>>{
           {"..", "A01", "left.webm"}, {"oven", "../A01", "left.webm"}, {"oven", "A01", "left.avi"},
           {"oven", "A01", "../../../x.webm"}, {"oven", "B01", "left.webm"}})
    EXPECT_FALSE(sessionVideo(out.string(), study, participant, file)) << study << "/" << participant << "/" << file;
}

}  // namespace
}  // namespace imp::console
