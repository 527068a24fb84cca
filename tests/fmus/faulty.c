/* A test-only FMU that works until `fail_time`, then returns fmi2Error from fmi2DoStep with a
   logged reason: the host must mark the behaviour failed, name the FMU and keep running. Its
   `step_delay` input makes every step take that long, to push the real-time stepper behind. */
#include <stdio.h>
#include <time.h>

#include "runtime/behavior/models/common/fmi2_model.h"

enum { VR_POKE = 0, VR_FAIL_TIME = 1, VR_COUNT_OUT = 2, VR_STEP_DELAY = 3, VR_N };

static ImpVarType typeOf(fmi2ValueReference vr) {
  if (vr == VR_FAIL_TIME || vr == VR_STEP_DELAY) return IMP_T_REAL;
  return (vr == VR_POKE || vr == VR_COUNT_OUT) ? IMP_T_INTEGER : IMP_T_NONE;
}
static int isSettable(fmi2ValueReference vr) { return vr == VR_POKE || vr == VR_FAIL_TIME || vr == VR_STEP_DELAY; }
static void reset(ImpModel* m) { m->r[VR_FAIL_TIME] = 0.05; }
static void exitInitialization(ImpModel* m) { (void)m; }

static fmi2Status step(ImpModel* m, double h) {
  const double t = m->time - h;
  if (m->time > m->r[VR_FAIL_TIME] + 1e-9) {
    char text[64];
    snprintf(text, sizeof text, "simulated fault at t=%.3f", t);
    impLog(m, fmi2Error, text);
    return fmi2Error;
  }
  m->i[VR_COUNT_OUT] = m->i[VR_POKE];
  if (m->r[VR_STEP_DELAY] > 0) {
    const long ns = (long)(m->r[VR_STEP_DELAY] * 1e9);
    struct timespec d = {ns / 1000000000L, ns % 1000000000L};
    nanosleep(&d, NULL);
  }
  return fmi2OK;
}

const ImpModelClass kImpModelClass = {"{faulty-test-only}", sizeof(ImpModel), typeOf, isSettable, reset,
                                      exitInitialization, step};
