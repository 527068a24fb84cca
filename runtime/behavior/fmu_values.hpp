#pragma once
// What a host may write into an FMI 2.0 variable, and when: the causality/variability rules of
// the standard (2.2.7, 4.2.4) and the value ranges of the types, checked here before any
// fmi2Set* call, so a bad value is an error naming the variable, not a wrapped number or an
// FMU in its error state.
#include <string>

#include "runtime/behavior/model_description.hpp"

namespace imp::behavior {

// `initialized`: after fmi2ExitInitializationMode (stepping). Constants and calculated
// parameters are never set; fixed parameters only before initialization ends; tunable
// parameters and inputs at any time; outputs and locals only in initialization, and only
// when their initial is "exact".
Status checkSettable(const ScalarVariable& var, bool initialized);

// A number for a non-String variable, as an FMU would receive it: Integer and Enumeration
// within the 32-bit range and the declared min/max, Boolean 0 or 1. Non-integral values of
// Integer variables are rounded first (event values arrive as doubles).
Result<double> checkValue(const ScalarVariable& var, double value);

// Text as a user types it (`--set NAME=VALUE`): a finite number for Real, an integer for
// Integer and Enumeration, true/false/1/0 for Boolean; checked as checkValue does.
Result<double> parseValue(const ScalarVariable& var, const std::string& text);

}  // namespace imp::behavior
