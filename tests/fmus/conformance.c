/* A test-only FMU for the host's FMI 2.0 conformance (tests/fmi_conformance_test.cpp). y grows
   as k * rate per second. Parameters steer what a step does: past `discard_at` the step is cut
   short there and fmi2Discard returned (fmi2Terminated = `terminate_on_discard`), past
   `error_at` fmi2Error, past `fatal_at` fmi2Fatal. It refuses, as strict FMUs do, a step past the
   stop time given to fmi2SetupExperiment, and (built with CONFORMANCE_FIXED_STEP) a change of the
   communication step. It reads resources/greeting.txt through the resource URI, and appends each
   lifecycle call to the file named by IMP_TEST_FMU_TRACE, so a test sees the call sequence. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/behavior/models/common/fmi2_model.h"

enum {
  VR_Y = 0, VR_K, VR_RATE, VR_N, VR_N_OUT, VR_FLAG, VR_FLAG_OUT, VR_GEAR, VR_GEAR_OUT, VR_LEVEL,
  VR_LABEL, VR_TEXT, VR_RESOURCE_TEXT, VR_DISCARD_AT, VR_TERMINATE_ON_DISCARD, VR_ERROR_AT, VR_FATAL_AT,
  VR_PI, VR_TWICE_K, VR_COUNT
};

typedef struct {
  ImpModel base;
  double firstStep; /* the communication step of the first fmi2DoStep */
  int discarded;
} Conformance;

static ImpVarType typeOf(fmi2ValueReference vr) {
  switch (vr) {
    case VR_N: case VR_N_OUT: case VR_GEAR: case VR_GEAR_OUT: case VR_LEVEL: return IMP_T_INTEGER;
    case VR_FLAG: case VR_FLAG_OUT: case VR_TERMINATE_ON_DISCARD: return IMP_T_BOOLEAN;
    case VR_LABEL: case VR_TEXT: case VR_RESOURCE_TEXT: return IMP_T_STRING;
    default: return vr < VR_COUNT ? IMP_T_REAL : IMP_T_NONE;
  }
}

static int isSettable(fmi2ValueReference vr) {
  switch (vr) {
    case VR_K: case VR_RATE: case VR_N: case VR_FLAG: case VR_GEAR: case VR_LEVEL: case VR_LABEL:
    case VR_DISCARD_AT: case VR_TERMINATE_ON_DISCARD: case VR_ERROR_AT: case VR_FATAL_AT: return 1;
    default: return 0;
  }
}

static void readGreeting(ImpModel* m) {
  char path[IMP_MAX_PATH];
  char* text = m->s[VR_RESOURCE_TEXT];
  FILE* f = impResourcePath(m, "greeting.txt", path, sizeof path) == 0 ? fopen(path, "r") : NULL;
  if (f == NULL) {
    snprintf(text, IMP_MAX_STRING, "cannot open resources/greeting.txt (resource folder '%.180s')", m->resourceDir);
    impLog(m, fmi2Warning, text);
    return;
  }
  if (fgets(text, IMP_MAX_STRING, f) == NULL) text[0] = '\0';
  text[strcspn(text, "\r\n")] = '\0';
  fclose(f);
}

static void reset(ImpModel* m) {
  m->r[VR_K] = 1.0;
  m->r[VR_RATE] = 1.0;
  m->r[VR_DISCARD_AT] = m->r[VR_ERROR_AT] = m->r[VR_FATAL_AT] = 1e9;
  m->r[VR_PI] = 3.141592653589793;
  m->i[VR_GEAR] = 1;
  m->i[VR_LEVEL] = 5;
  m->i[VR_TERMINATE_ON_DISCARD] = 1;
  strcpy(m->s[VR_LABEL], "none");
  readGreeting(m);
}

static void updateOutputs(ImpModel* m) {
  m->i[VR_N_OUT] = m->i[VR_N];
  m->i[VR_FLAG_OUT] = m->i[VR_FLAG];
  m->i[VR_GEAR_OUT] = m->i[VR_GEAR];
  memcpy(m->s[VR_TEXT], m->s[VR_LABEL], IMP_MAX_STRING);
}

static void exitInitialization(ImpModel* m) {
  m->r[VR_TWICE_K] = 2.0 * m->r[VR_K];
  updateOutputs(m);
}

static fmi2Status refuse(ImpModel* m, fmi2Status status, const char* format, double a, double b) {
  char text[160];
  snprintf(text, sizeof text, format, a, b);
  impLog(m, status, text);
  return status;
}

static fmi2Status step(ImpModel* m, double h) {
  Conformance* c = (Conformance*)m;
  const double t0 = m->time - h, t1 = m->time, eps = 1e-9 * (1.0 + fabs(t1));
  if (c->discarded) return refuse(m, fmi2Error, "fmi2DoStep at t=%g after a discarded step (h=%g)", t0, h);
  if (m->stopTimeDefined && t1 > m->stopTime + eps)
    return refuse(m, fmi2Error, "a step to t=%.17g passes the stop time %.17g given to fmi2SetupExperiment", t1,
                  m->stopTime);
#ifdef CONFORMANCE_FIXED_STEP
  if (c->firstStep == 0) c->firstStep = h;
  if (fabs(h - c->firstStep) > 1e-9 * c->firstStep)
    return refuse(m, fmi2Error, "this model cannot change its communication step (%g, then %g)", c->firstStep, h);
#endif
  if (t1 > m->r[VR_FATAL_AT] + eps) return refuse(m, fmi2Fatal, "simulated fatal fault at t=%g (h=%g)", t1, h);
  if (t1 > m->r[VR_ERROR_AT] + eps) return refuse(m, fmi2Error, "simulated fault at t=%g (h=%g)", t1, h);
  const double end = t1 > m->r[VR_DISCARD_AT] + eps ? fmax(t0, m->r[VR_DISCARD_AT]) : t1;
  m->r[VR_Y] += m->r[VR_K] * m->r[VR_RATE] * (end - t0);
  updateOutputs(m);
  if (end == t1) return fmi2OK;
  c->discarded = 1;
  m->time = end; /* fmi2LastSuccessfulTime */
  m->terminated = m->i[VR_TERMINATE_ON_DISCARD];
  return refuse(m, fmi2Discard, "the model stops at t=%g (asked for %g)", end, t1);
}

void impTraceCall(const char* call, fmi2Status status) {
  static const char* const names[] = {"fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"};
  const char* path = getenv("IMP_TEST_FMU_TRACE");
  FILE* f = path != NULL && *path != '\0' ? fopen(path, "a") : NULL;
  if (f == NULL) return;
  fprintf(f, "%s %s\n", call, (unsigned)status < 6 ? names[status] : "?");
  fclose(f);
}

#ifndef CONFORMANCE_GUID
#error "tests/CMakeLists.txt defines CONFORMANCE_GUID per variant"
#endif
const ImpModelClass kImpModelClass = {CONFORMANCE_GUID, sizeof(Conformance), typeOf, isSettable, reset,
                                      exitInitialization, step};
