#pragma once
// `imp fmu run`: an FMU stepped as fast as it goes (not real time), outputs written as CSV in
// the shape of the Modelica Reference-FMUs' fmusim: a `time` column, then one column per output
// variable in modelDescription order, one row per communication point including the start.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::behavior {

// --set NAME=VALUE[@TIME]: without a time, set in initialization mode; with one, set just
// before the step that starts at the first communication point at or after TIME.
struct SetSpec {
  std::string name;
  double value = 0.0;
  std::optional<double> time;
};
Result<SetSpec> parseSetSpec(const std::string& text);

struct RunOptions {
  std::optional<double> startTime, stopTime, stepSize;  // defaults: DefaultExperiment, else 0 / 1 / 0.01
  std::vector<SetSpec> sets;
};

struct RunSummary {
  std::size_t rows = 0, columns = 0;
  double startTime = 0, stopTime = 0, stepSize = 0;
};

Result<RunSummary> runFmuToCsv(const std::string& fmuPath, const RunOptions& options, std::ostream& csv);

}  // namespace imp::behavior
