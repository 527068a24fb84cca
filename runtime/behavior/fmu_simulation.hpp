#pragma once
// One instance of an FMI 2.0 co-simulation FMU, driven through the standard sequence:
// fmi2Instantiate -> fmi2SetupExperiment -> Enter/ExitInitializationMode -> (Set*, fmi2DoStep,
// Get*)... -> fmi2Terminate -> fmi2FreeInstance. Not thread-safe: one thread drives it (the
// real-time stepper of FmuBehavior, or `imp fmu run` as fast as it goes).
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "runtime/behavior/fmu_archive.hpp"

namespace imp::behavior {

struct FmuOptions {
  std::string instanceName = "imp";
  bool loggingOn = false;
  std::optional<double> startTime;  // default: the FMU's DefaultExperiment, else 0
  std::optional<double> stopTime;
  // Values set in initialization mode (start values of parameters and inputs), by variable name.
  std::vector<std::pair<std::string, double>> initialValues;
};

class FmuSimulation {
 public:
  static Result<std::unique_ptr<FmuSimulation>> open(const std::string& fmuPath, const FmuOptions& options = {});
  ~FmuSimulation();
  FmuSimulation(const FmuSimulation&) = delete;
  FmuSimulation& operator=(const FmuSimulation&) = delete;

  const ModelDescription& model() const { return archive_->model(); }
  const std::string& label() const { return archive_->fmuPath(); }
  double time() const { return time_; }

  // "FMU 'x.fmu' has no variable 'y'" when absent.
  Result<const ScalarVariable*> variable(const std::string& name) const;
  Status set(const ScalarVariable& var, double value);
  Result<double> get(const ScalarVariable& var);
  Result<double> get(const std::string& name);
  Status step(double stepSize);

  // Reads `vars` (fixed once by bindOutputs) into `out` in one Get* call per type; no allocation.
  void bindOutputs(std::vector<const ScalarVariable*> vars);
  Status readOutputs(std::span<double> out);

  // The last message the FMU logged with status >= warning ("" if none).
  std::string lastMessage() const;

  struct Api;  // the resolved fmi2* functions; public only so the C logger callback can reach it

 private:
  FmuSimulation() = default;
  Status check(int status, const std::string& call, const ScalarVariable* var = nullptr) const;
  Status load();
  Status initialize(const FmuOptions& options);

  std::unique_ptr<FmuArchive> archive_;
  std::unique_ptr<Api> api_;
  void* library_ = nullptr;
  void* component_ = nullptr;
  bool initialized_ = false;
  double time_ = 0.0;
  struct Bound {
    std::vector<unsigned> vrs;
    std::vector<std::size_t> slots;
  } real_, integer_, boolean_;
  std::vector<double> realBuf_;
  std::vector<int> intBuf_;
};

}  // namespace imp::behavior
