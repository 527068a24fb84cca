#pragma once
// The few parts of 3D Systems' HD API (OpenHaptics, libHD.so) the bridge uses,
// declared here so that imp builds without the SDK: the library is dlopened at run
// time. Values from the SDK's hdDefines.h as published in its reference manual.
#include <string>

#include "hal/result.hpp"

namespace imp::drivers::openhaptics {

using HHD = unsigned int;
using HDenum = unsigned int;
using HDerror = unsigned int;
using HDCallbackCode = unsigned int;
using HDSchedulerHandle = unsigned long;
using HDushort = unsigned short;

struct HDErrorInfo {
  HDerror errorCode;
  int internalErrorCode;
  HHD hHD;
};

using HDSchedulerCallback = HDCallbackCode (*)(void* userData);

constexpr const char* HD_DEFAULT_DEVICE = nullptr;
constexpr HHD HD_INVALID_HANDLE = 0xFFFFFFFF;
constexpr HDerror HD_SUCCESS = 0x0000;
constexpr HDCallbackCode HD_CALLBACK_DONE = 0, HD_CALLBACK_CONTINUE = 1;
constexpr HDushort HD_DEFAULT_SCHEDULER_PRIORITY = 0x7fff;  // (max + min) / 2
constexpr HDenum HD_CURRENT_BUTTONS = 0x2000;
constexpr HDenum HD_CURRENT_POSITION = 0x2050;   // 3 doubles, mm
constexpr HDenum HD_CURRENT_VELOCITY = 0x2051;   // 3 doubles, mm/s
constexpr HDenum HD_CURRENT_TRANSFORM = 0x2052;  // 16 doubles, column-major, mm
constexpr HDenum HD_CURRENT_JOINT_ANGLES = 0x2100;   // 3 doubles, rad
constexpr HDenum HD_CURRENT_GIMBAL_ANGLES = 0x2150;  // 3 doubles, rad
constexpr HDenum HD_CURRENT_FORCE = 0x2700;          // 3 doubles, N
constexpr HDenum HD_FORCE_OUTPUT = 0x4000;

// The entry points, looked up by name.
struct HdApi {
  void* library = nullptr;
  HHD (*initDevice)(const char*) = nullptr;
  void (*disableDevice)(HHD) = nullptr;
  void (*makeCurrentDevice)(HHD) = nullptr;
  void (*enable)(HDenum) = nullptr;
  void (*startScheduler)() = nullptr;
  void (*stopScheduler)() = nullptr;
  HDSchedulerHandle (*scheduleAsynchronous)(HDSchedulerCallback, void*, HDushort) = nullptr;
  void (*unschedule)(HDSchedulerHandle) = nullptr;
  void (*beginFrame)(HHD) = nullptr;
  void (*endFrame)(HHD) = nullptr;
  void (*getDoublev)(HDenum, double*) = nullptr;
  void (*getIntegerv)(HDenum, int*) = nullptr;
  void (*setDoublev)(HDenum, const double*) = nullptr;
  HDErrorInfo (*getError)() = nullptr;
  const char* (*getErrorString)(HDerror) = nullptr;  // optional
};

// dlopen(path) and every symbol above; NotFound ("not installed") when the library
// is absent, naming `key` (the config key that chose the path).
Result<HdApi> loadHdApi(const std::string& path, const std::string& key);

// "HD error 0x0201 (<the library's string>)".
std::string describeHdError(const HdApi& api, const HDErrorInfo& e);

}  // namespace imp::drivers::openhaptics
