#include "drivers/openhaptics/hd_api.hpp"

#include <dlfcn.h>

#include <cstdio>

namespace imp::drivers::openhaptics {
namespace {

template <class F>
bool bind(void* lib, const char* name, F& out) {
  out = reinterpret_cast<F>(dlsym(lib, name));
  return out != nullptr;
}

}  // namespace

Result<HdApi> loadHdApi(const std::string& path, const std::string& key) {
  HdApi api;
  api.library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (api.library == nullptr) {
    const char* why = dlerror();
    return fail(ErrorCode::NotFound, key + ": OpenHaptics is not installed ('" + path + "' did not load: " +
                                         (why ? why : "unknown") + "); install 3D Systems' OpenHaptics or set " + key);
  }
  const char* missing = nullptr;
  auto need = [&](const char* name, auto& fn) { if (!missing && !bind(api.library, name, fn)) missing = name; };
  need("hdInitDevice", api.initDevice);
  need("hdDisableDevice", api.disableDevice);
  need("hdMakeCurrentDevice", api.makeCurrentDevice);
  need("hdEnable", api.enable);
  need("hdStartScheduler", api.startScheduler);
  need("hdStopScheduler", api.stopScheduler);
  need("hdScheduleAsynchronous", api.scheduleAsynchronous);
  need("hdUnschedule", api.unschedule);
  need("hdBeginFrame", api.beginFrame);
  need("hdEndFrame", api.endFrame);
  need("hdGetDoublev", api.getDoublev);
  need("hdGetIntegerv", api.getIntegerv);
  need("hdSetDoublev", api.setDoublev);
  need("hdGetError", api.getError);
  if (missing) {
    dlclose(api.library);
    return fail(ErrorCode::Unsupported, key + ": '" + path + "' lacks " + missing + " (not the HD API?)");
  }
  bind(api.library, "hdGetErrorString", api.getErrorString);
  return api;
}

std::string describeHdError(const HdApi& api, const HDErrorInfo& e) {
  char code[48];
  std::snprintf(code, sizeof code, "HD error 0x%04x (internal %d)", e.errorCode, e.internalErrorCode);
  const char* text = api.getErrorString ? api.getErrorString(e.errorCode) : nullptr;
  return text ? std::string(code) + ": " + text : std::string(code);
}

}  // namespace imp::drivers::openhaptics
