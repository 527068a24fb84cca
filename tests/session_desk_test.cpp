// The session desk (runtime/pipeline/session_desk.hpp) without a daemon: a plain session
// counts the station's frames and input events between its start and stop into
// OUT/sessions/NAME.json; one session at a time; a participant's file is never written
// over; the operator's commands need a study session; a status shows the session.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/pipeline/session_desk.hpp"

namespace imp::pipeline {
namespace {

json::Json reply(const std::string& line) {
  auto parsed = json::parseJson(line, "reply");
  EXPECT_TRUE(parsed) << line;
  return parsed ? *parsed : json::Json();
}

std::string errorOf(const std::string& line) { return json::getString(reply(line), "error").value_or(""); }

struct DeskTest : ::testing::Test {
  std::string out = ::testing::TempDir() + "session_desk_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  bool reloadAsked = false;
  SessionDesk desk{{"", out, [this] { reloadAsked = true; }}};

  void SetUp() override { std::filesystem::remove_all(out); }
};

TEST_F(DeskTest, APlainSessionCountsWhatHappenedBetweenItsStartAndStop) {
  desk.count(100, 2, 5);  // before the session: not its own
  EXPECT_EQ(reply(desk.start({{"cmd", "start-session"}, {"name", "p1"}}))["session"], "p1");
  EXPECT_EQ(desk.session(), "p1");
  desk.count(130, 3, 9);
  const json::Json stopped = reply(desk.stop());
  ASSERT_EQ(stopped["ok"], true) << stopped;
  EXPECT_EQ(stopped["summary"], out + "/sessions/p1.json");
  std::ifstream file(out + "/sessions/p1.json");
  std::stringstream text;
  text << file.rdbuf();
  const json::Json summary = reply(text.str());
  EXPECT_EQ(summary["frames"], 30);
  EXPECT_EQ(summary["switch_events"], 1);
  EXPECT_EQ(summary["knob_events"], 4);
  EXPECT_FALSE(summary.contains("ended"));
  EXPECT_EQ(desk.session(), "");
  EXPECT_FALSE(reloadAsked);
}

TEST_F(DeskTest, OneSessionAtATimeAndNoParticipantWrittenOver) {
  ASSERT_EQ(reply(desk.start({{"name", "p1"}}))["ok"], true);
  EXPECT_NE(errorOf(desk.start({{"name", "p2"}})).find("session 'p1' is running; stop it first"), std::string::npos);
  ASSERT_EQ(reply(desk.stop())["ok"], true);
  EXPECT_NE(errorOf(desk.stop()).find("no session is running"), std::string::npos);
  EXPECT_NE(errorOf(desk.start({{"name", "p1"}})).find("participant 'p1' already has a session in " + out + "/sessions/p1.json"),
            std::string::npos);
  EXPECT_NE(errorOf(desk.start({{"name", "../p3"}})).find("needs \"name\""), std::string::npos);
  EXPECT_NE(errorOf(desk.start({{"name", "p4"}, {"raw", true}})).find("\"raw\" records a study session"), std::string::npos);
}

TEST_F(DeskTest, TheOperatorsCommandsNeedAStudySession) {
  ASSERT_EQ(reply(desk.start({{"name", "p1"}}))["ok"], true);
  EXPECT_NE(errorOf(desk.command("mark", {{"note", "x"}})).find("mark: no study session is running"), std::string::npos);
  EXPECT_NE(errorOf(desk.command("answer", {{"questionnaire", "q"}})).find("answer needs"), std::string::npos);
  EXPECT_FALSE(desk.studyRunning());
}

TEST_F(DeskTest, ClosingEndsTheRunningSessionSayingWhy) {
  EXPECT_EQ(desk.close(), "") << "nothing runs";
  ASSERT_EQ(reply(desk.start({{"name", "p1"}}))["ok"], true);
  ASSERT_EQ(reply(desk.close())["ok"], true);
  std::ifstream file(out + "/sessions/p1.json");
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(reply(text.str())["ended"], "the daemon stopped");
}

TEST_F(DeskTest, AStatusShowsTheSessionAndNoStudy) {
  json::Json fields = json::Json::object();
  desk.statusFields(fields);
  EXPECT_TRUE(fields["session"].is_null());
  EXPECT_TRUE(fields["study"].is_null());
  EXPECT_TRUE(fields["task"].is_null());
  ASSERT_EQ(reply(desk.start({{"name", "p1"}}))["ok"], true);
  desk.statusFields(fields);
  EXPECT_EQ(fields["session"], "p1");
  EXPECT_TRUE(fields["session_dir"].is_null()) << "a plain session has no folder of its own";
}

}  // namespace
}  // namespace imp::pipeline
