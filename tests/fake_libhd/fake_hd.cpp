// A stand-in for 3D Systems' libHD.so: the HD entry points the openhaptics bridge
// dlopens, over a simulated stylus, plus fakehd_* controls for the tests. Its
// scheduler is a thread calling the callbacks every millisecond, as HD's does.
// Codes and behaviour from the OpenHaptics 3.30 headers: HD/hdDefines.h (error
// codes, HD_CALIBRATION_*, HD_NOMINAL_MAX_*), HD/hdDevice.h (hdGetError pops a stack,
// most recent first; hdCheckCalibration / hdUpdateCalibration). The defaults for the
// force limits are a Touch's data sheet figures (3.3 N peak, 0.88 N continuous).
#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace {

struct ErrorInfo {
  unsigned errorCode;
  int internalErrorCode;
  unsigned hHD;
};
using Callback = unsigned (*)(void*);

std::mutex m;  // the fake's state; the callback runs with it released
double position[3] = {10, 20, 30}, joints[3] = {0.1, 0.2, 0.3}, gimbal[3] = {0.4, 0.5, 0.6}, force[3] = {};
int buttons = 0;
bool forceEnabled = false, inFrame = false, initialised = false;
std::vector<unsigned> errors;  // hdGetError's stack: back() is the most recent
unsigned calibration = 0x5000;  // HD_CALIBRATION_OK
int calibrationStyles = 1 << 2;  // HD_CALIBRATION_INKWELL, as a Touch
double nominalMaxForce = 3.3, nominalContinuousForce = 0.88;
std::vector<unsigned> updateCalls;  // the styles hdUpdateCalibration got
long zeroForceFrames = 0;  // frames (force enabled) whose HD_CURRENT_FORCE was zero
std::vector<std::pair<Callback, void*>> callbacks;
std::atomic<bool> running{false}, frozen{false};
std::atomic<long> ticks{0};
std::thread scheduler;

void runScheduler() {
  while (running) {
    if (!frozen) {
      std::vector<std::pair<Callback, void*>> now;
      { std::lock_guard l(m); now = callbacks; }
      std::vector<std::pair<Callback, void*>> keep;
      for (auto& c : now)
        if (c.first(c.second) == 1) keep.push_back(c);
      { std::lock_guard l(m); callbacks = keep; }
      ++ticks;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace

extern "C" {

unsigned hdInitDevice(const char* name) {
  std::lock_guard l(m);
  if (name != nullptr && std::strcmp(name, "absent") == 0) { errors.push_back(0x0302); return 0xFFFFFFFF; }  // HD_COMM_ERROR
  initialised = true;
  return 1;
}
void hdDisableDevice(unsigned) { std::lock_guard l(m); initialised = false; }
void hdMakeCurrentDevice(unsigned) {}
void hdEnable(unsigned cap) { if (cap == 0x4000) { std::lock_guard l(m); forceEnabled = true; } }
void hdStartScheduler() { if (!running.exchange(true)) scheduler = std::thread(runScheduler); }
void hdStopScheduler() { if (running.exchange(false) && scheduler.joinable()) scheduler.join(); }
unsigned long hdScheduleAsynchronous(Callback cb, void* data, unsigned short) {
  std::lock_guard l(m);
  callbacks.emplace_back(cb, data);
  return callbacks.size();
}
void hdUnschedule(unsigned long) { std::lock_guard l(m); callbacks.clear(); }
void hdBeginFrame(unsigned) { std::lock_guard l(m); inFrame = true; }
void hdEndFrame(unsigned) { std::lock_guard l(m); inFrame = false; }
void hdGetDoublev(unsigned what, double* out) {
  std::lock_guard l(m);
  const double* src = what == 0x2050 ? position : what == 0x2100 ? joints : what == 0x2150 ? gimbal : nullptr;
  if (src) { std::memcpy(out, src, 3 * sizeof(double)); return; }
  if (what == 0x2603) { *out = nominalMaxForce; return; }         // HD_NOMINAL_MAX_FORCE
  if (what == 0x2604) { *out = nominalContinuousForce; return; }  // HD_NOMINAL_MAX_CONTINUOUS_FORCE
  if (what == 0x2051) { out[0] = out[1] = out[2] = 0; return; }
  if (what == 0x2052) { for (int i = 0; i < 16; ++i) out[i] = (i % 5 == 0) ? 1 : 0; for (int i = 0; i < 3; ++i) out[12 + i] = position[i]; }
}
void hdGetIntegerv(unsigned what, int* out) {
  std::lock_guard l(m);
  if (what == 0x2000) *out = buttons;
  if (what == 0x2555) *out = calibrationStyles;  // HD_CALIBRATION_STYLE
}
void hdSetDoublev(unsigned what, const double* in) {
  std::lock_guard l(m);
  if (what == 0x2700 && inFrame && forceEnabled) {
    std::memcpy(force, in, sizeof force);
    if (in[0] == 0 && in[1] == 0 && in[2] == 0) ++zeroForceFrames;
  }
}
ErrorInfo hdGetError() {
  std::lock_guard l(m);
  if (errors.empty()) return ErrorInfo{0, 0, 1};
  const unsigned code = errors.back();
  errors.pop_back();
  return ErrorInfo{code, 0, 1};
}
const char* hdGetErrorString(unsigned code) {
  switch (code) {
    case 0x0201: return "fake: exceeded max force";
    case 0x0302: return "fake: communication error";
    default: return "fake error";
  }
}
unsigned hdCheckCalibration() { std::lock_guard l(m); return calibration; }
// An update with a supported automatic style calibrates a device that needed one.
void hdUpdateCalibration(unsigned style) {
  std::lock_guard l(m);
  updateCalls.push_back(style);
  if (calibration == 0x5001 && (style & calibrationStyles) != 0) calibration = 0x5000;
}

// Test controls.
void fakehd_set_position(double x, double y, double z) { std::lock_guard l(m); position[0] = x, position[1] = y, position[2] = z; }
void fakehd_set_buttons(int b) { std::lock_guard l(m); buttons = b; }
void fakehd_get_force(double* out) { std::lock_guard l(m); std::memcpy(out, force, sizeof force); }
void fakehd_fail(unsigned code) { std::lock_guard l(m); errors.push_back(code); }
void fakehd_set_calibration(unsigned state, int styles) { std::lock_guard l(m); calibration = state, calibrationStyles = styles; }
void fakehd_set_nominal_forces(double peak, double continuous) { std::lock_guard l(m); nominalMaxForce = peak, nominalContinuousForce = continuous; }
long fakehd_zero_force_frames() { std::lock_guard l(m); return zeroForceFrames; }
int fakehd_update_calls(unsigned* last) {
  std::lock_guard l(m);
  if (last && !updateCalls.empty()) *last = updateCalls.back();
  return static_cast<int>(updateCalls.size());
}
// Back to a calibrated Touch with no errors queued (state outlives each test's device).
void fakehd_reset() {
  std::lock_guard l(m);
  errors.clear(), updateCalls.clear();
  calibration = 0x5000, calibrationStyles = 1 << 2;
  nominalMaxForce = 3.3, nominalContinuousForce = 0.88;
}
void fakehd_freeze(int on) { frozen = on != 0; }
long fakehd_ticks() { return ticks; }
}
