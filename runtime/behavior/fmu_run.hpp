#pragma once
// `imp fmu run`: an FMU stepped as fast as it goes (not real time), outputs written as CSV in
// the shape of the Modelica Reference-FMUs' fmusim: a `time` column, then one column per output
// variable in modelDescription order (a String as its text), one row per communication point
// including the start. Communication points are start + k*step; a stop time off that grid ends
// with one shorter step where the FMU can take it (canHandleVariableCommunicationStepSize),
// else the run is refused before it starts.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::behavior {

// --set NAME=VALUE[@TIME]: without a time (or at the start time), set in initialization mode;
// with one, set just before the step that starts at the first communication point at or after
// TIME. VALUE is read by the variable's type: a number, true/false, or a String's text. The
// text after the last '@' is the TIME when it is a number.
struct SetSpec {
  std::string name;
  std::string value;
  std::optional<double> time;
  std::string text;  // the whole argument, for messages
};
Result<SetSpec> parseSetSpec(const std::string& text);

struct RunOptions {
  std::optional<double> startTime, stopTime, stepSize;  // defaults: DefaultExperiment, else 0 / start+1 / 0.01
  std::vector<SetSpec> sets;
};

struct RunSummary {
  std::size_t rows = 0, columns = 0;
  double startTime = 0, stopTime = 0, stepSize = 0;
  double endTime = 0;        // the time of the last row: stopTime unless the FMU ended the run earlier
  std::string stoppedEarly;  // why the FMU ended the run before stopTime (fmi2Discard + fmi2Terminated), or ""
};

// Errors: InvalidArgument for a bad option, --set or FMU (nothing run), Internal for an FMU that
// fails mid-run (the rows up to there are written, and the last row of a discarded step too).
Result<RunSummary> runFmuToCsv(const std::string& fmuPath, const RunOptions& options, std::ostream& csv);

}  // namespace imp::behavior
