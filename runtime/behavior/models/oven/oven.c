/* The microwave + electric oven of dissertation 5.3.1 as an FMI 2.0 co-simulation FMU: a knob
   sets the timer, 14 buttons (start, stop, functions, temperature, power, light, clock), the LCD
   shows time, temperature and power. Buttons, the door and the knob's detents are Integer
   counters (the host adds 1 per press, +/-1 per detent), so no event inside a step is lost. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/behavior/models/common/fmi2_model.h"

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
_Static_assert(VR_COUNT <= IMP_MAX_VARS, "value references must fit the common store");

enum { MODE_IDLE = 0, MODE_SETTING, MODE_COOKING, MODE_PAUSED, MODE_DONE };
enum { FN_NONE = 0, FN_MICROWAVE, FN_GRILL, FN_CONVECTION, FN_COMBI_GRILL, FN_COMBI_CONVECTION, FN_DEFROST };

static const int kPowers[] = {90, 180, 360, 600, 800, 1000};
#define N_POWERS 6
static const int kMaxTimer = 5400; /* 90 min */
static const int kGrillTemp = 230, kMinTemp = 100, kMaxTemp = 230, kDefrostPower = 180;

typedef struct {
  ImpModel base; /* first: the common code sees an Oven as an ImpModel */
  int powerIndex, showClock, lightOn;
  double secondAccum;
} Oven;

static ImpVarType typeOf(fmi2ValueReference vr) {
  if (vr < N_COUNTERS) return IMP_T_INTEGER;
  if (vr >= VR_HEAT_RATE && vr <= VR_AMBIENT) return IMP_T_REAL;
  if (vr == VR_CAVITY_TEMPERATURE) return IMP_T_REAL;
  if (vr == VR_COLON || (vr >= VR_ICON_MICRO && vr <= VR_TURNTABLE)) return IMP_T_BOOLEAN;
  if (vr >= VR_MODE && vr < VR_COUNT) return IMP_T_INTEGER;
  return IMP_T_NONE;
}
static int isSettable(fmi2ValueReference vr) { return vr < N_COUNTERS || (vr >= VR_HEAT_RATE && vr <= VR_AMBIENT); }

/* Start values; the common code zeroed the instance before. */
static void setDefaults(ImpModel* base) {
  Oven* o = (Oven*)base;
  o->base.r[VR_HEAT_RATE] = 2.0;
  o->base.r[VR_COOL_RATE] = 0.2;
  o->base.r[VR_AMBIENT] = 20.0;
  o->base.r[VR_CAVITY_TEMPERATURE] = 20.0;
  o->powerIndex = 4; /* 800 W */
  o->base.i[VR_SETPOINT] = 180;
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
  o->base.i[VR_MODE] = MODE_IDLE;
  o->base.i[VR_FUNCTION] = FN_NONE;
  o->base.i[VR_TIMER] = 0;
  o->powerIndex = 4;
  o->base.i[VR_SETPOINT] = 180;
  o->secondAccum = 0;
}

static void selectFunction(Oven* o, int fn) {
  const int mode = o->base.i[VR_MODE];
  if (mode == MODE_COOKING) return; /* stop first */
  if (mode == MODE_DONE) resetToIdle(o);
  o->base.i[VR_FUNCTION] = fn;
  o->base.i[VR_MODE] = MODE_SETTING;
}

static void startPressed(Oven* o) {
  int* mode = &o->base.i[VR_MODE];
  if (o->base.i[VR_DOOR_OPEN]) {
    impLog(&o->base, fmi2OK, "start ignored: the door is open");
    return;
  }
  if (*mode == MODE_COOKING) { /* +30 s while cooking */
    o->base.i[VR_TIMER] += 30;
    if (o->base.i[VR_TIMER] > kMaxTimer) o->base.i[VR_TIMER] = kMaxTimer;
    return;
  }
  if (*mode == MODE_DONE) resetToIdle(o);
  if (o->base.i[VR_FUNCTION] == FN_NONE) { /* express start: full microwave power */
    o->base.i[VR_FUNCTION] = FN_MICROWAVE;
    o->powerIndex = N_POWERS - 1;
  }
  if (o->base.i[VR_TIMER] == 0) o->base.i[VR_TIMER] = 30;
  *mode = MODE_COOKING;
}

static void onPress(Oven* o, int counter, int direction) {
  int* mode = &o->base.i[VR_MODE];
  const int fn = o->base.i[VR_FUNCTION];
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
      o->base.i[VR_SETPOINT] += counter == VR_TEMP_UP ? 10 : -10;
      if (o->base.i[VR_SETPOINT] > kMaxTemp) o->base.i[VR_SETPOINT] = kMaxTemp;
      if (o->base.i[VR_SETPOINT] < kMinTemp) o->base.i[VR_SETPOINT] = kMinTemp;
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
      o->base.i[VR_DOOR_OPEN] = !o->base.i[VR_DOOR_OPEN];
      if (o->base.i[VR_DOOR_OPEN] && *mode == MODE_COOKING) *mode = MODE_PAUSED;
      if (o->base.i[VR_DOOR_OPEN] && *mode == MODE_DONE) resetToIdle(o);
      break;
    case VR_KNOB: {
      if (*mode == MODE_DONE) resetToIdle(o);
      if (*mode == MODE_IDLE) *mode = MODE_SETTING;
      int* t = &o->base.i[VR_TIMER];
      *t += direction > 0 ? knobStepUp(*t) : -knobStepDown(*t);
      if (*t > kMaxTimer) *t = kMaxTimer;
      if (*t < 0) *t = 0;
      break;
    }
    default: break;
  }
}

static void setDigits(Oven* o, int a, int b, int c, int d, int colon) {
  o->base.i[VR_MD] = a;
  o->base.i[VR_MU] = b;
  o->base.i[VR_SD] = c;
  o->base.i[VR_SU] = d;
  o->base.i[VR_COLON] = colon;
}

static void updateOutputs(Oven* o) {
  const int mode = o->base.i[VR_MODE], fn = o->base.i[VR_FUNCTION];
  if (mode == MODE_IDLE) {
    if (o->showClock) { /* the clock: 12:00 at t = 0 */
      const int minutes = (12 * 60 + (int)(o->base.time / 60.0)) % (24 * 60);
      setDigits(o, minutes / 600, (minutes / 60) % 10, (minutes % 60) / 10, minutes % 10, 1);
    } else {
      setDigits(o, -1, -1, -1, -1, 0);
    }
  } else {
    const int t = o->base.i[VR_TIMER], m = t / 60, s = t % 60;
    setDigits(o, m / 10, m % 10, s / 10, s % 10, 1);
  }
  const int active = mode != MODE_IDLE && mode != MODE_DONE;
  o->base.i[VR_POWER_W] = fn == FN_DEFROST ? kDefrostPower : (isMicro(fn) ? kPowers[o->powerIndex] : 0);
  o->base.i[VR_LCD_POWER] = active ? o->base.i[VR_POWER_W] : 0;
  o->base.i[VR_LCD_TEMP] = active ? (isConvection(fn) ? o->base.i[VR_SETPOINT] : (heats(fn) ? kGrillTemp : 0)) : 0;
  o->base.i[VR_ICON_MICRO] = active && (isMicro(fn) || fn == FN_DEFROST);
  o->base.i[VR_ICON_GRILL] = active && (fn == FN_GRILL || fn == FN_COMBI_GRILL);
  o->base.i[VR_ICON_FAN] = active && isConvection(fn);
  o->base.i[VR_ICON_DEFROST] = active && fn == FN_DEFROST;
  o->base.i[VR_TURNTABLE] = mode == MODE_COOKING;
  o->base.i[VR_LAMP] = mode == MODE_COOKING || o->base.i[VR_DOOR_OPEN] || o->lightOn;
}

static fmi2Status stepOven(ImpModel* base, double h) {
  Oven* o = (Oven*)base;
  for (int c = 0; c < N_COUNTERS; ++c) {
    int delta = impInputDelta(base, c);
    if (c != VR_KNOB && delta < 0) {
      impLog(&o->base, fmi2Warning, "a press counter went backwards; ignored");
      continue;
    }
    if (delta > 1000 || delta < -1000) {
      impLog(&o->base, fmi2Warning, "a counter jumped by more than 1000; ignored");
      continue;
    }
    const int dir = delta > 0 ? 1 : -1;
    for (int n = delta > 0 ? delta : -delta; n > 0; --n) onPress(o, c, dir);
  }
  const int fn = o->base.i[VR_FUNCTION];
  if (o->base.i[VR_MODE] == MODE_COOKING) {
    o->secondAccum += h;
    while (o->secondAccum >= 1.0 - 1e-9 && o->base.i[VR_MODE] == MODE_COOKING) {
      o->secondAccum -= 1.0;
      if (--o->base.i[VR_TIMER] <= 0) {
        o->base.i[VR_TIMER] = 0;
        o->base.i[VR_MODE] = MODE_DONE;
        o->base.i[VR_BEEP] += 3; /* three beeps at the end */
        o->secondAccum = 0;
      }
    }
  }
  const double target =
      o->base.i[VR_MODE] == MODE_COOKING && heats(fn) ? (isConvection(fn) ? o->base.i[VR_SETPOINT] : kGrillTemp) : o->base.r[VR_AMBIENT];
  double temp = o->base.r[VR_CAVITY_TEMPERATURE];
  if (temp < target) temp = fmin(target, temp + o->base.r[VR_HEAT_RATE] * h);
  else temp = fmax(target, temp - o->base.r[VR_COOL_RATE] * h);
  o->base.r[VR_CAVITY_TEMPERATURE] = temp;
  updateOutputs(o);
  return fmi2OK;
}

static void exitInitialization(ImpModel* base) {
  impAcceptInputs(base, N_COUNTERS); /* the knob's start angle is not a turn */
  stepOven(base, 0.0);
}

const ImpModelClass kImpModelClass = {GUID, sizeof(Oven), typeOf, isSettable, setDefaults, exitInitialization, stepOven};
