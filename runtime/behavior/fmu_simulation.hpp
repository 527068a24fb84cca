#pragma once
// One instance of an FMI 2.0 co-simulation FMU, driven through the standard sequence:
// fmi2Instantiate -> fmi2SetupExperiment -> Enter/ExitInitializationMode -> (Set*, fmi2DoStep,
// Get*)... -> fmi2Terminate -> fmi2FreeInstance. The calls follow the state machine of FMI 2.0
// 4.2.4: a call the current state does not allow is refused here with an error naming the state.
// After fmi2Error the instance is only freed (no fmi2Terminate); after fmi2Fatal nothing is
// called at all, not even fmi2FreeInstance, and the library stays loaded (the broken instance
// may still refer to its code). Not thread-safe: one thread drives it (the real-time stepper of
// FmuBehavior, or `imp fmu run` as fast as it goes).
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "runtime/behavior/fmu_archive.hpp"
#include "runtime/core/behavior_config.hpp"

namespace imp::behavior {

struct FmuOptions {
  std::string instanceName = "imp";
  bool loggingOn = false;
  std::optional<double> startTime;  // default: the FMU's DefaultExperiment, else 0
  // The stop time promised to fmi2SetupExperiment, which the host then never steps past; none
  // for an open-ended run (the real-time behaviour), whatever the DefaultExperiment says.
  std::optional<double> stopTime;
  // Values set in initialization mode (start values of parameters and inputs), by variable name.
  std::vector<std::pair<std::string, double>> initialValues;
  // The same as typed by a user (`--set`): numbers, true/false, or a String's text; after initialValues.
  std::vector<std::pair<std::string, std::string>> initialTexts;
  InjectedStepFault stepFault;  // benches and tests only (behavior_config.hpp)
};

// Where the instance is in the FMI 2.0 co-simulation state machine.
enum class FmuPhase { Initializing, Stepping, StepFailed, Error, Fatal };

// How a step ended. FMI 2.0 4.2.3: fmi2Discard means the FMU got only part of the way; then
// fmi2Terminated says whether it wants the simulation to end there, fmi2LastSuccessfulTime how
// far it got (time() is that time afterwards).
struct StepEnd {
  enum class Kind { Completed, Terminated, Discarded };
  Kind kind = Kind::Completed;
  bool timeKnown = true;  // false: the FMU cannot say how far it got (no fmi2GetRealStatus)
  std::string reason;     // for Terminated and Discarded: what happened, naming the FMU and the call
};

class FmuSimulation {
 public:
  static Result<std::unique_ptr<FmuSimulation>> open(const std::string& fmuPath, const FmuOptions& options = {});
  // An archive already opened (and its model description read) by the caller.
  static Result<std::unique_ptr<FmuSimulation>> open(std::unique_ptr<FmuArchive> archive, const FmuOptions& options);
  ~FmuSimulation();
  FmuSimulation(const FmuSimulation&) = delete;
  FmuSimulation& operator=(const FmuSimulation&) = delete;

  const ModelDescription& model() const { return archive_->model(); }
  const std::string& label() const { return archive_->fmuPath(); }
  double time() const { return time_; }
  FmuPhase phase() const { return phase_; }

  // "FMU 'x.fmu' has no variable 'y'" when absent.
  Result<const ScalarVariable*> variable(const std::string& name) const;
  // Every Set checks the variable's causality and variability against the phase and its value
  // against the type's range (fmu_values.hpp) before calling the FMU.
  Status set(const ScalarVariable& var, double value);
  Status setText(const ScalarVariable& var, const std::string& text);  // any type, as a user types it
  Result<double> get(const ScalarVariable& var);
  Result<double> get(const std::string& name);
  Result<std::string> getString(const ScalarVariable& var);

  // One fmi2DoStep of `h` from time(). `endTime` is the communication point it reaches, when the
  // caller computes the points as start + k*h (so long runs do not drift); default time() + h.
  Result<StepEnd> doStep(double h, std::optional<double> endTime = std::nullopt);
  // doStep, where a step that does not complete (Discard) is an error too.
  Status step(double stepSize);

  // Reads `vars` (fixed once by bindOutputs) into `out` in one Get* call per type; no allocation.
  // String variables are not numbers: their slots are left as they are (read them with getString).
  void bindOutputs(std::vector<const ScalarVariable*> vars);
  Status readOutputs(std::span<double> out);

  // The last message the FMU logged with status >= warning ("" if none).
  std::string lastMessage() const;

  struct Api;  // the resolved fmi2* functions; public only so the C logger callback can reach it

 private:
  FmuSimulation() = default;
  Status check(int status, const std::string& call, const ScalarVariable* var = nullptr);
  Status allowed(const char* call, const ScalarVariable* var, bool duringStepFailed) const;
  Status load();
  Status initialize(const FmuOptions& options);
  Status setInitialValues(const FmuOptions& options);
  Result<StepEnd> afterDiscard(const std::string& call);
  // The FMU's fmi2DoStep (or the injected fault) inside the crash guard; a crash is fmi2Fatal.
  int guardedDoStep(double h);
  int crashed(int signal, const char* call);

  std::unique_ptr<FmuArchive> archive_;
  std::unique_ptr<Api> api_;
  void* library_ = nullptr;
  void* component_ = nullptr;
  FmuPhase phase_ = FmuPhase::Initializing;
  bool initialized_ = false;  // ExitInitializationMode returned OK: only stepping-time Sets from here on
  double time_ = 0.0;
  InjectedStepFault stepFault_;
  std::optional<double> stopTime_;
  struct Bound {
    std::vector<unsigned> vrs;
    std::vector<std::size_t> slots;
  } real_, integer_, boolean_;
  std::vector<double> realBuf_;
  std::vector<int> intBuf_;
};

}  // namespace imp::behavior
