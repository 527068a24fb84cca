// The daemon's sessions and prototypes over its control socket: sessions through reloads and
// SIGTERM, a participant's second session, invalid prototypes and broken reloads refused while the
// station runs on, socket paths confined, study sessions with a re-exported model.
#include <gtest/gtest.h>

#include "tests/daemon_fixture.hpp"

namespace {


TEST_F(DaemonTest, SessionsSurviveReloadsAndSigtermAndRefuseBadNames) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": ")" + std::string(300, 'x') + "\"}").find("64 bytes"),
            std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": "../etc"})").find("\"ok\": false"), std::string::npos);
  // Python's json.dumps writes "J\u00fcrgen": the escape is read, the name kept.
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": "J\u00fcrgen"})").find("\"ok\": true"), std::string::npos);
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(300)));
  seen_.clear();
  ASSERT_EQ(kill(child_, SIGHUP), 0);  // the pipeline restarts with its counts from zero
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(300)));
  close(ctl);
  EXPECT_EQ(stop(), 0);  // a session still running is ended and written
  std::ifstream file(dir_ / "out" / "sessions" / "Jürgen.json");
  auto summary = imp::json::parseJson(std::string(std::istreambuf_iterator<char>(file), {}), "session");
  ASSERT_TRUE(summary) << summary.error().message;
  const auto frames = (*summary)["frames"].get<std::uint64_t>();
  EXPECT_GT(frames, 0u);
  EXPECT_LT(frames, 100000u) << "a counter wrapped across the reload";
  EXPECT_EQ(imp::json::getString(*summary, "ended"), "the daemon stopped");
  EXPECT_TRUE(fs::exists(dir_ / "out" / "run-1")) << "each pipeline run writes into its own folder";
  EXPECT_TRUE(fs::exists(dir_ / "out" / "run-2"));
}

// Issue 30: a second start-session p1 / stop-session wrote over out/sessions/p1.json. The
// participant's second session is refused with the reason, and the first file is kept.
TEST_F(DaemonTest, AParticipantsSecondSessionIsRefusedAndTheFirstKept) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  ASSERT_NE(request(ctl, R"({"cmd": "start-session", "name": "p1"})").find("\"ok\": true"), std::string::npos);
  ASSERT_NE(request(ctl, R"({"cmd": "stop-session"})").find("\"ok\": true"), std::string::npos);
  const fs::path kept = dir_ / "out" / "sessions" / "p1.json";
  std::ifstream in(kept);
  const std::string first(std::istreambuf_iterator<char>(in), {});
  ASSERT_FALSE(first.empty());
  const std::string again = request(ctl, R"({"cmd": "start-session", "name": "p1"})");
  EXPECT_NE(again.find("\"ok\": false"), std::string::npos) << again;
  EXPECT_NE(again.find("participant 'p1' already has a session in " + kept.string()), std::string::npos) << again;
  EXPECT_NE(request(ctl, R"({"cmd": "stop-session"})").find("no session is running"), std::string::npos);
  std::ifstream after(kept);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(after), {}), first);
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

TEST_F(DaemonTest, AnInvalidPrototypeIsRefusedAndThePipelineGoesOn) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  std::ifstream in(std::string(IMP_TEST_CONFIG_DIR) + "/prototypes/hot-mixer.yaml");
  std::string text(std::istreambuf_iterator<char>(in), {});
  const auto at = text.find("size: [0.022, 0.022]");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 20, "size: [0, 0]");
  const fs::path out = fs::canonical(dir_) / "out";
  std::ofstream(out / "bad.yaml") << text;
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  const std::string bad = request(ctl, R"({"cmd": "load-prototype", "path": ")" + (out / "bad.yaml").string() + "\"}");
  EXPECT_NE(bad.find("\"ok\": false"), std::string::npos) << bad;
  EXPECT_NE(bad.find((out / "bad.yaml").string() + ":"), std::string::npos) << "the file and line: " << bad;
  EXPECT_NE(bad.find("not a valid prototype file"), std::string::npos) << bad;
  EXPECT_NE(daemonLog().find("sizes must be > 0"), std::string::npos) << "the whole error is in the log";
  const std::string dir = request(ctl, R"({"cmd": "load-prototype", "path": ")" + out.string() + "\"}");
  EXPECT_NE(dir.find("not a regular file"), std::string::npos) << dir;
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(300)));
  const std::string status = request(ctl, R"({"cmd": "status"})");
  EXPECT_NE(status.find("\"state\": \"running\""), std::string::npos) << status;
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

// Issue 30, hostile pass 3, case 30: `reload` of a run config that does not load (an alias
// bomb, a careless edit) replied ok, tore the running pipeline down and left the station in
// state error, still showing the last run's fps. The config is now checked as a run checks
// it before the pipeline is given up: a broken one is refused (over the socket and on
// SIGHUP) and the pipeline runs on; a station in error shows no frame rate.
TEST_F(DaemonTest, AReloadOfABrokenConfigIsRefusedAndTheStationRunsOn) {
  const std::string cfg = IMP_TEST_CONFIG_DIR;
  const std::string parts = "board: !include " + cfg + "/boards/hot-mixer-desk.yaml\nprototype: !include " + cfg +
                            "/prototypes/hot-mixer.yaml\nscenario: !include " + cfg + "/sim/scenarios/hot-mixer-press.yaml\n";
  const fs::path config = dir_ / "run.yaml";
  std::ofstream(config) << "rig: !include " << cfg << "/sim/rig.yaml\n" << parts << "render: {enabled: false}\n";
  Launch how;
  how.config = config.string();
  start(how);
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  std::ofstream(config) << imp::test::yamlAliasBomb(8) << "rig: !include " << cfg << "/sim/rig.yaml\n" << parts
                        << "render: {enabled: false, bomb: *a8}\n";
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  const std::string refused = request(ctl, R"({"cmd": "reload"})");
  EXPECT_NE(refused.find("\"ok\": false"), std::string::npos) << refused;
  EXPECT_NE(refused.find(config.string() + ": not a valid run config; the running pipeline goes on"), std::string::npos)
      << refused;
  kill(child_, SIGHUP);
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(500)));
  const auto status = imp::json::parseJson(request(ctl, R"({"cmd": "status"})"), "status");
  ASSERT_TRUE(status);
  EXPECT_EQ((*status)["state"], "running") << status->dump();
  EXPECT_EQ((*status)["run"], 1) << "neither reload gave the pipeline up";
  EXPECT_GT((*status)["fps"].get<double>(), 0);
  EXPECT_NE(daemonLog().find("alias bomb"), std::string::npos) << "the whole error is in the log";
  // A config that passes but whose camera does not open: the station is in error, no fps.
  std::ofstream(config) << "rig: {devices: {camera: {backend: replay, dir: " << (dir_ / "none").string()
                        << "}, switch: {backend: \"null\"}, encoder: {backend: \"null\"}, display: {backend: \"null\"}}}\n"
                        << parts << "render: {enabled: false}\n";
  EXPECT_NE(request(ctl, R"({"cmd": "reload"})").find("\"ok\": true"), std::string::npos);
  std::string state;
  for (int i = 0; i < 50 && state != "error"; ++i) {
    std::this_thread::sleep_for(scaled(std::chrono::milliseconds(100)));
    const auto s = imp::json::parseJson(request(ctl, R"({"cmd": "status"})"), "status");
    ASSERT_TRUE(s);
    state = (*s)["state"].get<std::string>();
    if (state == "error") {
      EXPECT_EQ((*s)["fps"], 0) << s->dump();
    }
  }
  EXPECT_EQ(state, "error");
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

// Issue 30 over the socket: a file outside the allowed roots (the config's folder and --out)
// is refused, also through a symlink inside them; one inside that does not parse is told by
// file and line, never by its text; duplicate keys are refused naming the key (the last
// "cmd" used to win: a shutdown); a study nested 20 000 '(' deep is an error, not a crash.
TEST_F(DaemonTest, SocketPathsAreConfinedAndErrorsNeverQuoteTheFile) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  const fs::path out = fs::canonical(dir_) / "out";
  const std::string secretLine = "root:$6$s3cr3tSalt$hash:19000:0:99999:7:::";
  std::ofstream(dir_ / "shadow") << secretLine << "\n";
  std::ofstream(out / "shadow") << secretLine << "\n";
  fs::create_symlink(dir_ / "shadow", out / "link.yaml");
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  auto ask = [&](const std::string& cmd, const std::string& key, const fs::path& path) {
    const std::string who = cmd == "start-session" ? R"(, "name": "p1", "group": "A")" : "";
    return request(ctl, R"({"cmd": ")" + cmd + R"(", ")" + key + R"(": ")" + path.string() + "\"" + who + "}");
  };
  for (const fs::path& outside : {dir_ / "shadow", out / "link.yaml", out / ".." / "shadow"}) {
    const std::string r = ask("load-prototype", "path", outside);
    EXPECT_NE(r.find("outside the folders allowed"), std::string::npos) << r;
    EXPECT_NE(ask("start-session", "study", outside).find("outside the folders allowed"), std::string::npos);
  }
  for (const std::string& r : {ask("load-prototype", "path", out / "shadow"), ask("start-session", "study", out / "shadow")}) {
    EXPECT_NE(r.find("\"ok\": false"), std::string::npos) << r;
    EXPECT_NE(r.find((out / "shadow").string()), std::string::npos) << r;
    EXPECT_EQ(r.find("s3cr3t"), std::string::npos) << "the file's text came back: " << r;
    EXPECT_EQ(r.find("root"), std::string::npos) << r;
  }
  EXPECT_NE(request(ctl, R"({"cmd":"status","cmd":"shutdown"})").find(R"(duplicate key \"cmd\")"), std::string::npos);
  std::ifstream in(std::string(IMP_TEST_CONFIG_DIR) + "/studies/oven-usability.yaml");
  std::string study(std::istreambuf_iterator<char>(in), {});
  const auto at = study.find("success: '");
  ASSERT_NE(at, std::string::npos);
  study.insert(at + 10, std::string(20000, '(') + "mode == 1" + std::string(20000, ')') + " or ");
  std::ofstream(out / "deep.yaml") << study;
  const std::string deep = ask("start-session", "study", out / "deep.yaml");
  EXPECT_NE(deep.find("\"ok\": false"), std::string::npos) << deep;
  EXPECT_NE(daemonLog().find("nested deeper than"), std::string::npos) << daemonLog();
  const std::string status = request(ctl, R"({"cmd": "status"})");
  EXPECT_NE(status.find("\"state\": \"running\""), std::string::npos) << "still serving: " << status;
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

// A study session through the control socket (issue 16): start-session with a study and a
// group, the operator's next-task, mark, answer and stop-session, all on the timeline; a
// re-exported FMU is picked up at the next session start (a reload first), never mid-session.
TEST_F(DaemonTest, StudySessionsRunTheirTasksAndPickUpAReexportedModelBetweenParticipants) {
  const std::string cfg = IMP_TEST_CONFIG_DIR;
  fs::copy_file(std::string(IMP_BINARY_DIR) + "/fmus/oven.fmu", dir_ / "oven.fmu");
  std::ifstream proto(cfg + "/prototypes/oven.yaml");
  std::ofstream(dir_ / "oven.yaml") << std::string(std::istreambuf_iterator<char>(proto), {});  // its FMU beside it
  std::ofstream(dir_ / "run.yaml") << "rig: !include " << cfg << "/sim/rig-study.yaml\n"
                                   << "board: !include " << cfg << "/boards/hot-mixer-desk.yaml\n"
                                   << "prototype: !include " << (dir_ / "oven.yaml").string() << "\n"
                                   << "scenario: !include " << cfg << "/sim/scenarios/oven-demo.yaml\nrender: {enabled: false}\n"
                                   << "session: {study: " << cfg << "/studies/oven-usability.yaml}\n";
  start({.config = (dir_ / "run.yaml").string()});
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_ << daemonLog();
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  const std::string noGroup = request(ctl, R"({"cmd": "start-session", "name": "A01"})");
  EXPECT_NE(noGroup.find("with a study needs"), std::string::npos) << noGroup;
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": "A01", "group": "Z"})").find("not one of the study's"),
            std::string::npos);
  const std::string started = request(ctl, R"({"cmd": "start-session", "name": "A01", "group": "A"})");
  ASSERT_NE(started.find("\"ok\": true"), std::string::npos) << started;
  EXPECT_NE(started.find("\"model_reloaded\": false"), std::string::npos) << started;
  EXPECT_NE(request(ctl, R"({"cmd": "reload"})").find("stop it first"), std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "next-task"})").find("\"ok\": true"), std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "mark", "note": "looks for the start button"})").find("\"ok\": true"), std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "answer", "questionnaire": "satisfaction", "item": "easiness"})")
                .find(R"(answer: \"value\": missing)"),
            std::string::npos);
  // Issue 30: checked against the study before "queued" - the scale, the ids.
  for (const char* bad : {R"("questionnaire": "satisfaction", "item": "easiness", "value": 99)",
                          R"("questionnaire": "satisfaction", "item": "easiness", "value": -1e308)",
                          R"("questionnaire": "nosuch", "item": "easiness", "value": 3)",
                          R"("questionnaire": "satisfaction", "item": "nosuch", "value": 3)"}) {
    const std::string r = request(ctl, std::string(R"({"cmd": "answer", )") + bad + "}");
    EXPECT_NE(r.find("\"ok\": false"), std::string::npos) << bad << ": " << r;
  }
  EXPECT_NE(request(ctl, R"({"cmd": "answer", "questionnaire": "satisfaction", "item": "easiness", "value": 4})")
                .find("\"queued\""),
            std::string::npos);
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(400)));
  // Re-exported mid-session: this session goes on with the model it started with.
  fs::copy_file(std::string(IMP_BINARY_DIR) + "/fmus/oven.fmu", dir_ / "oven.fmu.new");
  fs::rename(dir_ / "oven.fmu.new", dir_ / "oven.fmu");
  const std::string stopped = request(ctl, R"({"cmd": "stop-session"})");
  ASSERT_NE(stopped.find("\"ok\": true"), std::string::npos) << stopped << daemonLog();
  EXPECT_NE(stopped.find("aborted"), std::string::npos) << "the running task ends as aborted: " << stopped;
  const fs::path session = dir_ / "out" / "studies" / "oven-usability" / "sessions" / "A01";
  std::ifstream in(session / "timeline.jsonl");
  std::vector<std::string> kinds;
  for (std::string line; std::getline(in, line);) {
    auto j = imp::json::parseJson(line, "timeline");
    ASSERT_TRUE(j) << line;
    kinds.push_back((*j)["kind"].get<std::string>());
  }
  for (const char* k : {"session_start", "operator", "task_start", "mark", "task_end", "session_end"})
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), k), kinds.end()) << k;
  EXPECT_TRUE(fs::exists(session / "session.json"));
  EXPECT_TRUE(fs::exists(session / "left.mp4")) << "the session's video, H.264 in MP4 by default";

  seen_.clear();
  const std::string next = request(ctl, R"({"cmd": "start-session", "name": "A02", "group": "A"})");
  EXPECT_NE(next.find("\"model_reloaded\": true"), std::string::npos) << next;
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;  // the reload that loads the new model
  EXPECT_NE(request(ctl, R"({"cmd": "stop-session"})").find("\"ok\": true"), std::string::npos);
  close(ctl);
  EXPECT_EQ(stop(), 0);
  EXPECT_TRUE(fs::exists(session.parent_path() / "A02" / "timeline.jsonl")) << "started on the reloaded pipeline";
}

}  // namespace
