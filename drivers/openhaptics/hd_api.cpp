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
  need("hdCheckCalibration", api.checkCalibration);
  need("hdUpdateCalibration", api.updateCalibration);
  if (missing) {
    dlclose(api.library);
    return fail(ErrorCode::Unsupported, key + ": '" + path + "' lacks " + missing + " (not the HD API?)");
  }
  bind(api.library, "hdGetErrorString", api.getErrorString);
  return api;
}

std::string describeHdError(const HdApi& api, const HDErrorInfo& e) {
  char code[96];
  const char* name = hdErrorName(e.errorCode);
  std::snprintf(code, sizeof code, "HD error 0x%04x %s(internal %d)", e.errorCode, name ? name : "", e.internalErrorCode);
  const char* text = api.getErrorString ? api.getErrorString(e.errorCode) : nullptr;
  return text ? std::string(code) + ": " + text : std::string(code);
}

HdErrorKind classifyHdError(HDerror code) {
  switch (code) {
    case HD_WARM_MOTORS: case HD_EXCEEDED_MAX_FORCE: case HD_EXCEEDED_MAX_FORCE_IMPULSE:
    case HD_EXCEEDED_MAX_VELOCITY: case HD_FORCE_ERROR:
      return HdErrorKind::Force;
    case HD_COMM_ERROR: case HD_COMM_CONFIG_ERROR: case HD_TIMER_ERROR:
    case HD_INVALID_PRIORITY: case HD_SCHEDULER_FULL: case HD_DEVICE_FAULT:
      return HdErrorKind::Fatal;
    default:
      return HdErrorKind::Other;
  }
}

const char* hdErrorName(HDerror code) {
  struct Name { HDerror code; const char* name; };
  static constexpr Name kNames[] = {
      {HD_INVALID_ENUM, "HD_INVALID_ENUM"}, {HD_INVALID_VALUE, "HD_INVALID_VALUE"},
      {HD_INVALID_OPERATION, "HD_INVALID_OPERATION"}, {HD_INVALID_INPUT_TYPE, "HD_INVALID_INPUT_TYPE"},
      {HD_BAD_HANDLE, "HD_BAD_HANDLE"}, {HD_WARM_MOTORS, "HD_WARM_MOTORS"},
      {HD_EXCEEDED_MAX_FORCE, "HD_EXCEEDED_MAX_FORCE"}, {HD_EXCEEDED_MAX_FORCE_IMPULSE, "HD_EXCEEDED_MAX_FORCE_IMPULSE"},
      {HD_EXCEEDED_MAX_VELOCITY, "HD_EXCEEDED_MAX_VELOCITY"}, {HD_FORCE_ERROR, "HD_FORCE_ERROR"},
      {HD_DEVICE_FAULT, "HD_DEVICE_FAULT"}, {HD_DEVICE_ALREADY_INITIATED, "HD_DEVICE_ALREADY_INITIATED"},
      {HD_COMM_ERROR, "HD_COMM_ERROR"}, {HD_COMM_CONFIG_ERROR, "HD_COMM_CONFIG_ERROR"},
      {HD_TIMER_ERROR, "HD_TIMER_ERROR"}, {HD_ILLEGAL_BEGIN, "HD_ILLEGAL_BEGIN"}, {HD_ILLEGAL_END, "HD_ILLEGAL_END"},
      {HD_FRAME_ERROR, "HD_FRAME_ERROR"}, {HD_INVALID_PRIORITY, "HD_INVALID_PRIORITY"},
      {HD_SCHEDULER_FULL, "HD_SCHEDULER_FULL"}, {HD_INVALID_LICENSE, "HD_INVALID_LICENSE"}};
  for (const Name& n : kNames)
    if (n.code == code) return n.name;
  return nullptr;
}

int pickCalibrationStyle(int supported) {
  for (int style : {HD_CALIBRATION_AUTO, HD_CALIBRATION_INKWELL, HD_CALIBRATION_ENCODER_RESET})
    if (supported & style) return style;
  return 0;
}

}  // namespace imp::drivers::openhaptics
