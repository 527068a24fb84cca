#pragma once
// modelDescription.xml of an FMI 2.0 co-simulation FMU: what the host needs to drive it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hal/result.hpp"

namespace imp::behavior {

enum class Causality { Parameter, CalculatedParameter, Input, Output, Local, Independent };
enum class Variability { Constant, Fixed, Tunable, Discrete, Continuous };
enum class VarType { Real, Integer, Boolean, String, Enumeration };
const char* toString(Causality c);
const char* toString(Variability v);
const char* toString(VarType t);

struct ScalarVariable {
  std::string name;
  std::uint32_t valueReference = 0;
  Causality causality = Causality::Local;
  Variability variability = Variability::Continuous;
  VarType type = VarType::Real;
  std::optional<std::string> start;
  std::optional<std::string> initial;   // "exact", "approx" or "calculated" where the file says
  std::optional<double> min, max;       // declared range (Integer, Enumeration, Real), own or of its type
  std::string declaredType;             // a SimpleType of TypeDefinitions, or ""
  std::string description;
  int line = 0;  // in modelDescription.xml, for error messages
};

struct DefaultExperiment {
  std::optional<double> startTime, stopTime, tolerance, stepSize;
};

struct ModelDescription {
  std::string fmiVersion, modelName, guid, description, generationTool;
  std::string modelIdentifier;  // of the CoSimulation element: names the shared object
  bool canHandleVariableStep = false;
  DefaultExperiment defaultExperiment;
  std::vector<ScalarVariable> variables;  // in file order

  const ScalarVariable* find(std::string_view name) const;
  std::vector<const ScalarVariable*> outputs() const;
};

// `label` prefixes every error ("mixer.fmu: modelDescription.xml:12: ...").
Result<ModelDescription> parseModelDescription(std::string_view xml, const std::string& label);

}  // namespace imp::behavior
