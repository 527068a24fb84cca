// The FMI 2.0 host against the rules of the standard, with a test FMU of our own
// (tests/fmus/conformance.c): Discard, the Error/Fatal call sequences, stop times off the step
// grid, percent-encoded resource URIs, corrupt archives, variability, Strings, integer ranges,
// non-finite times and `--output -`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "runtime/behavior/fmu_behavior.hpp"
#include "runtime/behavior/fmu_simulation.hpp"
#include "runtime/core/behavior_config.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "tests/run_imp.hpp"

namespace fs = std::filesystem;
using namespace imp::behavior;
using imp::test::runImp;

namespace {

std::string fmuPath(const std::string& id) { return std::string(IMP_BINARY_DIR) + "/fmus/" + id + ".fmu"; }
const std::string kConformanceFmu = fmuPath("conformance");

// One CSV record, quotes as RFC 4180 writes them.
std::vector<std::string> csvRecord(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted && c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
      out.back() += '"';
      ++k;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string raw;
  std::size_t col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    ADD_FAILURE() << "no column " << name << " in\n" << raw;
    return 0;
  }
  double at(std::size_t row, const std::string& name) const { return std::stod(rows.at(row).at(col(name))); }
  std::string text(std::size_t row, const std::string& name) const { return rows.at(row).at(col(name)); }
};

Csv parseCsv(const std::string& text) {
  Csv csv;
  csv.raw = text;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("imp fmu run:", 0) == 0) continue;  // stderr lines, when both are captured
    if (csv.header.empty()) csv.header = csvRecord(line);
    else csv.rows.push_back(csvRecord(line));
  }
  return csv;
}

// A private folder per test: the CSV, a trace, a TMPDIR whose emptiness can be checked.
class FmiConformance : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("imp_fmi_" + std::to_string(::getpid()) + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    ::unsetenv("IMP_TEST_FMU_TRACE");
    fs::remove_all(dir_);
  }

  // `imp fmu run` writing its CSV to a file; the CSV and the run's messages.
  struct Run {
    int exitCode;
    std::string messages;
    Csv csv;
  };
  Run run(const std::string& args, const std::string& fmu = kConformanceFmu) {
    const std::string out = (dir_ / "out.csv").string();
    fs::remove(out);
    auto r = runImp("fmu run " + fmu + " " + args + " --output " + out);
    std::ifstream in(out);
    std::stringstream text;
    text << in.rdbuf();
    return {r.exitCode, r.output, parseCsv(text.str())};
  }

  // `imp fmu run ARGS` refused with `code`, saying `why`, before a row is written.
  void expectRefused(const std::string& args, const std::string& why, int code = 2, const std::string& fmu = kConformanceFmu) {
    auto r = run(args, fmu);
    EXPECT_EQ(r.exitCode, code) << args << "\n" << r.messages;
    EXPECT_NE(r.messages.find(why), std::string::npos) << args << "\n" << r.messages;
    EXPECT_TRUE(r.csv.rows.empty()) << args << ": nothing run\n" << r.csv.raw;
  }

  std::vector<std::string> callsAroundAFault(const std::string& param, FmuPhase phase, const std::string& why);

  std::string trace(const std::string& name = "trace.txt") {
    const std::string p = (dir_ / name).string();
    ::setenv("IMP_TEST_FMU_TRACE", p.c_str(), 1);
    return p;
  }
  static std::vector<std::string> lines(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }

  fs::path dir_;
};

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// --- fmi2Discard -------------------------------------------------------------------------------

TEST_F(FmiConformance, ADiscardThatTerminatesEndsTheRunCleanlyAtTheLastSuccessfulTime) {
  auto r = run("--stop-time 1 --step 0.1 --set discard_at=0.55");
  ASSERT_EQ(r.exitCode, 0) << r.messages;
  ASSERT_EQ(r.csv.rows.size(), 7u) << "0 .. 0.5, then the last successful time\n" << r.csv.raw;
  EXPECT_EQ(r.csv.text(5, "time"), "0.5");
  EXPECT_EQ(r.csv.text(6, "time"), "0.55") << "the last row is not lost";
  EXPECT_NEAR(r.csv.at(6, "y"), 0.55, 1e-12);
  EXPECT_NE(r.messages.find("stopped at t = 0.55 s, before the stop time 1 s"), std::string::npos) << r.messages;
  EXPECT_NE(r.messages.find("fmi2Terminated is true"), std::string::npos) << r.messages;
}

TEST_F(FmiConformance, ADiscardThatDoesNotTerminateIsReportedWithItsLastRow) {
  auto r = run("--stop-time 1 --step 0.1 --set discard_at=0.55 --set terminate_on_discard=false");
  EXPECT_EQ(r.exitCode, 1) << r.messages;
  EXPECT_NE(r.messages.find("fmi2DoStep(t=0.5, h=0.1) returned fmi2Discard"), std::string::npos) << r.messages;
  EXPECT_NE(r.messages.find("does not ask to end"), std::string::npos) << r.messages;
  EXPECT_NE(r.messages.find("the model stops at t=0.55"), std::string::npos) << "the FMU's own word\n" << r.messages;
  ASSERT_EQ(r.csv.rows.size(), 7u) << r.csv.raw;
  EXPECT_EQ(r.csv.text(6, "time"), "0.55");
}

TEST_F(FmiConformance, ADiscardFromAnFmuWithoutStatusFunctionsIsReportedWithoutGuessing) {
  auto r = run("--stop-time 1 --step 0.1 --set discard_at=0.55", fmuPath("conformance_nostatus"));
  EXPECT_EQ(r.exitCode, 1) << r.messages;
  EXPECT_NE(r.messages.find("does not export fmi2GetBooleanStatus"), std::string::npos) << r.messages;
  EXPECT_NE(r.messages.find("somewhere after t=0.5"), std::string::npos) << r.messages;
  ASSERT_EQ(r.csv.rows.size(), 6u) << "no row for a time the FMU cannot name\n" << r.csv.raw;
  EXPECT_EQ(r.csv.text(5, "time"), "0.5");
}

imp::Result<BehaviorConfig> behaviorConfig(const std::string& extra) {
  auto node = imp::config::parseYaml("behavior:\n  fmu: " + kConformanceFmu + "\n  step: 0.01\n  events:\n" + extra,
                                     "test:conformance.yaml");
  if (!node) return std::unexpected(node.error());
  return parseBehaviorConfig(**node->at("behavior"));
}

Health waitWhileRunning(Behavior& b) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (b.health().state == HealthState::Running && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  return b.health();
}

TEST_F(FmiConformance, InTheRuntimeADiscardMarksTheModelStoppedWithTheReasonNotFailed) {
  for (const bool terminates : {true, false}) {
    auto cfg = behaviorConfig("    discard: {variable: discard_at, mode: set}\n"
                              "    terminates: {variable: terminate_on_discard, mode: set}\n");
    ASSERT_TRUE(cfg) << cfg.error().message;
    auto created = FmuBehavior::create(*cfg);
    ASSERT_TRUE(created) << created.error().message;
    FmuBehavior& b = **created;
    ASSERT_TRUE(b.send("terminates", terminates ? 1.0 : 0.0));
    ASSERT_TRUE(b.send("discard", 0.055));
    ASSERT_TRUE(b.start());
    const Health h = waitWhileRunning(b);
    EXPECT_EQ(h.state, HealthState::Stopped) << h.reason;
    const std::string expect = terminates ? "the FMU ended the simulation at t=0.055" : "the FMU got only to t=0.055";
    EXPECT_NE(h.reason.find(expect), std::string::npos) << h.reason;
    StateSnapshot s;
    ASSERT_TRUE(b.latest(s));
    EXPECT_NEAR(s.simTime, 0.055, 1e-12) << "the state at the last successful time is published";
    EXPECT_NEAR(s.values[*b.stateIndex("y")], 0.055, 1e-9);
    auto after = b.send("discard", 1.0);
    ASSERT_FALSE(after) << "no event is queued for a model that has ended";
    EXPECT_NE(after.error().message.find("behaviour stopped"), std::string::npos) << after.error().message;
    b.stop();
    EXPECT_EQ(b.health().state, HealthState::Stopped);
    EXPECT_EQ(b.health().reason, h.reason) << "stop() keeps the reason";
    EXPECT_FALSE(b.start()) << "an ended model does not start again";
  }
}

// --- call sequences after fmi2Error and fmi2Fatal ----------------------------------------------

std::unique_ptr<FmuSimulation> openWith(const std::vector<std::pair<std::string, std::string>>& texts) {
  FmuOptions o;
  o.initialTexts = texts;
  auto sim = FmuSimulation::open(kConformanceFmu, o);
  EXPECT_TRUE(sim) << (sim ? "" : sim.error().message);
  return sim ? std::move(*sim) : nullptr;
}

// The calls the FMU saw when `param` (error_at, fatal_at) = 0.25 fails the step to 0.3: the host
// reports it as `why` says, is then in `phase`, and refuses any further Get or DoStep itself.
std::vector<std::string> FmiConformance::callsAroundAFault(const std::string& param, FmuPhase phase,
                                                           const std::string& why) {
  const std::string t = trace();
  {
    auto sim = openWith({{param, "0.25"}});
    if (!sim) return {};
    std::string failed;
    for (int k = 0; k < 10 && failed.empty(); ++k)
      if (auto s = sim->step(0.1); !s) failed = s.error().message;
    EXPECT_NE(failed.find(why), std::string::npos) << failed;
    EXPECT_EQ(sim->phase(), phase);
    auto get = sim->get("y");
    EXPECT_FALSE(get) << "no fmi2GetReal after " << why;
    const imp::Error refused = get ? imp::Error{} : get.error();
    EXPECT_EQ(refused.code, imp::ErrorCode::InvalidState) << refused.message;
    EXPECT_NE(refused.message.find("earlier (FMI 2.0 allows "), std::string::npos) << refused.message;
    EXPECT_FALSE(sim->step(0.1));
  }
  return lines(t);
}

TEST_F(FmiConformance, ACompleteRunEndsWithTerminateThenFreeInstance) {
  const std::string t = trace();
  {
    auto sim = openWith({});
    ASSERT_TRUE(sim);
    ASSERT_TRUE(sim->step(0.1));
  }
  EXPECT_EQ(lines(t), (std::vector<std::string>{"fmi2Instantiate fmi2OK", "fmi2SetupExperiment fmi2OK",
                                                "fmi2EnterInitializationMode fmi2OK", "fmi2ExitInitializationMode fmi2OK",
                                                "fmi2DoStep fmi2OK", "fmi2Terminate fmi2OK", "fmi2FreeInstance fmi2OK"}));
}

TEST_F(FmiConformance, AfterFmi2ErrorOnlyFreeInstanceIsCalled) {
  const auto calls = callsAroundAFault("error_at", FmuPhase::Error,
                                       "fmi2DoStep(t=0.2, h=0.1) returned fmi2Error: simulated fault at t=0.3");
  ASSERT_GE(calls.size(), 2u);
  EXPECT_EQ(calls[calls.size() - 2], "fmi2DoStep fmi2Error");
  EXPECT_EQ(calls.back(), "fmi2FreeInstance fmi2OK");
  EXPECT_FALSE(contains(calls, "fmi2Terminate fmi2OK")) << "fmi2Terminate is not allowed after fmi2Error";
}

TEST_F(FmiConformance, AfterFmi2FatalNothingIsCalledNotEvenFreeInstance) {
  const auto calls = callsAroundAFault("fatal_at", FmuPhase::Fatal,
                                       "fmi2DoStep(t=0.2, h=0.1) returned fmi2Fatal: simulated fatal fault at t=0.3");
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls.back(), "fmi2DoStep fmi2Fatal") << "the last call the FMU saw";
  auto cli = run("--stop-time 1 --step 0.1 --set fatal_at=0.25");
  EXPECT_EQ(cli.exitCode, 1) << cli.messages;
  EXPECT_NE(cli.messages.find("simulated fatal fault"), std::string::npos) << cli.messages;
  EXPECT_EQ(cli.csv.rows.size(), 3u) << "the rows before the fault are kept\n" << cli.csv.raw;
}

TEST_F(FmiConformance, AfterADiscardTheHostAsksTheStatusThenTerminatesAndFrees) {
  const std::string t = trace();
  {
    auto sim = openWith({{"discard_at", "0.15"}});
    ASSERT_TRUE(sim);
    ASSERT_TRUE(sim->step(0.1));
    auto end = sim->doStep(0.1);
    ASSERT_TRUE(end) << end.error().message;
    EXPECT_EQ(end->kind, StepEnd::Kind::Terminated);
    EXPECT_DOUBLE_EQ(sim->time(), 0.15);
    EXPECT_TRUE(sim->get("y")) << "fmi2Get* is allowed after a discarded step";
    auto again = sim->doStep(0.1);
    ASSERT_FALSE(again) << "but no further step";
    EXPECT_NE(again.error().message.find("discarded its last step"), std::string::npos) << again.error().message;
  }
  const auto calls = lines(t);
  ASSERT_GE(calls.size(), 5u);
  EXPECT_EQ(std::vector<std::string>(calls.end() - 5, calls.end()),
            (std::vector<std::string>{"fmi2DoStep fmi2Discard", "fmi2GetBooleanStatus fmi2OK",
                                      "fmi2GetRealStatus fmi2OK", "fmi2Terminate fmi2OK", "fmi2FreeInstance fmi2OK"}));
}

// --- stop times off the step grid -------------------------------------------------------------

std::vector<std::string> times(const Csv& csv) {
  std::vector<std::string> out;
  for (const auto& row : csv.rows) out.push_back(row.at(0));
  return out;
}

TEST_F(FmiConformance, AStopTimeOffTheGridEndsWithAShortLastStepNeverPastIt) {
  auto a = run("--stop-time 1 --step 0.4");
  ASSERT_EQ(a.exitCode, 0) << a.messages;
  EXPECT_EQ(times(a.csv), (std::vector<std::string>{"0", "0.4", "0.8", "1"})) << "0.2 last, not 1.2";
  EXPECT_NEAR(a.csv.at(3, "y"), 1.0, 1e-12);
  auto b = run("--stop-time 1 --step 0.3");
  ASSERT_EQ(b.exitCode, 0) << b.messages;
  EXPECT_EQ(times(b.csv), (std::vector<std::string>{"0", "0.3", "0.6", "0.9", "1"})) << "reaches 1, not 0.9";
  EXPECT_NEAR(b.csv.at(4, "y"), 1.0, 1e-12);
  auto short1 = run("--stop-time 0.05 --step 0.1");
  ASSERT_EQ(short1.exitCode, 0) << short1.messages;
  EXPECT_EQ(times(short1.csv), (std::vector<std::string>{"0", "0.05"}));
}

TEST_F(FmiConformance, PointsOnTheGridAreComputedNotSummed) {
  // 0.1 + 0.1 + 0.1 != 0.3: a summed grid would see a remainder and take a needless tiny step,
  // which a fixed-step FMU refuses.
  for (const char* id : {"conformance", "conformance_fixed"}) {
    auto r = run("--stop-time 0.3 --step 0.1", fmuPath(id));
    ASSERT_EQ(r.exitCode, 0) << id << "\n" << r.messages;
    EXPECT_EQ(times(r.csv), (std::vector<std::string>{"0", "0.1", "0.2", "0.3"})) << id;
    auto seven = run("--stop-time 0.7 --step 0.1", fmuPath(id));
    ASSERT_EQ(seven.exitCode, 0) << id << "\n" << seven.messages;
    ASSERT_EQ(seven.csv.rows.size(), 8u) << seven.csv.raw;
    EXPECT_EQ(seven.csv.rows.back().at(0), "0.7");
  }
}

TEST_F(FmiConformance, AFixedStepFmuOffTheGridIsRefusedBeforeItRuns) {
  expectRefused("--stop-time 1 --step 0.4",
                "the stop time 1 is not on the step grid (start 0 + k * 0.4), and the FMU cannot take a shorter last "
                "step (canHandleVariableCommunicationStepSize is not true)",
                2, fmuPath("conformance_fixed"));
}

TEST_F(FmiConformance, TheHostNeverStepsPastTheStopTimeItGaveTheFmu) {
  FmuOptions o;
  o.stopTime = 0.25;
  auto sim = FmuSimulation::open(kConformanceFmu, o);
  ASSERT_TRUE(sim) << sim.error().message;
  ASSERT_TRUE((*sim)->step(0.1));
  ASSERT_TRUE((*sim)->step(0.1));
  auto past = (*sim)->step(0.1);
  ASSERT_FALSE(past);
  EXPECT_NE(past.error().message.find("a step to t=0.3 would pass the stop time 0.25"), std::string::npos)
      << past.error().message;
  EXPECT_EQ((*sim)->phase(), FmuPhase::Stepping) << "refused by the host, not an FMU error";
  EXPECT_TRUE((*sim)->doStep(0.05, 0.25));
}

// --- resource URI --------------------------------------------------------------------------------

// `imp ARGS` with TMPDIR set for it alone, stdout and stderr together (a TMPDIR with a space
// or '#' would break runImp's own redirection).
imp::test::Outcome runImpWithTmp(const fs::path& tmp, const std::string& args) {
  const std::string cmd =
      "TMPDIR='" + tmp.string() + "' " + std::string(IMP_BINARY_DIR) + "/runtime/app/imp " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// TMPDIR steers where FMUs unpack: one with '%', ' ' and '#' in it (and "%41", which a URI
// reader would take for 'A' unless the '%' is encoded).
TEST_F(FmiConformance, AResourceFolderWithPercentSpaceAndHashReachesTheFmu) {
  const fs::path tmp = dir_ / "odd %41 dir #1";
  fs::create_directories(tmp);
  {
    const char* old = std::getenv("TMPDIR");
    const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
    ::setenv("TMPDIR", tmp.c_str(), 1);
    auto archive = FmuArchive::open(kConformanceFmu);
    if (saved) ::setenv("TMPDIR", saved->c_str(), 1);
    else ::unsetenv("TMPDIR");
    ASSERT_TRUE(archive) << archive.error().message;
    const std::string uri = (*archive)->resourceUri();
    EXPECT_EQ(uri.rfind("file:///", 0), 0u) << uri;
    EXPECT_NE(uri.find("/odd%20%2541%20dir%20%231/imp-fmu-"), std::string::npos) << uri;
    EXPECT_EQ(uri.back(), '/');
    auto sim = FmuSimulation::open(std::move(*archive), FmuOptions{});
    ASSERT_TRUE(sim) << sim.error().message;
    auto text = (*sim)->getString(**(*sim)->variable("resource_text"));
    ASSERT_TRUE(text) << text.error().message;
    EXPECT_EQ(*text, "hello from resources");
  }
  EXPECT_TRUE(fs::is_empty(tmp)) << "the unpack folder is removed";
  auto r = runImpWithTmp(tmp, "fmu run " + kConformanceFmu + " --stop-time 0.1 --step 0.1");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Csv csv = parseCsv(r.output);
  ASSERT_EQ(csv.rows.size(), 2u) << r.output;
  EXPECT_EQ(csv.text(1, "resource_text"), "hello from resources");
  EXPECT_TRUE(fs::is_empty(tmp));
}

// --- parameters by variability ------------------------------------------------------------------

TEST_F(FmiConformance, AFixedParameterIsSetOnlyBeforeInitialization) {
  expectRefused("--stop-time 1 --step 0.1 --set k=2@0.5",
                "--set 'k=2@0.5': variable 'k' (parameter, fixed Real) can be set only before initialization ends "
                "(FMI 2.0: a fixed parameter does not change while stepping); drop @0.5 to give it as a start value");

  auto start = run("--stop-time 1 --step 0.1 --set k=2");
  ASSERT_EQ(start.exitCode, 0) << start.messages;
  EXPECT_NEAR(start.csv.at(10, "y"), 2.0, 1e-12) << "as a start value it applies";
  auto tunable = run("--stop-time 1 --step 0.1 --set rate=3@0.5");
  ASSERT_EQ(tunable.exitCode, 0) << tunable.messages;
  EXPECT_NEAR(tunable.csv.at(10, "y"), 0.5 + 1.5, 1e-12) << "a tunable parameter changes mid-run";

  expectRefused("--set pi=3", "variable 'pi' (output, constant Real) is a constant: it is never set");
  expectRefused("--set twice_k=1", "variable 'twice_k' (calculatedParameter, fixed Real) is computed by the FMU: it is never set");
  expectRefused("--set y=1@0.5", "variable 'y' (output, continuous Real) is computed by the FMU, not an input or parameter");
}

TEST_F(FmiConformance, TheApiAndTheRuntimeKeepTheSameRules) {
  auto sim = openWith({{"k", "2"}});
  ASSERT_TRUE(sim);
  auto k = sim->set(**sim->variable("k"), 3.0);
  ASSERT_FALSE(k);
  EXPECT_NE(k.error().message.find("conformance.fmu: variable 'k' (parameter, fixed Real) can be set only before"),
            std::string::npos)
      << k.error().message;
  EXPECT_EQ(sim->phase(), FmuPhase::Stepping) << "refused by the host: the FMU never saw it";
  EXPECT_TRUE(sim->set(**sim->variable("rate"), 2.0));
  EXPECT_TRUE(sim->set(**sim->variable("n"), 7.0));
  auto cfg = behaviorConfig("    bump: {variable: k, mode: set}\n");
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto b = FmuBehavior::create(*cfg);
  ASSERT_FALSE(b) << "an event may not drive a fixed parameter";
  EXPECT_NE(b.error().message.find("behavior.events.bump"), std::string::npos) << b.error().message;
  EXPECT_NE(b.error().message.find("fixed"), std::string::npos) << b.error().message;
}

// --- Strings -------------------------------------------------------------------------------------

TEST_F(FmiConformance, StringsAreWrittenAsTheirTextAndSetByTheirText) {
  auto r = run("--stop-time 1 --step 0.1 --set 'label=a,\"b\" c' --set label=later@0.5");
  ASSERT_EQ(r.exitCode, 0) << r.messages;
  EXPECT_EQ(r.csv.text(0, "text"), "a,\"b\" c") << "quoted as CSV needs, read back whole";
  EXPECT_EQ(r.csv.text(5, "text"), "a,\"b\" c");
  EXPECT_EQ(r.csv.text(6, "text"), "later");
  EXPECT_NE(r.csv.raw.find(",\"a,\"\"b\"\" c\","), std::string::npos) << r.csv.raw;
  EXPECT_EQ(r.csv.raw.find("nan"), std::string::npos) << r.csv.raw;
  auto sim = openWith({{"label", "from the API"}});
  ASSERT_TRUE(sim);
  EXPECT_EQ(sim->getString(**sim->variable("text")).value_or("?"), "from the API");
  ASSERT_TRUE(sim->setText(**sim->variable("label"), "changed"));
  ASSERT_TRUE(sim->step(0.1));
  EXPECT_EQ(sim->getString(**sim->variable("text")).value_or("?"), "changed");
  EXPECT_FALSE(sim->set(**sim->variable("label"), 1.0)) << "a String takes text, not a number";
}

// --- integer ranges --------------------------------------------------------------------------------

TEST_F(FmiConformance, IntegerBooleanAndEnumerationValuesAreCheckedNotWrapped) {
  expectRefused("--set n=4294967295", "4294967295 is outside the 32-bit Integer range -2147483648..2147483647");
  expectRefused("--set n=2147483648@0.5", "2147483648 is outside the 32-bit Integer range");
  expectRefused("--set n=2.5", "variable 'n' (input, discrete Integer): '2.5' is not an integer");
  expectRefused("--set flag=2", "variable 'flag' (input, discrete Boolean): '2' is not a Boolean (true, false, 1 or 0)");
  expectRefused("--set flag=yes", "'yes' is not a Boolean");
  expectRefused("--set gear=4", "variable 'gear' (input, discrete Enumeration): 4 is outside its declared range 1..3");
  expectRefused("--set level=11@0.5", "11 is outside its declared range 0..10");
  expectRefused("--set rate=abc", "'abc' is not a number");
  auto ok = run("--stop-time 0.1 --step 0.1 --set n=-2147483648 --set flag=true --set gear=3 --set level=10");
  ASSERT_EQ(ok.exitCode, 0) << ok.messages;
  EXPECT_EQ(ok.csv.text(1, "n_out"), "-2147483648");
  EXPECT_EQ(ok.csv.text(1, "flag_out"), "1");
  EXPECT_EQ(ok.csv.text(1, "gear_out"), "3");
  auto sim = openWith({});
  ASSERT_TRUE(sim);
  auto wrapped = sim->set(**sim->variable("n"), 4294967295.0);
  ASSERT_FALSE(wrapped) << "the API refuses what would wrap to -1";
  EXPECT_NE(wrapped.error().message.find("outside the 32-bit Integer range"), std::string::npos);
}

// --- times and output -------------------------------------------------------------------------------

TEST_F(FmiConformance, NonFiniteOrNonPositiveTimesAreUsageErrorsNamingTheOption) {
  for (const std::string args : {"--stop-time inf", "--stop-time nan", "--start-time nan", "--step inf"})
    expectRefused(args, "imp fmu run: " + args + ": not a finite number");
  for (const std::string args : {"--step 0", "--step -0.1"}) expectRefused(args, "imp fmu run: " + args + ": must be > 0");
  expectRefused("--set n=1@inf", "--set 'n=1@inf': TIME inf is not a finite number");
  expectRefused("--stop-time 1 --step 0.1 --set n=1@2", "no step starts at or after t=2 before the stop time 1: it would never apply");
}

TEST_F(FmiConformance, OutputDashIsStandardOutput) {
  const fs::path dash = fs::current_path() / "-";
  ASSERT_FALSE(fs::exists(dash));
  auto r = runImp("fmu run " + kConformanceFmu + " --stop-time 0.2 --step 0.1 --output -");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_FALSE(fs::exists(dash)) << "no file named '-'";
  const Csv csv = parseCsv(r.output);
  ASSERT_FALSE(csv.header.empty());
  EXPECT_EQ(csv.header[0], "time");
  EXPECT_EQ(times(csv), (std::vector<std::string>{"0", "0.1", "0.2"}));
}

}  // namespace
