#pragma once
// The study file's `markers:` (issue 28): the kinds of mark an observer puts on a session's
// timeline, as observation tools know them (Morae's marker types: a label, a colour, a
// severity). The console offers them as buttons; the report counts marks per type and
// severity, per task and group.
//
//   markers:
//     - {id: slip, label: "Slip", colour: "#e0a030", severity: 2}   # severity 1 (minor) .. 4 (critical)
//     - {id: help, label: "Calls for help", colour: "#d04040", severity: 3}
#include <string>
#include <string_view>
#include <vector>

#include "hal/param_tree.hpp"

namespace imp::study {

struct MarkerType {
  std::string id, label;
  std::string colour;  // "#rrggbb"
  int severity = 1;    // 1..4
};

// The list at `markers` of a study file's root (absent: none); every error names file:line
// and the key.
Result<std::vector<MarkerType>> parseMarkerTypes(const ParamNode& root);
const MarkerType* findMarkerType(const std::vector<MarkerType>& types, std::string_view id);

}  // namespace imp::study
