#pragma once
// The few parts of 3D Systems' HD API (OpenHaptics, libHD.so) the bridge uses,
// declared here so that imp builds without the SDK: the library is dlopened at run
// time. Values from the SDK's HD/hdDefines.h (OpenHaptics 3.30), signatures from
// HD/hdDevice.h.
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
// Function errors
constexpr HDerror HD_INVALID_ENUM = 0x0100, HD_INVALID_VALUE = 0x0101, HD_INVALID_OPERATION = 0x0102,
                  HD_INVALID_INPUT_TYPE = 0x0103, HD_BAD_HANDLE = 0x0104;
// Force errors
constexpr HDerror HD_WARM_MOTORS = 0x0200, HD_EXCEEDED_MAX_FORCE = 0x0201, HD_EXCEEDED_MAX_FORCE_IMPULSE = 0x0202,
                  HD_EXCEEDED_MAX_VELOCITY = 0x0203, HD_FORCE_ERROR = 0x0204;
// Device errors
constexpr HDerror HD_DEVICE_FAULT = 0x0300, HD_DEVICE_ALREADY_INITIATED = 0x0301, HD_COMM_ERROR = 0x0302,
                  HD_COMM_CONFIG_ERROR = 0x0303, HD_TIMER_ERROR = 0x0304;
// Haptic rendering context
constexpr HDerror HD_ILLEGAL_BEGIN = 0x0400, HD_ILLEGAL_END = 0x0401, HD_FRAME_ERROR = 0x0402;
// Scheduler errors
constexpr HDerror HD_INVALID_PRIORITY = 0x0500, HD_SCHEDULER_FULL = 0x0501;
// Licensing errors
constexpr HDerror HD_INVALID_LICENSE = 0x0600;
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
constexpr HDenum HD_CALIBRATION_STYLE = 0x2555;             // int: the HD_CALIBRATION_* styles the device supports
constexpr HDenum HD_NOMINAL_MAX_FORCE = 0x2603;             // double, N
constexpr HDenum HD_NOMINAL_MAX_CONTINUOUS_FORCE = 0x2604;  // double, N
// hdCheckCalibration's answers, and the styles (bits) hdUpdateCalibration takes.
constexpr HDenum HD_CALIBRATION_OK = 0x5000, HD_CALIBRATION_NEEDS_UPDATE = 0x5001, HD_CALIBRATION_NEEDS_MANUAL_INPUT = 0x5002;
constexpr int HD_CALIBRATION_ENCODER_RESET = 1 << 0, HD_CALIBRATION_AUTO = 1 << 1, HD_CALIBRATION_INKWELL = 1 << 2;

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
  HDenum (*checkCalibration)() = nullptr;
  void (*updateCalibration)(HDenum style) = nullptr;
  const char* (*getErrorString)(HDerror) = nullptr;  // optional
};

// dlopen(path) and every symbol above; NotFound ("not installed") when the library
// is absent, naming `key` (the config key that chose the path).
Result<HdApi> loadHdApi(const std::string& path, const std::string& key);

// "HD error 0x0201 (<the library's string>)".
std::string describeHdError(const HdApi& api, const HDErrorInfo& e);

// What an error means for the servo loop, as the SDK's utilities decide it
// (HDU/hduError.h, hduError.cpp): hduIsSchedulerError's codes (HD_COMM_ERROR,
// HD_COMM_CONFIG_ERROR, HD_TIMER_ERROR, HD_INVALID_PRIORITY, HD_SCHEDULER_FULL)
// "would prevent proper operation of the servo loop" and the SDK's examples end the
// callback on them; hduIsForceError's (HD_WARM_MOTORS, HD_EXCEEDED_MAX_FORCE,
// HD_EXCEEDED_MAX_VELOCITY, HD_FORCE_ERROR) happen in normal use and are recovered
// from. HD_EXCEEDED_MAX_FORCE_IMPULSE is in hdDefines.h's force group too. Our one
// addition: HD_DEVICE_FAULT also ends servoing, since nothing says forces are safe
// after it. Every other code (API misuse, frames, licence) leaves the loop running.
enum class HdErrorKind { Force, Fatal, Other };
HdErrorKind classifyHdError(HDerror code);
const char* hdErrorName(HDerror code);  // "HD_EXCEEDED_MAX_FORCE", or nullptr if unknown

// Which style hdUpdateCalibration gets: of the supported ones (HD_CALIBRATION_STYLE),
// auto before inkwell before encoder reset, the order the SDK examples pick in.
int pickCalibrationStyle(int supported);

}  // namespace imp::drivers::openhaptics
