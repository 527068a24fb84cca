/* A test-only FMU that works until `fail_time`, then returns fmi2Error from fmi2DoStep with a
   logged reason: the host must mark the behaviour failed, name the FMU and keep running. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FMI2_DECLARE_EXPORTS
#include "runtime/behavior/fmi2.h"

enum { VR_POKE = 0, VR_FAIL_TIME = 1, VR_COUNT_OUT = 2, VR_N };

typedef struct {
  fmi2CallbackFunctions cb;
  double time, failTime;
  int poke, count;
} Faulty;

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
  (void)on;
  (void)n;
  (void)cats;
  return c ? fmi2OK : fmi2Error;
}
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions* f, fmi2Boolean visible, fmi2Boolean logging) {
  (void)name;
  (void)guid;
  (void)res;
  (void)visible;
  (void)logging;
  if (f == NULL || type != fmi2CoSimulation) return NULL;
  Faulty* m = (Faulty*)calloc(1, sizeof(Faulty));
  if (m == NULL) return NULL;
  m->cb = *f;
  m->failTime = 0.05;
  return m;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean a, fmi2Real b, fmi2Real t0, fmi2Boolean d, fmi2Real e) {
  (void)a;
  (void)b;
  (void)d;
  (void)e;
  ((Faulty*)c)->time = t0;
  return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return c ? fmi2OK : fmi2Error; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return c ? fmi2OK : fmi2Error; }
fmi2Status fmi2Terminate(fmi2Component c) { return c ? fmi2OK : fmi2Error; }
fmi2Status fmi2Reset(fmi2Component c) { return c ? fmi2OK : fmi2Error; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  for (size_t k = 0; k < n; ++k) {
    if (vr[k] != VR_FAIL_TIME) return fmi2Error;
    v[k] = ((Faulty*)c)->failTime;
  }
  return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
  for (size_t k = 0; k < n; ++k) {
    if (vr[k] != VR_FAIL_TIME) return fmi2Error;
    ((Faulty*)c)->failTime = v[k];
  }
  return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
  for (size_t k = 0; k < n; ++k) {
    if (vr[k] == VR_POKE) v[k] = ((Faulty*)c)->poke;
    else if (vr[k] == VR_COUNT_OUT) v[k] = ((Faulty*)c)->count;
    else return fmi2Error;
  }
  return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
  for (size_t k = 0; k < n; ++k) {
    if (vr[k] != VR_POKE) return fmi2Error;
    ((Faulty*)c)->poke = v[k];
  }
  return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
  (void)vr;
  (void)v;
  return (c && n == 0) ? fmi2OK : fmi2Error;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
  (void)vr;
  (void)v;
  return (c && n == 0) ? fmi2OK : fmi2Error;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {
  (void)noPrior;
  Faulty* m = (Faulty*)c;
  if (t + h > m->failTime + 1e-9) {
    m->cb.logger(m->cb.componentEnvironment, "faulty", fmi2Error, "logStatusError", "simulated fault at t=%.3f", t);
    return fmi2Error;
  }
  m->time = t + h;
  m->count = m->poke;
  return fmi2OK;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {
  (void)s;
  *v = ((Faulty*)c)->time;
  return fmi2OK;
}
