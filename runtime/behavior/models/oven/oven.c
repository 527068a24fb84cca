/* The microwave + electric oven of dissertation 5.3.1 as an FMI 2.0 co-simulation FMU: a knob
   sets the timer, 14 buttons (start, stop, functions, temperature, power, light, clock), the LCD
   shows time, temperature and power. Buttons, the door and the knob's detents are Integer
   counters (the host adds 1 per press, +/-1 per detent), so no event inside a step is lost. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FMI2_DECLARE_EXPORTS
#include "runtime/behavior/fmi2.h"

#define GUID "{9c2d41e7-5b8a-4f3c-b6e0-7a1d3c5e8f92}"

enum {
  VR_START = 0, VR_STOP, VR_MICROWAVE, VR_GRILL, VR_CONVECTION, VR_COMBI_GRILL, VR_COMBI_CONVECTION, VR_DEFROST,
  VR_TEMP_UP, VR_TEMP_DOWN, VR_POWER_UP, VR_POWER_DOWN, VR_LIGHT, VR_CLOCK, VR_DOOR, VR_KNOB,
  N_COUNTERS,
  VR_HEAT_RATE = 20, VR_COOL_RATE, VR_AMBIENT,
  VR_MODE = 30, VR_FUNCTION, VR_MD, VR_MU, VR_SD, VR_SU, VR_COLON, VR_LCD_TEMP, VR_LCD_POWER,
  VR_ICON_MICRO, VR_ICON_GRILL, VR_ICON_FAN, VR_ICON_DEFROST, VR_LAMP, VR_DOOR_OPEN, VR_TURNTABLE, VR_BEEP,
  VR_CAVITY_TEMPERATURE, VR_TIMER, VR_SETPOINT, VR_POWER_W,
  VR_COUNT
};

enum { MODE_IDLE = 0, MODE_SETTING, MODE_COOKING, MODE_PAUSED, MODE_DONE };
enum { FN_NONE = 0, FN_MICROWAVE, FN_GRILL, FN_CONVECTION, FN_COMBI_GRILL, FN_COMBI_CONVECTION, FN_DEFROST };

static const int kPowers[] = {90, 180, 360, 600, 800, 1000};
#define N_POWERS 6
static const int kMaxTimer = 5400; /* 90 min */
static const int kGrillTemp = 230, kMinTemp = 100, kMaxTemp = 230, kDefrostPower = 180;

typedef enum { T_NONE, T_REAL, T_INTEGER, T_BOOLEAN } VarType;

typedef struct {
  fmi2CallbackFunctions cb;
  char name[128];
  int loggingOn;
  double time;
  double r[VR_COUNT];
  int i[VR_COUNT];
  int last[N_COUNTERS];
  int powerIndex, showClock, lightOn;
  double secondAccum;
} Oven;

static VarType typeOf(fmi2ValueReference vr) {
  if (vr < N_COUNTERS) return T_INTEGER;
  if (vr >= VR_HEAT_RATE && vr <= VR_AMBIENT) return T_REAL;
  if (vr == VR_CAVITY_TEMPERATURE) return T_REAL;
  if (vr == VR_COLON || (vr >= VR_ICON_MICRO && vr <= VR_TURNTABLE)) return T_BOOLEAN;
  if (vr >= VR_MODE && vr < VR_COUNT) return T_INTEGER;
  return T_NONE;
}
static int isSettable(fmi2ValueReference vr) { return vr < N_COUNTERS || (vr >= VR_HEAT_RATE && vr <= VR_AMBIENT); }

static void logMsg(Oven* o, fmi2Status status, const char* message) {
  if (o->cb.logger != NULL && (o->loggingOn || status >= fmi2Warning))
    o->cb.logger(o->cb.componentEnvironment, o->name, status, status >= fmi2Error ? "logStatusError" : "logEvents",
                 "%s", message);
}

static void setDefaults(Oven* o) {
  memset(o->r, 0, sizeof o->r);
  memset(o->i, 0, sizeof o->i);
  memset(o->last, 0, sizeof o->last);
  o->r[VR_HEAT_RATE] = 2.0;
  o->r[VR_COOL_RATE] = 0.2;
  o->r[VR_AMBIENT] = 20.0;
  o->r[VR_CAVITY_TEMPERATURE] = 20.0;
  o->powerIndex = 4; /* 800 W */
  o->i[VR_SETPOINT] = 180;
  o->showClock = 1;
  o->lightOn = 0;
  o->secondAccum = 0;
}

static int isMicro(int fn) { return fn == FN_MICROWAVE || fn == FN_COMBI_GRILL || fn == FN_COMBI_CONVECTION; }
static int isConvection(int fn) { return fn == FN_CONVECTION || fn == FN_COMBI_CONVECTION; }
static int heats(int fn) { return fn == FN_GRILL || fn == FN_CONVECTION || fn == FN_COMBI_GRILL || fn == FN_COMBI_CONVECTION; }

static int knobStepUp(int t) { return t < 600 ? 10 : (t < 1800 ? 30 : 60); }
static int knobStepDown(int t) { return t <= 600 ? 10 : (t <= 1800 ? 30 : 60); }

static void resetToIdle(Oven* o) {
  o->i[VR_MODE] = MODE_IDLE;
  o->i[VR_FUNCTION] = FN_NONE;
  o->i[VR_TIMER] = 0;
  o->powerIndex = 4;
  o->i[VR_SETPOINT] = 180;
  o->secondAccum = 0;
}

static void selectFunction(Oven* o, int fn) {
  const int mode = o->i[VR_MODE];
  if (mode == MODE_COOKING) return; /* stop first */
  if (mode == MODE_DONE) resetToIdle(o);
  o->i[VR_FUNCTION] = fn;
  o->i[VR_MODE] = MODE_SETTING;
}

static void startPressed(Oven* o) {
  int* mode = &o->i[VR_MODE];
  if (o->i[VR_DOOR_OPEN]) {
    logMsg(o, fmi2OK, "start ignored: the door is open");
    return;
  }
  if (*mode == MODE_COOKING) { /* +30 s while cooking */
    o->i[VR_TIMER] += 30;
    if (o->i[VR_TIMER] > kMaxTimer) o->i[VR_TIMER] = kMaxTimer;
    return;
  }
  if (*mode == MODE_DONE) resetToIdle(o);
  if (o->i[VR_FUNCTION] == FN_NONE) { /* express start: full microwave power */
    o->i[VR_FUNCTION] = FN_MICROWAVE;
    o->powerIndex = N_POWERS - 1;
  }
  if (o->i[VR_TIMER] == 0) o->i[VR_TIMER] = 30;
  *mode = MODE_COOKING;
}

static void onPress(Oven* o, int counter, int direction) {
  int* mode = &o->i[VR_MODE];
  const int fn = o->i[VR_FUNCTION];
  switch (counter) {
    case VR_START: startPressed(o); break;
    case VR_STOP:
      if (*mode == MODE_COOKING) *mode = MODE_PAUSED;
      else resetToIdle(o);
      break;
    case VR_MICROWAVE: selectFunction(o, FN_MICROWAVE); break;
    case VR_GRILL: selectFunction(o, FN_GRILL); break;
    case VR_CONVECTION: selectFunction(o, FN_CONVECTION); break;
    case VR_COMBI_GRILL: selectFunction(o, FN_COMBI_GRILL); break;
    case VR_COMBI_CONVECTION: selectFunction(o, FN_COMBI_CONVECTION); break;
    case VR_DEFROST: selectFunction(o, FN_DEFROST); break;
    case VR_TEMP_UP:
    case VR_TEMP_DOWN:
      if (!isConvection(fn) || *mode == MODE_DONE) break;
      o->i[VR_SETPOINT] += counter == VR_TEMP_UP ? 10 : -10;
      if (o->i[VR_SETPOINT] > kMaxTemp) o->i[VR_SETPOINT] = kMaxTemp;
      if (o->i[VR_SETPOINT] < kMinTemp) o->i[VR_SETPOINT] = kMinTemp;
      break;
    case VR_POWER_UP:
    case VR_POWER_DOWN:
      if (!isMicro(fn) || *mode == MODE_DONE) break;
      o->powerIndex += counter == VR_POWER_UP ? 1 : -1;
      if (o->powerIndex >= N_POWERS) o->powerIndex = N_POWERS - 1;
      if (o->powerIndex < 0) o->powerIndex = 0;
      break;
    case VR_LIGHT: o->lightOn = !o->lightOn; break;
    case VR_CLOCK:
      if (*mode == MODE_IDLE) o->showClock = !o->showClock;
      break;
    case VR_DOOR:
      o->i[VR_DOOR_OPEN] = !o->i[VR_DOOR_OPEN];
      if (o->i[VR_DOOR_OPEN] && *mode == MODE_COOKING) *mode = MODE_PAUSED;
      if (o->i[VR_DOOR_OPEN] && *mode == MODE_DONE) resetToIdle(o);
      break;
    case VR_KNOB: {
      if (*mode == MODE_DONE) resetToIdle(o);
      if (*mode == MODE_IDLE) *mode = MODE_SETTING;
      int* t = &o->i[VR_TIMER];
      *t += direction > 0 ? knobStepUp(*t) : -knobStepDown(*t);
      if (*t > kMaxTimer) *t = kMaxTimer;
      if (*t < 0) *t = 0;
      break;
    }
    default: break;
  }
}

static void setDigits(Oven* o, int a, int b, int c, int d, int colon) {
  o->i[VR_MD] = a;
  o->i[VR_MU] = b;
  o->i[VR_SD] = c;
  o->i[VR_SU] = d;
  o->i[VR_COLON] = colon;
}

static void updateOutputs(Oven* o) {
  const int mode = o->i[VR_MODE], fn = o->i[VR_FUNCTION];
  if (mode == MODE_IDLE) {
    if (o->showClock) { /* the clock: 12:00 at t = 0 */
      const int minutes = (12 * 60 + (int)(o->time / 60.0)) % (24 * 60);
      setDigits(o, minutes / 600, (minutes / 60) % 10, (minutes % 60) / 10, minutes % 10, 1);
    } else {
      setDigits(o, -1, -1, -1, -1, 0);
    }
  } else {
    const int t = o->i[VR_TIMER], m = t / 60, s = t % 60;
    setDigits(o, m / 10, m % 10, s / 10, s % 10, 1);
  }
  const int active = mode != MODE_IDLE && mode != MODE_DONE;
  o->i[VR_POWER_W] = fn == FN_DEFROST ? kDefrostPower : (isMicro(fn) ? kPowers[o->powerIndex] : 0);
  o->i[VR_LCD_POWER] = active ? o->i[VR_POWER_W] : 0;
  o->i[VR_LCD_TEMP] = active ? (isConvection(fn) ? o->i[VR_SETPOINT] : (heats(fn) ? kGrillTemp : 0)) : 0;
  o->i[VR_ICON_MICRO] = active && (isMicro(fn) || fn == FN_DEFROST);
  o->i[VR_ICON_GRILL] = active && (fn == FN_GRILL || fn == FN_COMBI_GRILL);
  o->i[VR_ICON_FAN] = active && isConvection(fn);
  o->i[VR_ICON_DEFROST] = active && fn == FN_DEFROST;
  o->i[VR_TURNTABLE] = mode == MODE_COOKING;
  o->i[VR_LAMP] = mode == MODE_COOKING || o->i[VR_DOOR_OPEN] || o->lightOn;
}

static void stepOven(Oven* o, double h) {
  for (int c = 0; c < N_COUNTERS; ++c) {
    int delta = o->i[c] - o->last[c];
    o->last[c] = o->i[c];
    if (c != VR_KNOB && delta < 0) {
      logMsg(o, fmi2Warning, "a press counter went backwards; ignored");
      continue;
    }
    if (delta > 1000 || delta < -1000) {
      logMsg(o, fmi2Warning, "a counter jumped by more than 1000; ignored");
      continue;
    }
    const int dir = delta > 0 ? 1 : -1;
    for (int n = delta > 0 ? delta : -delta; n > 0; --n) onPress(o, c, dir);
  }
  const int fn = o->i[VR_FUNCTION];
  if (o->i[VR_MODE] == MODE_COOKING) {
    o->secondAccum += h;
    while (o->secondAccum >= 1.0 - 1e-9 && o->i[VR_MODE] == MODE_COOKING) {
      o->secondAccum -= 1.0;
      if (--o->i[VR_TIMER] <= 0) {
        o->i[VR_TIMER] = 0;
        o->i[VR_MODE] = MODE_DONE;
        o->i[VR_BEEP] += 3; /* three beeps at the end */
        o->secondAccum = 0;
      }
    }
  }
  const double target =
      o->i[VR_MODE] == MODE_COOKING && heats(fn) ? (isConvection(fn) ? o->i[VR_SETPOINT] : kGrillTemp) : o->r[VR_AMBIENT];
  double temp = o->r[VR_CAVITY_TEMPERATURE];
  if (temp < target) temp = fmin(target, temp + o->r[VR_HEAT_RATE] * h);
  else temp = fmax(target, temp - o->r[VR_COOL_RATE] * h);
  o->r[VR_CAVITY_TEMPERATURE] = temp;
  updateOutputs(o);
}

/* ---- FMI 2.0 functions ------------------------------------------------------------------ */


fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
  (void)n;
  (void)cats;
  if (c == NULL) return fmi2Error;
  ((Oven*)c)->loggingOn = on;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions* functions, fmi2Boolean visible, fmi2Boolean loggingOn) {
  (void)resources;
  (void)visible;
  if (functions == NULL) return NULL;
  Oven probe;
  memset(&probe, 0, sizeof probe);
  probe.cb = *functions;
  snprintf(probe.name, sizeof probe.name, "%s", instanceName ? instanceName : "oven");
  if (fmuType != fmi2CoSimulation) {
    logMsg(&probe, fmi2Error, "oven supports co-simulation only");
    return NULL;
  }
  if (guid == NULL || strcmp(guid, GUID) != 0) {
    logMsg(&probe, fmi2Error, "GUID does not match modelDescription.xml");
    return NULL;
  }
  Oven* o = (Oven*)calloc(1, sizeof(Oven));
  if (o == NULL) return NULL;
  *o = probe;
  o->loggingOn = loggingOn;
  setDefaults(o);
  return o;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start, fmi2Boolean sd,
                               fmi2Real stop) {
  (void)td;
  (void)tol;
  (void)sd;
  (void)stop;
  if (c == NULL) return fmi2Error;
  ((Oven*)c)->time = start;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return c ? fmi2OK : fmi2Error; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  if (c == NULL) return fmi2Error;
  Oven* o = (Oven*)c;
  for (int k = 0; k < N_COUNTERS; ++k) o->last[k] = o->i[k];
  stepOven(o, 0.0);
  return fmi2OK;
}
fmi2Status fmi2Terminate(fmi2Component c) { return c ? fmi2OK : fmi2Error; }
fmi2Status fmi2Reset(fmi2Component c) {
  if (c == NULL) return fmi2Error;
  setDefaults((Oven*)c);
  return fmi2OK;
}

static fmi2Status checkVr(Oven* o, fmi2ValueReference vr, VarType want, int forSet) {
  if (vr >= VR_COUNT || typeOf(vr) != want || (forSet && !isSettable(vr))) {
    char text[96];
    snprintf(text, sizeof text, "value reference %u: wrong type or not %s", vr, forSet ? "settable" : "known");
    logMsg(o, fmi2Error, text);
    return fmi2Error;
  }
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  if (c == NULL) return fmi2Error;
  for (size_t k = 0; k < n; ++k) {
    if (checkVr((Oven*)c, vr[k], T_REAL, 0) != fmi2OK) return fmi2Error;
    v[k] = ((Oven*)c)->r[vr[k]];
  }
  return fmi2OK;
}
static fmi2Status getInts(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[], VarType t) {
  if (c == NULL) return fmi2Error;
  for (size_t k = 0; k < n; ++k) {
    if (checkVr((Oven*)c, vr[k], t, 0) != fmi2OK) return fmi2Error;
    v[k] = ((Oven*)c)->i[vr[k]];
  }
  return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
  return getInts(c, vr, n, v, T_INTEGER);
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
  return getInts(c, vr, n, v, T_BOOLEAN);
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
  if (c == NULL) return fmi2Error;
  for (size_t k = 0; k < n; ++k) {
    if (checkVr((Oven*)c, vr[k], T_REAL, 1) != fmi2OK) return fmi2Error;
    ((Oven*)c)->r[vr[k]] = v[k];
  }
  return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
  if (c == NULL) return fmi2Error;
  for (size_t k = 0; k < n; ++k) {
    if (checkVr((Oven*)c, vr[k], T_INTEGER, 1) != fmi2OK) return fmi2Error;
    ((Oven*)c)->i[vr[k]] = v[k];
  }
  return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
  (void)vr;
  (void)v;
  return (c != NULL && n == 0) ? fmi2OK : fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {
  (void)noPrior;
  if (c == NULL || h < 0) return fmi2Error;
  Oven* o = (Oven*)c;
  if (fabs(t - o->time) > 1e-6 * (1.0 + fabs(t))) {
    logMsg(o, fmi2Error, "communication point does not continue the last step");
    return fmi2Error;
  }
  o->time = t + h;
  stepOven(o, h);
  return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {
  if (c == NULL || s != fmi2LastSuccessfulTime) return fmi2Discard;
  *v = ((Oven*)c)->time;
  return fmi2OK;
}
