#include "runtime/behavior/fmu_simulation.hpp"

#include <dlfcn.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>

#include "runtime/behavior/fmi2.h"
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

}  // namespace

Result<std::unique_ptr<FmuSimulation>> FmuSimulation::open(const std::string& fmuPath, const FmuOptions& options) {
  auto archive = FmuArchive::open(fmuPath);
  if (!archive) return std::unexpected(archive.error());
  std::unique_ptr<FmuSimulation> sim(new FmuSimulation());
  sim->archive_ = std::move(*archive);
  sim->api_ = std::make_unique<Api>();
  sim->api_->instanceName = options.instanceName;
  sim->api_->label = fmuPath;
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
  auto bind = [&](auto& slot, const char* name) {
    slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(dlsym(library_, name));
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
  const auto& de = model().defaultExperiment;
  time_ = options.startTime.value_or(de.startTime.value_or(0.0));
  const std::optional<double> stop = options.stopTime ? options.stopTime : de.stopTime;
  if (auto s = check(a.setupExperiment(component_, fmi2False, 0.0, time_, stop ? fmi2True : fmi2False, stop.value_or(0)),
                     "fmi2SetupExperiment");
      !s)
    return s;
  if (auto s = check(a.enterInit(component_), "fmi2EnterInitializationMode"); !s) return s;
  for (const auto& [name, value] : options.initialValues) {
    auto var = variable(name);
    if (!var) return std::unexpected(var.error());
    if (auto s = set(**var, value); !s) return s;
  }
  if (auto s = check(a.exitInit(component_), "fmi2ExitInitializationMode"); !s) return s;
  initialized_ = true;
  return {};
}

FmuSimulation::~FmuSimulation() {
  if (component_ != nullptr) {
    if (initialized_) api_->terminate(component_);
    api_->freeInstance(component_);
  }
  if (library_ != nullptr) dlclose(library_);
}

std::string FmuSimulation::lastMessage() const {
  std::lock_guard lock(api_->messageMutex);
  return api_->lastMessage;
}

Status FmuSimulation::check(int status, const std::string& call, const ScalarVariable* var) const {
  if (status == fmi2OK || status == fmi2Warning) return {};
  std::string message = label() + ": " + call;
  if (var != nullptr) message += " of variable '" + var->name + "'";
  message += std::string(" returned ") + statusName(status);
  if (const std::string why = lastMessage(); !why.empty()) message += ": " + why;
  return fail(ErrorCode::Internal, message);
}

Result<const ScalarVariable*> FmuSimulation::variable(const std::string& name) const {
  if (const ScalarVariable* v = model().find(name)) return v;
  return fail(ErrorCode::NotFound, "FMU '" + label() + "' has no variable '" + name + "'");
}

Status FmuSimulation::set(const ScalarVariable& var, double value) {
  const fmi2ValueReference vr = var.valueReference;
  switch (var.type) {
    case VarType::Real: return check(api_->setReal(component_, &vr, 1, &value), "fmi2SetReal", &var);
    case VarType::Integer:
    case VarType::Enumeration: {
      const fmi2Integer v = static_cast<fmi2Integer>(std::lround(value));
      return check(api_->setInteger(component_, &vr, 1, &v), "fmi2SetInteger", &var);
    }
    case VarType::Boolean: {
      const fmi2Boolean v = value != 0.0 ? fmi2True : fmi2False;
      return check(api_->setBoolean(component_, &vr, 1, &v), "fmi2SetBoolean", &var);
    }
    case VarType::String: break;
  }
  return fail(ErrorCode::Unsupported, label() + ": variable '" + var.name + "' is a String, which events cannot set");
}

Result<double> FmuSimulation::get(const ScalarVariable& var) {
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

Status FmuSimulation::step(double stepSize) {
  if (auto s = check(api_->doStep(component_, time_, stepSize, fmi2True),
                     "fmi2DoStep(t=" + std::to_string(time_) + ", h=" + std::to_string(stepSize) + ")");
      !s)
    return s;
  time_ += stepSize;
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
    if (v->type == VarType::String) continue;  // not a number: its slot stays NaN
    b.vrs.push_back(v->valueReference);
    b.slots.push_back(slot);
  }
  realBuf_.assign(real_.vrs.size(), 0.0);
  intBuf_.assign(std::max(integer_.vrs.size(), boolean_.vrs.size()), 0);
}

Status FmuSimulation::readOutputs(std::span<double> out) {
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
