#include "runtime/behavior/fmu_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

#include "runtime/behavior/fmu_simulation.hpp"
#include "runtime/behavior/fmu_values.hpp"

namespace imp::behavior {

namespace {

std::optional<double> number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0') return std::nullopt;
  return v;
}

std::string fmtNum(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.16g", v);
  return buf;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A non-finite or (for the step) non-positive time would run nothing or forever.
Status checkTimes(const RunOptions& o) {
  for (const auto& [name, value] : {std::pair{"--start-time", o.startTime}, std::pair{"--stop-time", o.stopTime},
                                    std::pair{"--step", o.stepSize}})
    if (value && !std::isfinite(*value))
      return fail(ErrorCode::InvalidArgument, std::string(name) + " " + fmtNum(*value) + ": not a finite number");
  if (o.stepSize && !(*o.stepSize > 0))
    return fail(ErrorCode::InvalidArgument, "--step " + fmtNum(*o.stepSize) + ": must be > 0");
  return {};
}

// Communication points start + k*h for k = 0..n, the last one being the stop time itself;
// with `shortLast`, one more, shorter step from start + n*h to the stop time. Points are
// computed, never summed (0.1 + 0.1 + 0.1 != 0.3), and a remainder below 1e-9*h is none.
struct StepGrid {
  double start = 0, stop = 0, h = 0;
  long long n = 0;
  bool shortLast = false;

  long long steps() const { return n + (shortLast ? 1 : 0); }
  double point(long long k) const {
    if (k >= steps()) return stop;
    return start + static_cast<double>(k) * h;
  }
  double stepSize(long long k) const { return k < n ? h : stop - point(k); }
};

// At most this many steps (like a run's frames): 1e300 s at 0.01 s is a typo. Checked
// before the count becomes an integer - the cast of 1e302 made one row of a "finished" run
// (issue 30: --stop-time 1e300, --step 1e-320).
constexpr double kMaxSteps = 1e9;

Result<StepGrid> makeGrid(double start, double stop, double h, const ModelDescription& md, const std::string& label) {
  StepGrid g{start, stop, h};
  const double span = stop - start;
  if (!(span / h <= kMaxSteps))
    return fail(ErrorCode::InvalidArgument, label + ": " + fmtNum(start) + " .. " + fmtNum(stop) + " s in steps of " +
                                                fmtNum(h) + " s is more than 1e9 steps: give a shorter --stop-time or a longer --step");
  // A step the start time cannot resolve would leave every communication point where it is.
  if (span > 0 && !(start + h > start))
    return fail(ErrorCode::InvalidArgument,
                label + ": the step " + fmtNum(h) + " s is below the resolution of the start time " + fmtNum(start) + " s");
  g.n = static_cast<long long>(std::floor(span / h));
  double rest = span - static_cast<double>(g.n) * h;
  if (rest >= h * (1 - 1e-9)) {
    ++g.n;
    rest -= h;
  }
  if (std::fabs(rest) <= 1e-9 * h) rest = 0;
  g.shortLast = rest > 0;
  if (g.shortLast && !md.canHandleVariableStep)
    return fail(ErrorCode::InvalidArgument,
                label + ": the stop time " + fmtNum(stop) + " is not on the step grid (start " + fmtNum(start) + " + k * " +
                    fmtNum(h) + "), and the FMU cannot take a shorter last step (canHandleVariableCommunicationStepSize "
                    "is not true): choose --stop-time or --step so that the stop time is start + k * step");
  return g;
}

struct PlannedSet {
  const ScalarVariable* var;
  SetSpec spec;
};

// Each --set checked against the model before anything runs: the variable exists, may be set
// when it is asked for (fixed parameters only as start values), and its value fits its type.
Result<std::vector<PlannedSet>> planSets(const RunOptions& options, const ModelDescription& md, const StepGrid& grid,
                                         FmuOptions& fo) {
  std::vector<PlannedSet> timed;
  const double eps = grid.h * 1e-6;
  const double lastStart = grid.point(grid.steps() - 1);
  for (const auto& s : options.sets) {
    const ScalarVariable* var = md.find(s.name);
    if (var == nullptr) return fail(ErrorCode::InvalidArgument, "--set '" + s.text + "': the FMU has no variable '" + s.name + "'");
    const bool atStart = !s.time || *s.time <= grid.start + eps;
    if (auto ok = checkSettable(*var, !atStart); !ok) {
      std::string m = "--set '" + s.text + "': " + ok.error().message;
      if (!atStart && var->causality == Causality::Parameter && var->variability == Variability::Fixed)
        m += "; drop @" + fmtNum(*s.time) + " to give it as a start value";
      return fail(ErrorCode::InvalidArgument, m);
    }
    if (var->type != VarType::String)
      if (auto v = parseValue(*var, s.value); !v) return withContext(v.error(), "--set '" + s.text + "': ");
    if (atStart) {
      fo.initialTexts.emplace_back(s.name, s.value);
    } else if (grid.steps() == 0 || *s.time > lastStart + eps) {
      return fail(ErrorCode::InvalidArgument, "--set '" + s.text + "': no step starts at or after t=" + fmtNum(*s.time) +
                                                  " before the stop time " + fmtNum(grid.stop) + ": it would never apply");
    } else {
      timed.push_back({var, s});
    }
  }
  std::stable_sort(timed.begin(), timed.end(), [](const auto& a, const auto& b) { return *a.spec.time < *b.spec.time; });
  return timed;
}

// One CSV row per communication point: numbers as %.16g, Strings as their text.
class CsvWriter {
 public:
  CsvWriter(FmuSimulation& fmu, std::ostream& out) : fmu_(fmu), out_(out), outputs_(fmu.model().outputs()) {
    fmu_.bindOutputs(outputs_);
    values_.assign(outputs_.size(), std::nan(""));
  }
  std::size_t columns() const { return outputs_.size() + 1; }
  std::size_t rows() const { return rows_; }

  void header() {
    out_ << "time";
    for (const auto* v : outputs_) out_ << ',' << csvField(v->name);
    out_ << '\n';
  }

  Status row(double t) {
    std::fill(values_.begin(), values_.end(), std::nan(""));
    if (auto s = fmu_.readOutputs(values_); !s) return s;
    // Times are start + k*step, typed as decimals: 15 digits print them as typed (0.9, not the
    // 0.8999999999999999 that is 3 * 0.3); values keep all 16.
    char time[32];
    std::snprintf(time, sizeof time, "%.15g", t);
    out_ << time;
    for (std::size_t k = 0; k < outputs_.size(); ++k) {
      out_ << ',';
      if (outputs_[k]->type != VarType::String) {
        out_ << fmtNum(values_[k]);
        continue;
      }
      auto text = fmu_.getString(*outputs_[k]);
      if (!text) return std::unexpected(text.error());
      out_ << csvField(*text);
    }
    out_ << '\n';
    ++rows_;
    if (!out_) return fail(ErrorCode::Io, fmu_.label() + ": cannot write the CSV (row at t=" + fmtNum(t) + ")");
    return {};
  }

 private:
  FmuSimulation& fmu_;
  std::ostream& out_;
  std::vector<const ScalarVariable*> outputs_;
  std::vector<double> values_;
  std::size_t rows_ = 0;
};

// Steps the grid; timed sets go in just before the step that starts at or after their time.
Status runGrid(FmuSimulation& fmu, const StepGrid& grid, const std::vector<PlannedSet>& timed, CsvWriter& csv,
               RunSummary& summary) {
  std::size_t next = 0;
  for (long long k = 0; k < grid.steps(); ++k) {
    const double t = grid.point(k);
    while (next < timed.size() && *timed[next].spec.time <= t + grid.h * 1e-6) {
      if (auto s = fmu.setText(*timed[next].var, timed[next].spec.value); !s) return s;
      ++next;
    }
    auto end = fmu.doStep(grid.stepSize(k), grid.point(k + 1));
    if (!end) return std::unexpected(end.error());
    if (end->kind != StepEnd::Kind::Completed) {
      // The values at the last successful time are the FMU's last word: keep them.
      if (end->timeKnown)
        if (auto s = csv.row(fmu.time()); !s) return s;
      summary.endTime = fmu.time();
      summary.stoppedEarly = end->reason;
      if (end->kind == StepEnd::Kind::Terminated) return {};
      return fail(ErrorCode::Internal, end->reason);
    }
    if (auto s = csv.row(grid.point(k + 1)); !s) return s;
  }
  summary.endTime = grid.stop;
  return {};
}

}  // namespace

Result<SetSpec> parseSetSpec(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    return fail(ErrorCode::InvalidArgument, "--set '" + text + "': expected NAME=VALUE[@TIME]");
  SetSpec spec;
  spec.text = text;
  spec.name = text.substr(0, eq);
  spec.value = text.substr(eq + 1);
  if (const auto at = spec.value.rfind('@'); at != std::string::npos) {
    if (const auto t = number(spec.value.substr(at + 1))) {
      if (!std::isfinite(*t))
        return fail(ErrorCode::InvalidArgument, "--set '" + text + "': TIME " + fmtNum(*t) + " is not a finite number");
      spec.time = t;
      spec.value.resize(at);
    }
  }
  return spec;
}

namespace {

// Where a time the run uses came from, for an error that names it: the option, the FMU's own
// DefaultExperiment, or the built-in default. Blaming --stop-time when it was never given left
// the user looking for an option (issue 30, hostile pass 4, case 5). An empty `fmuPath` leaves
// the file's name out, for the second time of one message.
std::string timeSource(const std::optional<double>& option, const std::optional<double>& fmu, const char* optionName,
                       const char* attribute, const std::string& fmuPath) {
  if (option) return optionName;
  if (fmu) return (fmuPath.empty() ? "" : fmuPath + ": ") + "modelDescription.xml DefaultExperiment " + attribute;
  return std::string("the default ") + attribute + " (no " + optionName + ", none in the FMU)";
}

}  // namespace

Result<RunSummary> runFmuToCsv(const std::string& fmuPath, const RunOptions& options, std::ostream& out) {
  if (auto s = checkTimes(options); !s) return std::unexpected(s.error());
  auto archive = FmuArchive::open(fmuPath);
  if (!archive) return std::unexpected(archive.error());
  const ModelDescription& md = (*archive)->model();
  const auto& de = md.defaultExperiment;
  RunSummary summary;
  summary.startTime = options.startTime.value_or(de.startTime.value_or(0.0));
  summary.stopTime = options.stopTime.value_or(de.stopTime.value_or(summary.startTime + 1.0));
  summary.stepSize = options.stepSize.value_or(de.stepSize.value_or(0.01));
  if (!(summary.stepSize > 0))
    return fail(ErrorCode::InvalidArgument, fmuPath + ": DefaultExperiment stepSize " + fmtNum(summary.stepSize) +
                                                " is not > 0: give --step");
  if (summary.stopTime < summary.startTime)
    return fail(ErrorCode::InvalidArgument, timeSource(options.stopTime, de.stopTime, "--stop-time", "stopTime", fmuPath) +
                                                " " + fmtNum(summary.stopTime) + " is before the start time " +
                                                fmtNum(summary.startTime) + " (" +
                                                timeSource(options.startTime, de.startTime, "--start-time", "startTime", "") + ")");
  auto grid = makeGrid(summary.startTime, summary.stopTime, summary.stepSize, md, fmuPath);
  if (!grid) return std::unexpected(grid.error());

  FmuOptions fo;
  fo.instanceName = "fmu-run";
  fo.startTime = summary.startTime;
  fo.stopTime = summary.stopTime;
  auto timed = planSets(options, md, *grid, fo);
  if (!timed) return std::unexpected(timed.error());
  auto sim = FmuSimulation::open(std::move(*archive), fo);
  if (!sim) return std::unexpected(sim.error());

  CsvWriter csv(**sim, out);
  summary.columns = csv.columns();
  csv.header();
  Status ran = csv.row(summary.startTime);
  if (ran) ran = runGrid(**sim, *grid, *timed, csv, summary);
  summary.rows = csv.rows();
  if (!ran) return std::unexpected(ran.error());
  return summary;
}

}  // namespace imp::behavior
