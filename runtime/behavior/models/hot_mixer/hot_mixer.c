/* The hot mixer of dissertation 4.3.1 (Fig. 4.10-4.11) as an FMI 2.0 co-simulation FMU.
   Written against runtime/behavior/fmi2.h so that the host and the model share one ABI.
   Buttons are Integer press counters: the host adds 1 per press, so two presses inside one
   communication step are both seen (none lost), which a Boolean "pressed" flag could not do. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/behavior/models/common/fmi2_model.h"

#define GUID "{4f1b7c2e-9d3a-4e61-a8c5-0b6d2f9e3a71}"

/* Value references (modelDescription.xml lists the same numbers). */
enum {
  VR_POWER = 0, VR_TIMER_PLUS, VR_TIMER_MINUS, VR_TURBO, VR_WEIGH, VR_KNEAD, VR_REVERSE,
  VR_TEMP_FIRST, /* temp_37 .. temp_100: 7..14 */
  VR_KNOB_ANGLE = 15,
  VR_TEST_DURATION = 16, VR_HEAT_RATE, VR_COOL_RATE, VR_AMBIENT, VR_KP, VR_KI, VR_KD, VR_TAU,
  VR_MODE = 30, VR_OFF_STATE, VR_OR, VR_MD, VR_MU, VR_SD, VR_SU, VR_COLON,
  VR_ICON_TIMER, VR_ICON_WEIGH, VR_ICON_KNEAD, VR_ICON_REVERSE, VR_ICON_TURBO,
  VR_VEL_DESIRED, VR_MOTOR_SPEED, VR_LED_FIRST, /* led[1] .. led[8]: 45..52 */
  VR_TEMPERATURE = 53, VR_TARGET_TEMPERATURE, VR_TIMER, VR_JOB_DONE,
  VR_COUNT
};
_Static_assert(VR_COUNT <= IMP_MAX_VARS, "value references must fit the common store");
#define N_COUNTERS 15
#define N_TEMPS 8

enum { MODE_OFF = 0, MODE_TEST = 1, MODE_ON = 2 };
enum { LED_OFF = 0, LED_ON = 1, LED_FLASHING = 2 };

static const double kTempLevels[N_TEMPS] = {37, 40, 50, 60, 70, 80, 90, 100};
/* The velocity subchart's tables: knob detent angle (deg) -> motor speed (rpm). */
static const double kORs[] = {0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300};
static const double kVELs[] = {0, 100, 250, 500, 1000, 1500, 2000, 3000, 4000, 5000, 6000};
#define N_DETENTS (sizeof(kORs) / sizeof(kORs[0]))
static const double kTurboSpeed = 10200, kKneadSpeed = 100, kMaxTimer = 3600;
static const double kMotorSubstep = 0.001; /* the PID runs at 1 kHz whatever the communication step */

typedef struct {
  ImpModel base; /* first: the common code sees a Mixer as an ImpModel */
  /* Internal state of the chart. */
  double testLeft, timerAccum;
  int targetIndex, turbo, weigh, knead, reverse;
  double integ, prevError;
} Mixer;

static ImpVarType typeOf(fmi2ValueReference vr) {
  if (vr < N_COUNTERS) return IMP_T_INTEGER;
  if (vr >= VR_KNOB_ANGLE && vr <= VR_TAU) return IMP_T_REAL;
  if (vr == VR_MODE || vr == VR_OFF_STATE || (vr >= VR_MD && vr <= VR_SU) || vr == VR_TIMER) return IMP_T_INTEGER;
  if (vr >= VR_LED_FIRST && vr < VR_LED_FIRST + N_TEMPS) return IMP_T_INTEGER;
  if (vr == VR_COLON || (vr >= VR_ICON_TIMER && vr <= VR_ICON_TURBO) || vr == VR_JOB_DONE) return IMP_T_BOOLEAN;
  if (vr == VR_OR || vr == VR_VEL_DESIRED || vr == VR_MOTOR_SPEED || vr == VR_TEMPERATURE ||
      vr == VR_TARGET_TEMPERATURE)
    return IMP_T_REAL;
  return IMP_T_NONE;
}

static int isSettable(fmi2ValueReference vr) { return vr <= VR_TAU; }

/* Start values; the common code zeroed the instance before. */
static void setDefaults(ImpModel* base) {
  Mixer* m = (Mixer*)base;
  m->base.r[VR_TEST_DURATION] = 1.5;
  m->base.r[VR_HEAT_RATE] = 1.0;
  m->base.r[VR_COOL_RATE] = 0.2;
  m->base.r[VR_AMBIENT] = 20.0;
  m->base.r[VR_KP] = 1.0;
  m->base.r[VR_KI] = 5.0;
  m->base.r[VR_KD] = 0.0;
  m->base.r[VR_TAU] = 0.2;
  m->base.r[VR_TEMPERATURE] = 20.0;
  m->base.i[VR_MD] = m->base.i[VR_MU] = m->base.i[VR_SD] = m->base.i[VR_SU] = -1;
  m->testLeft = m->timerAccum = 0;
  m->targetIndex = -1;
  m->turbo = m->weigh = m->knead = m->reverse = 0;
  m->integ = m->prevError = 0;
}

/* The timer subchart's increments: 1 s below 1 min, 30 s from 1 to 10 min, 1 min above. */
static int timerIncrement(int t) { return t < 60 ? 1 : (t < 600 ? 30 : 60); }
static int timerDecrement(int t) { return t <= 60 ? 1 : (t <= 600 ? 30 : 60); }

static void enterOn(Mixer* m) {
  m->base.i[VR_MODE] = MODE_ON;
  m->base.i[VR_TIMER] = 0;
  m->timerAccum = 0;
  m->targetIndex = -1;
  m->turbo = m->weigh = m->knead = m->reverse = 0;
  m->base.i[VR_JOB_DONE] = 0;
}

static void enterOff(Mixer* m) {
  m->base.i[VR_MODE] = MODE_OFF;
  m->base.i[VR_TIMER] = 0;
  m->targetIndex = -1;
  m->turbo = m->weigh = m->knead = m->reverse = 0;
}

static void onPress(Mixer* m, int counter) {
  const int mode = m->base.i[VR_MODE];
  if (counter == VR_POWER) {
    if (mode == MODE_OFF) {
      m->base.i[VR_MODE] = MODE_TEST;
      m->testLeft = m->base.r[VR_TEST_DURATION];
    } else if (mode == MODE_ON) {
      enterOff(m);
    }
    return;
  }
  if (mode != MODE_ON) return; /* the panel is dead while off or self-testing */
  int* timer = &m->base.i[VR_TIMER];
  switch (counter) {
    case VR_TIMER_PLUS:
      *timer += timerIncrement(*timer);
      if (*timer > kMaxTimer) *timer = (int)kMaxTimer;
      m->base.i[VR_JOB_DONE] = 0;
      break;
    case VR_TIMER_MINUS:
      *timer -= timerDecrement(*timer);
      if (*timer < 0) *timer = 0;
      break;
    case VR_TURBO: m->turbo = !m->turbo; break;
    case VR_WEIGH: m->weigh = !m->weigh; break;
    case VR_KNEAD: m->knead = !m->knead; break;
    case VR_REVERSE: m->reverse = !m->reverse; break;
    default: {
      const int k = counter - VR_TEMP_FIRST;
      if (k < 0 || k >= N_TEMPS) break;
      if (*timer <= 0) {
        impLog(&m->base, fmi2OK, "temperature ignored: no timer set");
        break;
      }
      m->targetIndex = k;
    }
  }
}

static int nearestDetent(double angle) {
  int best = 0;
  for (int k = 1; k < (int)N_DETENTS; ++k)
    if (fabs(angle - kORs[k]) < fabs(angle - kORs[best])) best = k;
  return best;
}

static void stepMotor(Mixer* m, double h) {
  const double kp = m->base.r[VR_KP], ki = m->base.r[VR_KI], kd = m->base.r[VR_KD];
  const double tau = m->base.r[VR_TAU] > 1e-4 ? m->base.r[VR_TAU] : 1e-4;
  double speed = m->base.r[VR_MOTOR_SPEED];
  const double limit = 1.5 * kTurboSpeed;
  for (double done = 0; done < h - 1e-12; done += kMotorSubstep) {
    const double dt = (h - done) < kMotorSubstep ? (h - done) : kMotorSubstep;
    const double e = m->base.r[VR_VEL_DESIRED] - speed;
    const double deriv = (e - m->prevError) / dt;
    double u = kp * e + ki * (m->integ + e * dt) + kd * deriv;
    if (u > limit) u = limit;
    else if (u < -limit) u = -limit;
    else m->integ += e * dt; /* anti-windup: no integration while saturated */
    m->prevError = e;
    speed += (u - speed) / tau * dt;
  }
  m->base.r[VR_MOTOR_SPEED] = speed;
}

static void updateDisplay(Mixer* m) {
  int* d = &m->base.i[VR_MD];
  const int mode = m->base.i[VR_MODE];
  if (mode == MODE_OFF) {
    d[0] = d[1] = d[2] = d[3] = -1;
    m->base.i[VR_COLON] = 0;
  } else if (mode == MODE_TEST) {
    d[0] = d[1] = d[2] = d[3] = 8;
    m->base.i[VR_COLON] = 1;
  } else if (m->weigh) {
    d[0] = d[1] = d[2] = d[3] = 0; /* tared scale: 0000 g */
    m->base.i[VR_COLON] = 0;
  } else {
    const int t = m->base.i[VR_TIMER], min = t / 60, sec = t % 60;
    d[0] = min / 10;
    d[1] = min % 10;
    d[2] = sec / 10;
    d[3] = sec % 10;
    m->base.i[VR_COLON] = 1;
  }
  const int test = mode == MODE_TEST, on = mode == MODE_ON;
  m->base.i[VR_ICON_TIMER] = test || (on && m->base.i[VR_TIMER] > 0);
  m->base.i[VR_ICON_WEIGH] = test || (on && m->weigh);
  m->base.i[VR_ICON_KNEAD] = test || (on && m->knead);
  m->base.i[VR_ICON_REVERSE] = test || (on && m->reverse);
  m->base.i[VR_ICON_TURBO] = test || (on && m->turbo);
}

static void updateLeds(Mixer* m) {
  const double temp = m->base.r[VR_TEMPERATURE];
  const int mode = m->base.i[VR_MODE];
  for (int k = 0; k < N_TEMPS; ++k) {
    int led = temp >= kTempLevels[k] ? LED_ON : LED_OFF;
    if (mode == MODE_TEST) led = LED_ON;
    else if (mode == MODE_ON && k == m->targetIndex && temp < kTempLevels[k]) led = LED_FLASHING;
    else if (mode == MODE_OFF && m->base.i[VR_OFF_STATE] == 0) led = LED_OFF;
    m->base.i[VR_LED_FIRST + k] = led;
  }
}

static fmi2Status stepChart(ImpModel* base, double h) {
  Mixer* m = (Mixer*)base;
  for (int c = 0; c < N_COUNTERS; ++c) {
    int presses = impInputDelta(base, c);
    if (presses < 0 || presses > 1000) {
      impLog(&m->base, fmi2Warning, "press counter went backwards or jumped; ignored");
      continue;
    }
    while (presses-- > 0) onPress(m, c);
  }
  const int detent = nearestDetent(m->base.r[VR_KNOB_ANGLE]);
  m->base.r[VR_OR] = kORs[detent];

  if (m->base.i[VR_MODE] == MODE_TEST) {
    m->testLeft -= h;
    if (m->testLeft <= 1e-9) enterOn(m);
  }
  const int on = m->base.i[VR_MODE] == MODE_ON;
  double vel = 0;
  if (on) {
    if (m->base.i[VR_JOB_DONE] && detent == 0) m->base.i[VR_JOB_DONE] = 0; /* knob back to 0 re-arms the motor */
    if (!m->base.i[VR_JOB_DONE]) {
      vel = m->knead ? kKneadSpeed : (m->turbo ? kTurboSpeed : kVELs[detent]);
      if (m->reverse) vel = -vel;
    }
    /* main subchart: the timer runs while the job (motor or heating) runs; at 0 the job ends. */
    const int heating = m->targetIndex >= 0;
    if (m->base.i[VR_TIMER] > 0 && (vel != 0 || heating)) {
      m->timerAccum += h;
      while (m->timerAccum >= 1.0 - 1e-9 && m->base.i[VR_TIMER] > 0) {
        m->timerAccum -= 1.0;
        if (--m->base.i[VR_TIMER] == 0) {
          m->base.i[VR_JOB_DONE] = 1;
          m->targetIndex = -1;
          m->turbo = 0;
          vel = 0;
          m->timerAccum = 0;
        }
      }
    }
  }
  m->base.r[VR_VEL_DESIRED] = vel;
  m->base.r[VR_TARGET_TEMPERATURE] = (on && m->targetIndex >= 0) ? kTempLevels[m->targetIndex] : 0.0;

  /* temperature subchart: heat towards the target, otherwise dissipate towards ambient. */
  double temp = m->base.r[VR_TEMPERATURE];
  const double target = m->base.r[VR_TARGET_TEMPERATURE];
  if (target > 0 && temp < target) {
    temp += m->base.r[VR_HEAT_RATE] * h;
    if (temp > target) temp = target;
  } else if (target <= 0 || temp > target) {
    temp -= m->base.r[VR_COOL_RATE] * h;
    const double floor = target > 0 ? target : m->base.r[VR_AMBIENT];
    if (temp < floor) temp = floor;
  }
  m->base.r[VR_TEMPERATURE] = temp;
  m->base.i[VR_OFF_STATE] = m->base.i[VR_MODE] != MODE_OFF ? -1 : (temp >= kTempLevels[0] ? 1 : 0);

  stepMotor(m, h);
  updateDisplay(m);
  updateLeds(m);
  return fmi2OK;
}

static void exitInitialization(ImpModel* base) {
  impAcceptInputs(base, N_COUNTERS);
  stepChart(base, 0.0);
}

const ImpModelClass kImpModelClass = {GUID, sizeof(Mixer), typeOf, isSettable, setDefaults, exitInitialization, stepChart};
