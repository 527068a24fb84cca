#include "runtime/behavior/fmu_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

#include "runtime/behavior/fmu_simulation.hpp"

namespace imp::behavior {

namespace {

std::optional<double> number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

Result<SetSpec> parseSetSpec(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    return fail(ErrorCode::InvalidArgument, "--set '" + text + "': expected NAME=VALUE[@TIME]");
  SetSpec spec;
  spec.name = text.substr(0, eq);
  std::string rest = text.substr(eq + 1);
  if (const auto at = rest.find('@'); at != std::string::npos) {
    spec.time = number(rest.substr(at + 1));
    if (!spec.time) return fail(ErrorCode::InvalidArgument, "--set '" + text + "': TIME is not a number");
    rest = rest.substr(0, at);
  }
  if (rest == "true") rest = "1";
  if (rest == "false") rest = "0";
  auto v = number(rest);
  if (!v) return fail(ErrorCode::InvalidArgument, "--set '" + text + "': VALUE is not a number");
  spec.value = *v;
  return spec;
}

Result<RunSummary> runFmuToCsv(const std::string& fmuPath, const RunOptions& options, std::ostream& csv) {
  std::vector<SetSpec> timed;
  FmuOptions fo;
  fo.instanceName = "fmu-run";
  fo.startTime = options.startTime;
  fo.stopTime = options.stopTime;
  const double t0Guess = options.startTime.value_or(0.0);
  for (const auto& s : options.sets) {
    if (!s.time || *s.time <= t0Guess) fo.initialValues.emplace_back(s.name, s.value);
    else timed.push_back(s);
  }
  auto sim = FmuSimulation::open(fmuPath, fo);
  if (!sim) return std::unexpected(sim.error());
  FmuSimulation& fmu = **sim;
  const auto& de = fmu.model().defaultExperiment;
  RunSummary summary;
  summary.startTime = fmu.time();
  summary.stopTime = options.stopTime.value_or(de.stopTime.value_or(summary.startTime + 1.0));
  summary.stepSize = options.stepSize.value_or(de.stepSize.value_or(0.01));
  if (!(summary.stepSize > 0)) return fail(ErrorCode::InvalidArgument, "--step must be > 0");
  if (summary.stopTime < summary.startTime) return fail(ErrorCode::InvalidArgument, "--stop-time is before the start time");

  std::stable_sort(timed.begin(), timed.end(), [](const SetSpec& a, const SetSpec& b) { return *a.time < *b.time; });
  std::vector<const ScalarVariable*> timedVars;
  for (const auto& s : timed) {
    auto v = fmu.variable(s.name);
    if (!v) return std::unexpected(v.error());
    timedVars.push_back(*v);
  }

  const auto outputs = fmu.model().outputs();
  fmu.bindOutputs(outputs);
  std::vector<double> values(outputs.size(), std::nan(""));
  summary.columns = outputs.size() + 1;
  csv << "time";
  for (const auto* v : outputs) csv << ',' << csvField(v->name);
  csv << '\n';
  char buf[64];
  auto writeRow = [&](double t) -> Status {
    std::fill(values.begin(), values.end(), std::nan(""));
    if (auto s = fmu.readOutputs(values); !s) return s;
    std::snprintf(buf, sizeof buf, "%.16g", t);
    csv << buf;
    for (double v : values) {
      std::snprintf(buf, sizeof buf, "%.16g", v);
      csv << ',' << buf;
    }
    csv << '\n';
    ++summary.rows;
    return {};
  };
  if (auto s = writeRow(summary.startTime); !s) return std::unexpected(s.error());
  // Communication points as start + k*h (not a running sum), so long runs do not drift.
  const auto steps = static_cast<long long>(std::llround((summary.stopTime - summary.startTime) / summary.stepSize));
  std::size_t next = 0;
  for (long long k = 0; k < steps; ++k) {
    const double t = summary.startTime + static_cast<double>(k) * summary.stepSize;
    const double eps = summary.stepSize * 1e-6;
    while (next < timed.size() && *timed[next].time <= t + eps) {
      if (auto s = fmu.set(*timedVars[next], timed[next].value); !s) return std::unexpected(s.error());
      ++next;
    }
    if (auto s = fmu.step(summary.stepSize); !s) return std::unexpected(s.error());
    if (auto s = writeRow(summary.startTime + static_cast<double>(k + 1) * summary.stepSize); !s)
      return std::unexpected(s.error());
  }
  return summary;
}

}  // namespace imp::behavior
