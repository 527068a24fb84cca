// The session's task runner and its timeline (issue 16 part 3): tasks end by their
// success condition only on states that saw their reset, by time limit or by the
// operator; errors are the presses the task names; every line is on one ordered
// timeline that a killed session leaves readable.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <opencv2/videoio.hpp>

#include "runtime/core/file_watch.hpp"
#include "runtime/core/json.hpp"
#include "runtime/study/session.hpp"
#include "runtime/study/session_start.hpp"
#include "runtime/media/video_reader.hpp"
#include "runtime/study/session_video.hpp"
#include "runtime/study/timeline_compare.hpp"
#include "tests/scratch_dir.hpp"

namespace imp::study {
namespace {

namespace fs = std::filesystem;

std::string freshDir(const std::string& name) { return test::scratchDir("imp_study_" + name).string(); }

std::vector<json::Json> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<json::Json> lines;
  for (std::string line; std::getline(in, line);) {
    auto j = json::parseJson(line, path);
    EXPECT_TRUE(j.has_value()) << line;
    if (j) lines.push_back(*j);
  }
  return lines;
}

std::vector<json::Json> ofKind(const std::vector<json::Json>& lines, const std::string& kind) {
  std::vector<json::Json> out;
  for (const auto& l : lines)
    if (l["kind"] == kind) out.push_back(l);
  return out;
}

OperatorCommand cmd(std::string name, std::string note = "") {
  OperatorCommand c;
  c.cmd = std::move(name);
  c.note = std::move(note);
  return c;
}

OperatorCommand answer(std::string questionnaire, std::string item, double value) {
  OperatorCommand c = cmd("answer");
  c.questionnaire = std::move(questionnaire);
  c.item = std::move(item);
  c.value = value;
  return c;
}

interaction::InteractionEvent press(const char* control, std::uint64_t seq) {
  interaction::InteractionEvent e;
  e.type = interaction::InteractionEvent::Type::ButtonPressed;
  std::snprintf(e.control.data(), e.control.size(), "%s", control);
  e.sequence = seq;
  return e;
}

// A grill task: "mode == 2 and function == 2", reset by stop, stop; presses other
// than grill and start are errors.
SessionSetup grillStudy(double limitS = 0) {
  SessionTask t;
  t.id = "grill";
  t.instruction = "Grill the toast";
  t.resetEvents = {"stop", "stop"};
  t.success = [](const StateLookup& s) -> Result<bool> {
    auto mode = s("mode"), fn = s("function");
    if (!mode || !fn) return fail(ErrorCode::NotFound, "no mode/function");
    return *mode == 2 && *fn == 2;
  };
  t.watchedStates = {"mode", "function"};
  t.timeLimitS = limitS;
  t.isError = [](std::string_view c) { return c != "grill" && c != "start"; };
  SessionSetup s{"oven", "A01", "A", "oven.yaml", "oven.fmu", "run.yaml", {t, t}, {{"mode", {{0, "idle"}, {2, "cooking"}}}}};
  s.tasks[1].id = "grill2";
  return s;
}

struct Rig {
  std::vector<std::string> names{"mode", "function", "cavity_temperature"};
  behavior::StateSnapshot state;
  std::vector<std::string> sent;
  std::uint64_t seq = 0;
  ModelSender sender() {
    return [this](std::string_view e) -> Result<std::uint64_t> {
      sent.emplace_back(e);
      return ++seq;
    };
  }
  SessionFrame frame(double t, std::uint64_t i, std::span<const interaction::InteractionEvent> events = {}) {
    SessionFrame f;
    f.timeS = t;
    f.frame = i;
    f.events = events;
    f.state = &state;
    f.stateNames = &names;
    f.trackingMode = "stereo";
    return f;
  }
};

TEST(StudySession, SuccessEndsTheTaskOnlyOnAStateThatSawTheReset) {
  const std::string dir = freshDir("success");
  Rig rig;
  rig.state = {1, 0.0, 0, 0, {2, 2, 21.5}};  // already "cooking grill" from before: must not count
  auto s = StudySession::begin(dir + "/timeline.jsonl", grillStudy(), 10.0, 300);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_TRUE(s->apply(cmd("next-task"), rig.frame(11.0, 330), rig.sender()));
  EXPECT_EQ(rig.sent, (std::vector<std::string>{"stop", "stop"}));
  ASSERT_TRUE(s->observe(rig.frame(11.1, 333)));
  EXPECT_TRUE(s->taskRunning()) << "the old state predates the reset";
  ASSERT_TRUE(s->progress());
  EXPECT_EQ(s->progress()->successNow, "waiting") << "the console must not say 'yes' on the last task's state";
  rig.state = {2, 0.01, 0, 2, {0, 0, 21.5}};  // the reset applied: idle
  ASSERT_TRUE(s->observe(rig.frame(11.5, 345)));
  ASSERT_TRUE(s->progress());
  EXPECT_EQ(s->progress()->task, "grill");
  EXPECT_EQ(s->progress()->successNow, "no");
  EXPECT_NEAR(s->progress()->elapsedS, 0.5, 1e-9);
  const std::vector<std::pair<std::string, double>> idle{{"mode", 0}, {"function", 0}};
  EXPECT_EQ(s->progress()->watched, idle) << "the states the condition reads, as the model has them now";
  const std::array<interaction::InteractionEvent, 1> wrong{press("microwave", 1)};
  ASSERT_TRUE(s->observe(rig.frame(12.0, 360, wrong)));
  EXPECT_EQ(s->progress()->errors, 1);
  rig.state = {3, 0.02, 0, 3, {2, 2, 22.0}};
  ASSERT_TRUE(s->observe(rig.frame(14.5, 435)));
  EXPECT_FALSE(s->taskRunning());
  EXPECT_FALSE(s->progress()) << "no task runs: nothing to judge";
  ASSERT_EQ(s->results().size(), 1u);
  EXPECT_EQ(s->results()[0].outcome, "success");
  EXPECT_NEAR(s->results()[0].timeS, 3.5, 1e-9);
  EXPECT_EQ(s->results()[0].errors, 1);
  ASSERT_TRUE(s->end("complete", rig.frame(15.0, 450)));

  const auto lines = readLines(dir + "/timeline.jsonl");
  ASSERT_FALSE(lines.empty());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["seq"], i + 1);
    if (i > 0) {
      EXPECT_GE(lines[i]["t"].get<double>(), lines[i - 1]["t"].get<double>());
    }
  }
  EXPECT_EQ(lines.front()["kind"], "session_start");
  EXPECT_EQ(lines.front()["participant"], "A01");
  EXPECT_EQ(lines.back()["kind"], "session_end");
  const auto end = ofKind(lines, "task_end");
  ASSERT_EQ(end.size(), 1u);
  EXPECT_EQ(end[0]["time_s"], 3.5);
  EXPECT_EQ(end[0]["t"], 4.5);  // session clock: from the session's first frame at 10 s
  EXPECT_EQ(ofKind(lines, "error").size(), 1u);
  EXPECT_EQ(ofKind(lines, "error")[0]["control"], "microwave");
  const auto states = ofKind(lines, "state");
  bool labelled = false;
  for (const auto& l : states) labelled |= l["name"] == "mode" && l.value("label", "") == "cooking";
  EXPECT_TRUE(labelled);
  EXPECT_EQ(ofKind(lines, "tracking").size(), 1u);
}

TEST(StudySession, TimeLimitAbortNextTaskAndMarks) {
  const std::string dir = freshDir("limits");
  Rig rig;
  rig.state = {1, 0, 0, 0, {0, 0, 20}};
  auto s = StudySession::begin(dir + "/timeline.jsonl", grillStudy(5.0), 0.0, 0);
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->apply(cmd("next-task"), rig.frame(1.0, 30), rig.sender()));
  ASSERT_TRUE(s->apply(cmd("mark", "participant asks for help"), rig.frame(2.0, 60), rig.sender()));
  ASSERT_TRUE(s->observe(rig.frame(5.9, 177)));
  EXPECT_TRUE(s->taskRunning());
  ASSERT_TRUE(s->observe(rig.frame(6.0, 180)));
  EXPECT_FALSE(s->taskRunning());
  EXPECT_EQ(s->results().back().outcome, "timeout");
  EXPECT_FALSE(s->apply(cmd("abort-task"), rig.frame(6.1, 183), rig.sender())) << "nothing runs";
  ASSERT_TRUE(s->apply(cmd("next-task"), rig.frame(7.0, 210), rig.sender()));
  ASSERT_TRUE(s->apply(cmd("abort-task"), rig.frame(8.0, 240), rig.sender()));
  EXPECT_EQ(s->results().back().outcome, "aborted");
  EXPECT_FALSE(s->apply(cmd("next-task"), rig.frame(9.0, 270), rig.sender())) << "both tasks are done";
  EXPECT_FALSE(s->apply(cmd("dance"), rig.frame(9.0, 270), rig.sender()));
  ASSERT_TRUE(s->apply(answer("satisfaction", "easiness", 4), rig.frame(9.5, 285), rig.sender()));
  ASSERT_TRUE(s->end("complete", rig.frame(10.0, 300)));
  const auto lines = readLines(dir + "/timeline.jsonl");
  EXPECT_EQ(ofKind(lines, "mark")[0]["note"], "participant asks for help");
  EXPECT_EQ(ofKind(lines, "answer")[0]["value"], 4);
  EXPECT_EQ(ofKind(lines, "task_start").size(), 2u);
  EXPECT_EQ(ofKind(lines, "task_end").size(), 2u);
}

// Issue 28: a typed mark carries its type's label and severity and the task it fell in; a
// correction of its note is a line of its own, and the mark's line is never rewritten.
TEST(StudySession, TypedMarksAndTheirCorrections) {
  const std::string dir = freshDir("marks");
  Rig rig;
  rig.state = {1, 0, 0, 0, {0, 0, 20}};
  SessionSetup setup = grillStudy();
  setup.markers = {{"slip", "Slip", "#e0a030", 2}, {"help", "Calls for help", "#d04040", 3}};
  auto s = StudySession::begin(dir + "/timeline.jsonl", setup, 0.0, 0);
  ASSERT_TRUE(s);
  OperatorCommand outside = cmd("mark", "before any task");
  outside.mark = 0;
  ASSERT_TRUE(s->apply(outside, rig.frame(0.5, 15), rig.sender()));
  ASSERT_TRUE(s->apply(cmd("next-task"), rig.frame(1.0, 30), rig.sender()));
  OperatorCommand slip = cmd("mark", "pressed light");
  slip.type = "slip", slip.mark = 1;
  ASSERT_TRUE(s->apply(slip, rig.frame(2.0, 60), rig.sender()));
  OperatorCommand fix = cmd("edit-mark", "pressed light twice");
  fix.mark = 1;
  ASSERT_TRUE(s->apply(fix, rig.frame(3.0, 90), rig.sender()));
  ASSERT_TRUE(s->end("complete", rig.frame(4.0, 120)));
  const auto lines = readLines(dir + "/timeline.jsonl");
  const auto marks = ofKind(lines, "mark");
  ASSERT_EQ(marks.size(), 2u);
  EXPECT_EQ(marks[0]["mark"], 0);
  EXPECT_TRUE(marks[0]["task"].is_null());
  EXPECT_FALSE(marks[0].contains("type"));
  EXPECT_EQ(marks[1]["mark"], 1);
  EXPECT_EQ(marks[1]["type"], "slip");
  EXPECT_EQ(marks[1]["label"], "Slip");
  EXPECT_EQ(marks[1]["severity"], 2);
  EXPECT_EQ(marks[1]["task"], "grill");
  EXPECT_EQ(marks[1]["note"], "pressed light") << "the mark's line stays as written";
  const auto notes = ofKind(lines, "mark_note");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0]["mark"], 1);
  EXPECT_EQ(notes[0]["note"], "pressed light twice");
  EXPECT_GT(notes[0]["seq"].get<int>(), marks[1]["seq"].get<int>());
}

// Commands arriving from another thread while frames go on: the timeline stays one
// ordered sequence (seq without gaps, time never backwards), whatever the load.
TEST(StudySession, TimelineStaysOrderedUnderLoad) {
  const std::string dir = freshDir("load");
  Rig rig;
  rig.state = {1, 0, 0, 0, {0, 0, 20}};
  auto s = StudySession::begin(dir + "/timeline.jsonl", grillStudy(), 0.0, 0);
  ASSERT_TRUE(s);
  std::mutex m;
  std::vector<OperatorCommand> inbox;
  std::atomic<bool> done{false};
  std::thread op([&] {
    for (int i = 0; i < 500; ++i) {
      std::lock_guard lock(m);
      inbox.push_back(cmd("mark", "m" + std::to_string(i)));
    }
    done = true;
  });
  std::vector<interaction::InteractionEvent> events;
  for (std::uint64_t i = 0; i < 2000 || !done; ++i) {
    std::vector<OperatorCommand> take;
    {
      std::lock_guard lock(m);
      take.swap(inbox);
    }
    const double t = static_cast<double>(i) / 30.0;
    for (const auto& c : take) ASSERT_TRUE(s->apply(c, rig.frame(t, i), rig.sender()));
    events = {press("light", i + 1)};
    rig.state.values[2] = 20 + 0.01 * static_cast<double>(i);  // a continuous state: not logged each step
    ASSERT_TRUE(s->observe(rig.frame(t, i, events)));
  }
  op.join();
  ASSERT_TRUE(s->end("complete", rig.frame(100, 3000)));
  const auto lines = readLines(dir + "/timeline.jsonl");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    ASSERT_EQ(lines[i]["seq"], i + 1);
    ASSERT_GE(lines[i]["t"].get<double>(), lines[i - 1]["t"].get<double>());
    ASSERT_GE(lines[i]["frame"].get<std::uint64_t>(), lines[i - 1]["frame"].get<std::uint64_t>());
  }
  EXPECT_EQ(ofKind(lines, "mark").size(), 500u);
  EXPECT_GE(ofKind(lines, "user_event").size(), 2000u);
  EXPECT_LE(ofKind(lines, "state").size(), 3u) << "the cavity temperature changes every frame but is not watched";
}

TEST(Timeline, ContinuesAnExistingTimelinesNumbering) {
  const std::string dir = freshDir("continue");
  {
    auto t = Timeline::open(dir + "/t.jsonl");
    ASSERT_TRUE(t);
    ASSERT_TRUE(t->write(0, 0, "mark", {{"note", "a"}}));
    ASSERT_TRUE(t->write(1, 30, "mark", {{"note", "b"}}));
  }
  auto t = Timeline::open(dir + "/t.jsonl");
  ASSERT_TRUE(t);
  ASSERT_TRUE(t->write(2, 60, "mark", {{"note", "c"}}));
  const auto lines = readLines(dir + "/t.jsonl");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[2]["seq"], 3);
  EXPECT_EQ(lines[2]["note"], "c");
  EXPECT_EQ(lines[2]["wall"].get<std::string>().size(), 24u);
  EXPECT_FALSE(Timeline::open(dir + "/no/such/dir/t.jsonl")) << "names the path";
}

// The file size limit (RLIMIT_FSIZE) as the full disk: the kernel cuts a write short and
// then refuses with EFBIG, as it does with ENOSPC, and lifting it is the disk freed.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    std::signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &saved_);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() { setrlimit(RLIMIT_FSIZE, &saved_); }

 private:
  rlimit saved_{};
};

// Issue 30: on a full disk the timeline stopped with a torn line while every reply said ok.
// A failed write leaves no torn line, is told by failure() at once, and the next line that
// goes down after it is preceded by a write_failed line counting what was lost.
TEST(Timeline, AFailedWriteLeavesNoTornLineAndTheNextSaysWhatWasLost) {
  const std::string dir = freshDir("full");
  const std::string path = dir + "/t.jsonl";
  auto t = Timeline::open(path);
  ASSERT_TRUE(t);
  ASSERT_TRUE(t->write(0, 0, "mark", {{"note", "a"}}));
  {
    const FileSizeLimit full(static_cast<rlim_t>(fs::file_size(path) + 20));  // room for part of a line
    auto lost = t->write(1, 30, "mark", {{"note", "b"}});
    ASSERT_FALSE(lost);
    EXPECT_NE(lost.error().message.find(path + ": "), std::string::npos) << lost.error().message;
    ASSERT_TRUE(t->failure().has_value());
    auto again = t->write(2, 60, "mark", {{"note", "c"}});
    ASSERT_FALSE(again);
    EXPECT_NE(again.error().message.find("(2 timeline lines lost so far)"), std::string::npos) << again.error().message;
    EXPECT_EQ(t->lines(), 1u);
  }
  ASSERT_TRUE(t->write(3, 90, "mark", {{"note", "d"}}));
  EXPECT_FALSE(t->failure().has_value());
  const auto lines = readLines(path);  // every line parses: no torn one in the middle
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1]["kind"], "write_failed");
  EXPECT_EQ(lines[1]["lines_lost"], 2);
  EXPECT_EQ(lines[1]["seq"], 2);
  EXPECT_EQ(lines[2]["note"], "d");
  EXPECT_EQ(lines[2]["seq"], 3);
  // /dev/full: the failure is named as the disk being full.
  auto devFull = Timeline::open("/dev/full");
  ASSERT_TRUE(devFull);
  auto full = devFull->write(0, 0, "mark");
  ASSERT_FALSE(full);
  EXPECT_NE(full.error().message.find("the disk is full"), std::string::npos) << full.error().message;
}

// The session goes on while its lines are lost: the task's time limit still ends it, its
// result is kept for session.json, and writeFailure() says why.
TEST(StudySession, ATimelineThatFailsLosesNoResult) {
  const std::string dir = freshDir("full_session");
  Rig rig;
  auto s = StudySession::begin(dir + "/timeline.jsonl", grillStudy(5.0), 0.0, 0);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_TRUE(s->apply(cmd("next-task"), rig.frame(1.0, 30), rig.sender()));
  {
    const FileSizeLimit full(static_cast<rlim_t>(fs::file_size(dir + "/timeline.jsonl")));
    EXPECT_FALSE(s->apply(cmd("mark", "lost"), rig.frame(2.0, 60), rig.sender()));
    EXPECT_TRUE(s->writeFailure().has_value());
    EXPECT_FALSE(s->observe(rig.frame(7.0, 210)));
  }
  ASSERT_EQ(s->results().size(), 1u);
  EXPECT_EQ(s->results()[0].outcome, "timeout");
  ASSERT_TRUE(s->end("complete", rig.frame(8.0, 240)));
  EXPECT_FALSE(s->writeFailure().has_value());
  const auto lines = readLines(dir + "/timeline.jsonl");
  EXPECT_EQ(ofKind(lines, "write_failed").size(), 1u);
  EXPECT_EQ(ofKind(lines, "session_end").size(), 1u);
}

// Each codec: one file per eye holding every frame offered that was not counted as
// dropped (written = presented - dropped), decodable by FFmpeg (WebM) or OpenCV (AVI).
// Issue 30, hostile pass 3, case 24: a link planted as OUT/studies/<study>/sessions/P27 took
// the daemon's session (timeline, videos, session.json) into the link's target. The session
// folder is made without following a link: one there, or higher up under --out, is refused
// naming it, and nothing is written through it.
TEST(SessionStart, ALinkOnTheWayToTheSessionFolderIsRefusedNotFollowed) {
  const fs::path out = fs::temp_directory_path() / ("imp_session_link_" + std::to_string(::getpid()));
  const fs::path outside = out.string() + "_outside";
  fs::remove_all(out);
  fs::remove_all(outside);
  fs::create_directories(out / "studies/oven-usability/sessions");
  fs::create_directories(outside);
  fs::create_directory_symlink(outside, out / "studies/oven-usability/sessions/P27");
  SessionConfig c;
  c.studyFile = std::string(IMP_TEST_CONFIG_DIR) + "/studies/oven-usability.yaml";
  c.participant = "P27";
  c.group = "A";
  c.video = false;
  c.where = "start-session";
  auto a = startSession(c, "run.yaml", out.string(), nullptr, {});
  ASSERT_FALSE(a);
  EXPECT_EQ(a.error().message, "start-session: the session folder: " + out.string() +
                                   "/studies/oven-usability/sessions/P27: is a link; a folder the station writes "
                                   "into is never reached through one");
  fs::remove(out / "studies/oven-usability/sessions/P27");
  fs::remove_all(out / "studies");
  fs::create_directory_symlink(outside, out / "studies");
  a = startSession(c, "run.yaml", out.string(), nullptr, {});
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find(out.string() + "/studies: is a link"), std::string::npos) << a.error().message;
  EXPECT_TRUE(fs::is_empty(outside));
  fs::remove(out / "studies");
  a = startSession(c, "run.yaml", out.string(), nullptr, {});
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_TRUE(fs::is_directory(out / "studies/oven-usability/sessions/P27"));
  fs::remove_all(out);
  fs::remove_all(outside);
}

TEST(SessionVideo, WritesOnePlayableVideoPerEye) {
  for (media::VideoCodec codec : {media::VideoCodec::Vp8, media::VideoCodec::Mjpeg}) {
    const std::string dir = freshDir(std::string("video_") + media::toString(codec));
    cv::Mat left(120, 160, CV_8UC4, cv::Scalar(0, 0, 255, 255)), right(120, 160, CV_8UC4, cv::Scalar(255, 0, 0, 255));
    media::VideoSettings settings;
    settings.codec = codec;
    SessionVideo video(dir, settings, 160, 120);
    for (int i = 0; i < 12; ++i) {
      PresentedFrame f;
      f.left = ImageView{left.cols, left.rows, left.step, PixelFormat::Rgba8, left.data};
      f.right = ImageView{right.cols, right.rows, right.step, PixelFormat::Rgba8, right.data};
      f.presentedNs = 1'000'000'000 + i * 33'000'000;
      f.lostBefore = i == 5 ? 2 : 0;  // two frames the read-back never delivered
      video.offer(f);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const VideoStats st = video.close();
    EXPECT_TRUE(st.error.empty()) << st.error;
    EXPECT_EQ(st.presented, 14u);
    EXPECT_EQ(st.written + st.dropped, st.presented);
    EXPECT_GE(st.dropped, 2u);
    EXPECT_GT(st.written, 0u);
    EXPECT_GT(st.bytes, 0u);
    for (const char* eye : {"left", "right"}) {
      const std::string file = dir + "/" + media::streamFileName(codec, eye);
      std::uint64_t n = 0;
      if (codec == media::VideoCodec::Mjpeg) {
        cv::VideoCapture in(file, cv::CAP_OPENCV_MJPEG);
        ASSERT_TRUE(in.isOpened()) << file;
        for (cv::Mat frame; in.read(frame);) ++n;
      } else {
        auto decoded = media::decodeVideo(file, false);
        ASSERT_TRUE(decoded) << decoded.error().message;
        n = decoded->timesS.size();
      }
      EXPECT_EQ(n, st.written) << file;
    }
  }
}

// A re-exported FMU: written in place or renamed over the old one. Either is seen at
// the next look, once; a file beside it is not.
TEST(FileWatch, SeesAReexportedModelOnce) {
  const std::string dir = freshDir("watch");
  std::ofstream(dir + "/oven.fmu") << "v1";
  auto w = FileWatch::watch(dir + "/oven.fmu");
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_FALSE(w->changed());
  std::ofstream(dir + "/other.fmu") << "x";
  EXPECT_FALSE(w->changed());
  std::ofstream(dir + "/oven.fmu") << "v2";
  EXPECT_TRUE(w->changed());
  EXPECT_FALSE(w->changed());
  std::ofstream(dir + "/oven.fmu.tmp") << "v3";
  fs::rename(dir + "/oven.fmu.tmp", dir + "/oven.fmu");
  EXPECT_TRUE(w->changed());
  EXPECT_FALSE(FileWatch::watch(dir + "/no/such/oven.fmu"));
}

// A replay reproduces a timeline when its user events and what the session made of them
// agree, each in order; a task ending a frame after the release instead of before is the
// model's own clock, not a difference; another outcome is.
TEST(TimelineCompare, ComparesEventsAndTasksEachInOrder) {
  auto line = [](int seq, const char* kind, json::Json more) {
    more["seq"] = seq;
    more["kind"] = kind;
    return more;
  };
  const std::vector<json::Json> recorded{
      line(1, "task_start", {{"task", "t1"}}), line(2, "user_event", {{"control", "start"}, {"type", "press"}}),
      line(3, "task_end", {{"task", "t1"}, {"outcome", "success"}, {"errors", 0}, {"time_s", 4.0}}),
      line(4, "user_event", {{"control", "start"}, {"type", "release"}})};
  std::vector<json::Json> replayed{recorded[0], recorded[1], recorded[3], recorded[2]};
  replayed[3]["time_s"] = 4.1;
  const TimelineComparison same = compareTimelines(recorded, replayed);
  EXPECT_TRUE(same.same) << same.firstDifference;
  EXPECT_NEAR(same.maxTaskTimeDiffS, 0.1, 1e-9);
  replayed[3]["outcome"] = "timeout";
  const TimelineComparison differs = compareTimelines(recorded, replayed);
  EXPECT_FALSE(differs.same);
  EXPECT_NE(differs.firstDifference.find("task_end t1 timeout"), std::string::npos) << differs.firstDifference;
  replayed.pop_back();
  EXPECT_NE(compareTimelines(recorded, replayed).firstDifference.find("(nothing more)"), std::string::npos);
}

}  // namespace
}  // namespace imp::study
