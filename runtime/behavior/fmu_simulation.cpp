#include "runtime/behavior/fmu_simulation.hpp"

#include <dlfcn.h>

#include <cmath>
#include <csignal>
#include <cstdarg>
#include <cstdio>
#include <mutex>

#include "runtime/behavior/fmi2.h"
#include "runtime/behavior/fmu_values.hpp"
#include "runtime/behavior/model_call_guard.hpp"
#include "runtime/core/log.hpp"

namespace imp::behavior {

struct FmuSimulation::Api {
  fmi2GetVersionTYPE* getVersion = nullptr;
  fmi2GetTypesPlatformTYPE* getTypesPlatform = nullptr;
  fmi2InstantiateTYPE* instantiate = nullptr;
  fmi2FreeInstanceTYPE* freeInstance = nullptr;
  fmi2SetupExperimentTYPE* setupExperiment = nullptr;
  fmi2EnterInitializationModeTYPE* enterInit = nullptr;
  fmi2ExitInitializationModeTYPE* exitInit = nullptr;
  fmi2TerminateTYPE* terminate = nullptr;
  fmi2GetRealTYPE* getReal = nullptr;
  fmi2GetIntegerTYPE* getInteger = nullptr;
  fmi2GetBooleanTYPE* getBoolean = nullptr;
  fmi2SetRealTYPE* setReal = nullptr;
  fmi2SetIntegerTYPE* setInteger = nullptr;
  fmi2SetBooleanTYPE* setBoolean = nullptr;
  fmi2DoStepTYPE* doStep = nullptr;
  // Optional: only needed for String variables or after an fmi2Discard; missing ones are
  // reported where they are needed, not at load.
  fmi2GetStringTYPE* getString = nullptr;
  fmi2SetStringTYPE* setString = nullptr;
  fmi2GetBooleanStatusTYPE* getBooleanStatus = nullptr;
  fmi2GetRealStatusTYPE* getRealStatus = nullptr;

  // The FMU's logger callback lands here (componentEnvironment = this Api).
  std::string instanceName, label;
  mutable std::mutex messageMutex;
  std::string lastMessage;
  fmi2CallbackFunctions callbacks{};
};

namespace {

const char* statusName(int s) {
  switch (s) {
    case fmi2OK: return "fmi2OK";
    case fmi2Warning: return "fmi2Warning";
    case fmi2Discard: return "fmi2Discard";
    case fmi2Error: return "fmi2Error";
    case fmi2Fatal: return "fmi2Fatal";
    case fmi2Pending: return "fmi2Pending";
  }
  return "unknown fmi2Status";
}

extern "C" void fmuLogger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                          fmi2String message, ...) {
  char text[1024];
  va_list args;
  va_start(args, message);
  std::vsnprintf(text, sizeof text, message != nullptr ? message : "", args);
  va_end(args);
  auto* api = static_cast<FmuSimulation::Api*>(env);
  static auto log = imp::log::get("behavior");
  const std::string who = api != nullptr ? api->label : std::string(instance != nullptr ? instance : "fmu");
  const auto level = status >= fmi2Error ? spdlog::level::err
                     : status == fmi2Warning ? spdlog::level::warn : spdlog::level::debug;
  log->log(level, "{} [{}]: {}", who, category != nullptr ? category : "", text);
  if (api != nullptr && status >= fmi2Warning) {
    std::lock_guard lock(api->messageMutex);
    api->lastMessage = text;
  }
}

void* fmuAllocate(std::size_t n, std::size_t size) { return std::calloc(n, size); }
void fmuFree(void* p) { std::free(p); }

std::string fmtTime(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", t);
  return buf;
}

// An instance that returned fmi2Fatal: FMI 2.0 allows no further call, not even
// fmi2FreeInstance, so it is kept (with its library and the callbacks it may still use) until
// the process exits, reachable from here rather than leaked. The list itself is never destroyed:
// a static vector would be freed by the exit-time destructors, before LeakSanitizer looks, and the
// instance would then read as leaked.
struct Abandoned {
  void* library;
  void* component;
  std::unique_ptr<FmuSimulation::Api> api;
};

void abandon(Abandoned a) {
  static std::mutex mutex;
  static auto* kept = new std::vector<Abandoned>;
  static auto log = imp::log::get("behavior");
  std::lock_guard lock(mutex);
  log->error("{}: the FMU returned fmi2Fatal: its instance is abandoned (no fmi2FreeInstance) and its library stays "
             "loaded", a.api->label);
  kept->push_back(std::move(a));
}

}  // namespace

Result<std::unique_ptr<FmuSimulation>> FmuSimulation::open(const std::string& fmuPath, const FmuOptions& options) {
  auto archive = FmuArchive::open(fmuPath);
  if (!archive) return std::unexpected(archive.error());
  return open(std::move(*archive), options);
}

Result<std::unique_ptr<FmuSimulation>> FmuSimulation::open(std::unique_ptr<FmuArchive> archive,
                                                           const FmuOptions& options) {
  std::unique_ptr<FmuSimulation> sim(new FmuSimulation());
  sim->archive_ = std::move(archive);
  sim->api_ = std::make_unique<Api>();
  sim->api_->instanceName = options.instanceName;
  sim->stepFault_ = options.stepFault;
  sim->api_->label = sim->label();
  if (auto s = sim->load(); !s) return std::unexpected(s.error());
  if (auto s = sim->initialize(options); !s) return std::unexpected(s.error());
  return sim;
}

Status FmuSimulation::load() {
  const std::string& so = archive_->binaryPath();
  library_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library_ == nullptr) {
    const char* why = dlerror();
    return fail(ErrorCode::Unsupported, label() + ": cannot load binaries/" + kFmuPlatform + "/" +
                                            model().modelIdentifier + ".so (" + (why ? why : "dlopen failed") + ")");
  }
  std::string missing;
  auto find = [&](auto& slot, const char* name) {
    slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(dlsym(library_, name));
  };
  auto bind = [&](auto& slot, const char* name) {
    find(slot, name);
    if (slot == nullptr) missing += (missing.empty() ? "" : ", ") + std::string(name);
  };
  Api& a = *api_;
  bind(a.getVersion, "fmi2GetVersion");
  bind(a.getTypesPlatform, "fmi2GetTypesPlatform");
  bind(a.instantiate, "fmi2Instantiate");
  bind(a.freeInstance, "fmi2FreeInstance");
  bind(a.setupExperiment, "fmi2SetupExperiment");
  bind(a.enterInit, "fmi2EnterInitializationMode");
  bind(a.exitInit, "fmi2ExitInitializationMode");
  bind(a.terminate, "fmi2Terminate");
  bind(a.getReal, "fmi2GetReal");
  bind(a.getInteger, "fmi2GetInteger");
  bind(a.getBoolean, "fmi2GetBoolean");
  bind(a.setReal, "fmi2SetReal");
  bind(a.setInteger, "fmi2SetInteger");
  bind(a.setBoolean, "fmi2SetBoolean");
  bind(a.doStep, "fmi2DoStep");
  find(a.getString, "fmi2GetString");
  find(a.setString, "fmi2SetString");
  find(a.getBooleanStatus, "fmi2GetBooleanStatus");
  find(a.getRealStatus, "fmi2GetRealStatus");
  if (!missing.empty()) return fail(ErrorCode::Unsupported, label() + ": the binary does not export " + missing);
  const std::string version = a.getVersion() != nullptr ? a.getVersion() : "";
  if (version.rfind("2.", 0) != 0)
    return fail(ErrorCode::Unsupported, label() + ": fmi2GetVersion() says '" + version + "', not 2.0");
  return {};
}

Status FmuSimulation::initialize(const FmuOptions& options) {
  Api& a = *api_;
  a.callbacks = fmi2CallbackFunctions{fmuLogger, fmuAllocate, fmuFree, nullptr, api_.get()};
  const std::string uri = archive_->resourceUri();
  component_ = a.instantiate(options.instanceName.c_str(), fmi2CoSimulation, model().guid.c_str(), uri.c_str(),
                             &a.callbacks, fmi2False, options.loggingOn ? fmi2True : fmi2False);
  if (component_ == nullptr) {
    const std::string why = lastMessage();
    return fail(ErrorCode::Internal, label() + ": fmi2Instantiate failed" + (why.empty() ? "" : ": " + why));
  }
  time_ = options.startTime.value_or(model().defaultExperiment.startTime.value_or(0.0));
  stopTime_ = options.stopTime;
  if (stopTime_ && *stopTime_ < time_)
    return fail(ErrorCode::InvalidArgument, label() + ": the stop time " + fmtTime(*stopTime_) +
                                                " is before the start time " + fmtTime(time_));
  if (auto s = check(a.setupExperiment(component_, fmi2False, 0.0, time_, stopTime_ ? fmi2True : fmi2False,
                                       stopTime_.value_or(0.0)),
                     "fmi2SetupExperiment");
      !s)
    return s;
  if (auto s = check(a.enterInit(component_), "fmi2EnterInitializationMode"); !s) return s;
  if (auto s = setInitialValues(options); !s) return s;
  if (auto s = check(a.exitInit(component_), "fmi2ExitInitializationMode"); !s) return s;
  initialized_ = true;
  phase_ = FmuPhase::Stepping;
  return {};
}

Status FmuSimulation::setInitialValues(const FmuOptions& options) {
  for (const auto& [name, value] : options.initialValues) {
    auto var = variable(name);
    if (!var) return std::unexpected(var.error());
    if (auto s = set(**var, value); !s) return s;
  }
  for (const auto& [name, text] : options.initialTexts) {
    auto var = variable(name);
    if (!var) return std::unexpected(var.error());
    if (auto s = setText(**var, text); !s) return s;
  }
  return {};
}

FmuSimulation::~FmuSimulation() {
  if (component_ != nullptr) {
    // fmi2Terminate only where the standard allows it: after initialization, never after
    // fmi2Error (then only fmi2FreeInstance) or fmi2Fatal (then nothing).
    if ((phase_ == FmuPhase::Stepping || phase_ == FmuPhase::StepFailed) && api_->terminate(component_) == fmi2Fatal)
      phase_ = FmuPhase::Fatal;
    if (phase_ == FmuPhase::Fatal) {
      abandon({library_, component_, std::move(api_)});
      return;
    }
    api_->freeInstance(component_);
  }
  if (library_ != nullptr) dlclose(library_);
}

std::string FmuSimulation::lastMessage() const {
  std::lock_guard lock(api_->messageMutex);
  return api_->lastMessage;
}

Status FmuSimulation::check(int status, const std::string& call, const ScalarVariable* var) {
  if (status == fmi2OK || status == fmi2Warning) return {};
  if (status == fmi2Error) phase_ = FmuPhase::Error;
  if (status == fmi2Fatal) phase_ = FmuPhase::Fatal;
  std::string message = label() + ": " + call;
  if (var != nullptr) message += " of variable '" + var->name + "'";
  message += std::string(" returned ") + statusName(status);
  if (const std::string why = lastMessage(); !why.empty()) message += ": " + why;
  return fail(ErrorCode::Internal, message);
}

// The message is built only when the call is refused: readOutputs runs every step.
Status FmuSimulation::allowed(const char* call, const ScalarVariable* var, bool duringStepFailed) const {
  const char* why = nullptr;
  switch (phase_) {
    case FmuPhase::Initializing:
    case FmuPhase::Stepping: return {};
    case FmuPhase::StepFailed:
      if (duringStepFailed) return {};
      why = "the FMU discarded its last step (fmi2Discard), so it takes no more inputs or steps";
      break;
    case FmuPhase::Error: why = "the FMU returned fmi2Error earlier (FMI 2.0 allows only fmi2FreeInstance or fmi2Reset then)"; break;
    case FmuPhase::Fatal: why = "the FMU returned fmi2Fatal earlier (FMI 2.0 allows no further call)"; break;
  }
  std::string message = label() + ": " + call;
  if (var != nullptr) message += " of variable '" + var->name + "'";
  return fail(ErrorCode::InvalidState, message + " not called: " + why);
}

Result<const ScalarVariable*> FmuSimulation::variable(const std::string& name) const {
  if (const ScalarVariable* v = model().find(name)) return v;
  return fail(ErrorCode::NotFound, "FMU '" + label() + "' has no variable '" + name + "'");
}

Status FmuSimulation::set(const ScalarVariable& var, double value) {
  if (auto s = allowed("fmi2Set*", &var, false); !s) return s;
  if (auto s = checkSettable(var, initialized_); !s) return withContext(s.error(), label() + ": ");
  auto checked = checkValue(var, value);
  if (!checked) return withContext(checked.error(), label() + ": ");
  const fmi2ValueReference vr = var.valueReference;
  switch (var.type) {
    case VarType::Real: return check(api_->setReal(component_, &vr, 1, &*checked), "fmi2SetReal", &var);
    case VarType::Integer:
    case VarType::Enumeration: {
      const fmi2Integer v = static_cast<fmi2Integer>(*checked);
      return check(api_->setInteger(component_, &vr, 1, &v), "fmi2SetInteger", &var);
    }
    case VarType::Boolean: {
      const fmi2Boolean v = *checked != 0.0 ? fmi2True : fmi2False;
      return check(api_->setBoolean(component_, &vr, 1, &v), "fmi2SetBoolean", &var);
    }
    case VarType::String: break;
  }
  return fail(ErrorCode::InvalidArgument, label() + ": variable '" + var.name + "' is a String: it takes text, not a number");
}

Status FmuSimulation::setText(const ScalarVariable& var, const std::string& text) {
  if (var.type != VarType::String) {
    auto value = parseValue(var, text);
    if (!value) return withContext(value.error(), label() + ": ");
    return set(var, *value);
  }
  if (auto s = allowed("fmi2SetString", &var, false); !s) return s;
  if (auto s = checkSettable(var, initialized_); !s) return withContext(s.error(), label() + ": ");
  if (api_->setString == nullptr)
    return fail(ErrorCode::Unsupported, label() + ": the binary does not export fmi2SetString (variable '" + var.name + "')");
  const fmi2ValueReference vr = var.valueReference;
  const fmi2String value = text.c_str();
  return check(api_->setString(component_, &vr, 1, &value), "fmi2SetString", &var);
}

Result<double> FmuSimulation::get(const ScalarVariable& var) {
  if (auto s = allowed("fmi2Get*", &var, true); !s) return std::unexpected(s.error());
  const fmi2ValueReference vr = var.valueReference;
  switch (var.type) {
    case VarType::Real: {
      double v = 0;
      if (auto s = check(api_->getReal(component_, &vr, 1, &v), "fmi2GetReal", &var); !s) return std::unexpected(s.error());
      return v;
    }
    case VarType::Integer:
    case VarType::Enumeration:
    case VarType::Boolean: {
      int v = 0;
      auto status = var.type == VarType::Boolean ? api_->getBoolean(component_, &vr, 1, &v)
                                                 : api_->getInteger(component_, &vr, 1, &v);
      if (auto s = check(status, var.type == VarType::Boolean ? "fmi2GetBoolean" : "fmi2GetInteger", &var); !s)
        return std::unexpected(s.error());
      return static_cast<double>(v);
    }
    case VarType::String: break;
  }
  return fail(ErrorCode::Unsupported, label() + ": variable '" + var.name + "' is a String, not a number");
}

Result<double> FmuSimulation::get(const std::string& name) {
  auto var = variable(name);
  if (!var) return std::unexpected(var.error());
  return get(**var);
}

Result<std::string> FmuSimulation::getString(const ScalarVariable& var) {
  if (auto s = allowed("fmi2GetString", &var, true); !s) return std::unexpected(s.error());
  if (var.type != VarType::String)
    return fail(ErrorCode::InvalidArgument, label() + ": variable '" + var.name + "' is a " + toString(var.type) + ", not a String");
  if (api_->getString == nullptr)
    return fail(ErrorCode::Unsupported, label() + ": the binary does not export fmi2GetString (variable '" + var.name + "')");
  const fmi2ValueReference vr = var.valueReference;
  fmi2String value = nullptr;
  if (auto s = check(api_->getString(component_, &vr, 1, &value), "fmi2GetString", &var); !s)
    return std::unexpected(s.error());
  return std::string(value != nullptr ? value : "");  // copied now: the FMU's buffer lives until its next call
}

Result<StepEnd> FmuSimulation::doStep(double h, std::optional<double> endTime) {
  if (auto s = allowed("fmi2DoStep", nullptr, false); !s) return std::unexpected(s.error());
  if (!std::isfinite(h) || !(h > 0))
    return fail(ErrorCode::InvalidArgument, label() + ": step size " + fmtTime(h) + " is not a finite number > 0");
  const double end = endTime.value_or(time_ + h);
  if (stopTime_ && end > *stopTime_ + 1e-9 * h)
    return fail(ErrorCode::InvalidArgument, label() + ": a step to t=" + fmtTime(end) + " would pass the stop time " +
                                                fmtTime(*stopTime_) + " given to fmi2SetupExperiment");
  const int status = guardedDoStep(h);
  if (status == fmi2OK || status == fmi2Warning) {
    time_ = end;
    return StepEnd{};
  }
  const std::string call = "fmi2DoStep(t=" + fmtTime(time_) + ", h=" + fmtTime(h) + ")";
  if (status == fmi2Discard) return afterDiscard(call);
  return std::unexpected(check(status, call).error());
}

int FmuSimulation::guardedDoStep(double h) {
  using Kind = InjectedStepFault::Kind;
  const bool inject = stepFault_.kind != Kind::None && time_ + h > stepFault_.atS + 1e-12;
  if (inject && stepFault_.kind != Kind::Crash) {
    std::lock_guard lock(api_->messageMutex);
    api_->lastMessage = std::string("fault injected by behavior.inject_fault (step: ") + toString(stepFault_.kind) +
                        ", at_s: " + fmtTime(stepFault_.atS) + ")";
    return stepFault_.kind == Kind::Error ? fmi2Error : fmi2Discard;
  }
  int status = fmi2Fatal;
  const int sig = guardedModelCall(
      [&] {
        if (inject) std::raise(SIGSEGV);  // as a model's bad pointer would, inside the call
        return static_cast<int>(api_->doStep(component_, time_, h, fmi2True));
      },
      status);
  return sig != 0 ? crashed(sig, "fmi2DoStep") : status;
}

// A crash in the model's code: no further call (fmi2Fatal), the instance abandoned.
int FmuSimulation::crashed(int signal, const char* call) {
  std::lock_guard lock(api_->messageMutex);
  api_->lastMessage = std::string("the model crashed in ") + call + " with " + signalDescription(signal) +
                      "; it is not called again (a model that corrupted memory first may still take the process down)";
  return fmi2Fatal;
}

// FMI 2.0 4.2.3: after fmi2Discard ask fmi2Terminated (does the FMU want to end?) and
// fmi2LastSuccessfulTime (how far did it get?); an FMU without these functions cannot say.
Result<StepEnd> FmuSimulation::afterDiscard(const std::string& call) {
  phase_ = FmuPhase::StepFailed;
  const std::string why = lastMessage();
  StepEnd end;
  end.kind = StepEnd::Kind::Discarded;
  std::string unknown;
  fmi2Boolean terminated = fmi2False;
  if (api_->getBooleanStatus == nullptr) {
    unknown = "it does not export fmi2GetBooleanStatus to say whether it ended";
  } else if (const int s = api_->getBooleanStatus(component_, fmi2Terminated, &terminated); s >= fmi2Error) {
    return std::unexpected(check(s, "fmi2GetBooleanStatus(fmi2Terminated)").error());
  } else if (s != fmi2OK && s != fmi2Warning) {
    terminated = fmi2False;
    unknown = std::string("fmi2GetBooleanStatus(fmi2Terminated) returned ") + statusName(s);
  }
  fmi2Real last = 0;
  const int rs = api_->getRealStatus != nullptr ? api_->getRealStatus(component_, fmi2LastSuccessfulTime, &last) : -1;
  if (rs >= fmi2Error) return std::unexpected(check(rs, "fmi2GetRealStatus(fmi2LastSuccessfulTime)").error());
  end.timeKnown = (rs == fmi2OK || rs == fmi2Warning) && std::isfinite(last) && last >= time_;
  if (end.timeKnown) time_ = last;
  const std::string reached = end.timeKnown ? "t=" + fmtTime(time_)
                                            : "somewhere after t=" + fmtTime(time_) + " (it cannot say: no fmi2GetRealStatus)";
  if (terminated == fmi2True) {
    end.kind = StepEnd::Kind::Terminated;
    end.reason = label() + ": the FMU ended the simulation at " + reached + " (" + call +
                 " returned fmi2Discard, fmi2Terminated is true)";
  } else {
    end.reason = label() + ": " + call + " returned fmi2Discard: the FMU got only to " + reached +
                 (unknown.empty() ? " and does not ask to end" : " and " + unknown) +
                 "; stopped there (this host does not retry a step)";
  }
  if (!why.empty()) end.reason += ": " + why;
  return end;
}

Status FmuSimulation::step(double stepSize) {
  auto end = doStep(stepSize);
  if (!end) return std::unexpected(end.error());
  if (end->kind != StepEnd::Kind::Completed) return fail(ErrorCode::Internal, end->reason);
  return {};
}

void FmuSimulation::bindOutputs(std::vector<const ScalarVariable*> vars) {
  real_ = {};
  integer_ = {};
  boolean_ = {};
  for (std::size_t slot = 0; slot < vars.size(); ++slot) {
    const ScalarVariable* v = vars[slot];
    Bound& b = v->type == VarType::Real      ? real_
               : v->type == VarType::Boolean ? boolean_
                                             : integer_;
    if (v->type == VarType::String) continue;  // not a number: read by getString
    b.vrs.push_back(v->valueReference);
    b.slots.push_back(slot);
  }
  realBuf_.assign(real_.vrs.size(), 0.0);
  intBuf_.assign(std::max(integer_.vrs.size(), boolean_.vrs.size()), 0);
}

Status FmuSimulation::readOutputs(std::span<double> out) {
  if (auto s = allowed("fmi2Get*", nullptr, true); !s) return s;
  if (!real_.vrs.empty()) {
    if (auto s = check(api_->getReal(component_, real_.vrs.data(), real_.vrs.size(), realBuf_.data()), "fmi2GetReal"); !s)
      return s;
    for (std::size_t k = 0; k < real_.slots.size(); ++k) out[real_.slots[k]] = realBuf_[k];
  }
  if (!integer_.vrs.empty()) {
    if (auto s = check(api_->getInteger(component_, integer_.vrs.data(), integer_.vrs.size(), intBuf_.data()),
                       "fmi2GetInteger");
        !s)
      return s;
    for (std::size_t k = 0; k < integer_.slots.size(); ++k) out[integer_.slots[k]] = intBuf_[k];
  }
  if (!boolean_.vrs.empty()) {
    if (auto s = check(api_->getBoolean(component_, boolean_.vrs.data(), boolean_.vrs.size(), intBuf_.data()),
                       "fmi2GetBoolean");
        !s)
      return s;
    for (std::size_t k = 0; k < boolean_.slots.size(); ++k) out[boolean_.slots[k]] = intBuf_[k];
  }
  return {};
}

}  // namespace imp::behavior
