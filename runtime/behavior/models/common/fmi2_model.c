/* The FMI 2.0 functions every IMP model answers the same way (see fmi2_model.h), and the
   optional capabilities none of them offers (state saving, derivatives, asynchronous steps,
   String variables). Linked into each model's shared object. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FMI2_DECLARE_EXPORTS
#include "runtime/behavior/models/common/fmi2_model.h"

void impLog(ImpModel* m, fmi2Status status, const char* message) {
  if (m->cb.logger != NULL && (m->loggingOn || status >= fmi2Warning))
    m->cb.logger(m->cb.componentEnvironment, m->name, status, status >= fmi2Error ? "logStatusError" : "logEvents",
                 "%s", message);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t n, const fmi2String cats[]) {
  (void)n;
  (void)cats;
  if (c == NULL) return fmi2Error;
  ((ImpModel*)c)->loggingOn = loggingOn;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions* functions, fmi2Boolean visible, fmi2Boolean loggingOn) {
  (void)resources;
  (void)visible;
  if (functions == NULL) return NULL;
  ImpModel probe; /* to log through before an instance exists */
  memset(&probe, 0, sizeof probe);
  probe.cb = *functions;
  snprintf(probe.name, sizeof probe.name, "%s", instanceName ? instanceName : "model");
  if (fmuType != fmi2CoSimulation) {
    impLog(&probe, fmi2Error, "this model supports co-simulation only");
    return NULL;
  }
  if (guid == NULL || strcmp(guid, kImpModelClass.guid) != 0) {
    impLog(&probe, fmi2Error, "GUID does not match modelDescription.xml");
    return NULL;
  }
  ImpModel* m = (ImpModel*)calloc(1, kImpModelClass.instanceSize);
  if (m == NULL) return NULL;
  m->cb = probe.cb;
  memcpy(m->name, probe.name, sizeof m->name);
  m->loggingOn = loggingOn;
  kImpModelClass.reset(m);
  return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDef, fmi2Real stop) {
  (void)tolDef;
  (void)tol;
  (void)stopDef;
  (void)stop;
  if (c == NULL) return fmi2Error;
  ((ImpModel*)c)->time = start;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return c ? fmi2OK : fmi2Error; }

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  if (c == NULL) return fmi2Error;
  kImpModelClass.exitInitialization((ImpModel*)c);
  return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) { return c ? fmi2OK : fmi2Error; }

fmi2Status fmi2Reset(fmi2Component c) {
  if (c == NULL) return fmi2Error;
  ImpModel* m = (ImpModel*)c;
  const fmi2CallbackFunctions cb = m->cb;
  char name[sizeof m->name];
  memcpy(name, m->name, sizeof name);
  const int logging = m->loggingOn;
  memset(m, 0, kImpModelClass.instanceSize);
  m->cb = cb;
  memcpy(m->name, name, sizeof name);
  m->loggingOn = logging;
  kImpModelClass.reset(m);
  return fmi2OK;
}

static fmi2Status checkVr(ImpModel* m, fmi2ValueReference vr, ImpVarType want, int forSet) {
  if (vr >= IMP_MAX_VARS || kImpModelClass.typeOf(vr) != want || (forSet && !kImpModelClass.isSettable(vr))) {
    char text[96];
    snprintf(text, sizeof text, "value reference %u: wrong type or not %s", vr, forSet ? "settable" : "known");
    impLog(m, fmi2Error, text);
    return fmi2Error;
  }
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  if (c == NULL) return fmi2Error;
  ImpModel* m = (ImpModel*)c;
  for (size_t k = 0; k < n; ++k) {
    if (checkVr(m, vr[k], IMP_T_REAL, 0) != fmi2OK) return fmi2Error;
    v[k] = m->r[vr[k]];
  }
  return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
  if (c == NULL) return fmi2Error;
  ImpModel* m = (ImpModel*)c;
  for (size_t k = 0; k < n; ++k) {
    if (checkVr(m, vr[k], IMP_T_REAL, 1) != fmi2OK) return fmi2Error;
    m->r[vr[k]] = v[k];
  }
  return fmi2OK;
}

/* Integer and Boolean share the int store; the type check keeps them apart. */
static fmi2Status getInts(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[], ImpVarType t) {
  if (c == NULL) return fmi2Error;
  ImpModel* m = (ImpModel*)c;
  for (size_t k = 0; k < n; ++k) {
    if (checkVr(m, vr[k], t, 0) != fmi2OK) return fmi2Error;
    v[k] = m->i[vr[k]];
  }
  return fmi2OK;
}

static fmi2Status setInts(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[], ImpVarType t) {
  if (c == NULL) return fmi2Error;
  ImpModel* m = (ImpModel*)c;
  for (size_t k = 0; k < n; ++k) {
    if (checkVr(m, vr[k], t, 1) != fmi2OK) return fmi2Error;
    m->i[vr[k]] = v[k];
  }
  return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
  return getInts(c, vr, n, v, IMP_T_INTEGER);
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
  return getInts(c, vr, n, v, IMP_T_BOOLEAN);
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
  return setInts(c, vr, n, v, IMP_T_INTEGER);
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
  return setInts(c, vr, n, v, IMP_T_BOOLEAN);
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {
  (void)noPrior;
  if (c == NULL || h < 0) return fmi2Error;
  ImpModel* m = (ImpModel*)c;
  if (fabs(t - m->time) > 1e-6 * (1.0 + fabs(t))) {
    impLog(m, fmi2Error, "communication point does not continue the last step");
    return fmi2Error;
  }
  const double before = m->time;
  m->time = t + h;
  const fmi2Status status = kImpModelClass.step(m, h);
  if (status >= fmi2Error) m->time = before;  /* the step did not happen */
  return status;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {
  if (c == NULL || s != fmi2LastSuccessfulTime) return fmi2Discard;
  *v = ((ImpModel*)c)->time;
  return fmi2OK;
}

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
  (void)vr;
  (void)v;
  return (c != NULL && n == 0) ? fmi2OK : fmi2Error; /* no String variables */
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
  (void)vr;
  (void)v;
  return (c != NULL && n == 0) ? fmi2OK : fmi2Error;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t* z) {
  (void)c; (void)s; (void)z; return fmi2Error;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t z) {
  (void)c; (void)s; (void)b; (void)z; return fmi2Error;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t z, fmi2FMUstate* s) {
  (void)c; (void)b; (void)z; (void)s; return fmi2Error;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference k[], size_t nk, const fmi2Real dk[],
                                        fmi2Real du[]) {
  (void)c; (void)u; (void)nu; (void)k; (void)nk; (void)dk; (void)du; return fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer o[], const fmi2Real v[]) {
  (void)c; (void)vr; (void)n; (void)o; (void)v; return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer o[], fmi2Real v[]) {
  (void)c; (void)vr; (void)n; (void)o; (void)v; return fmi2Error;
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* v) {
  (void)c; (void)s; (void)v; return fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* v) {
  (void)c; (void)s; (void)v; return fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* v) {
  if (c == NULL || s != fmi2Terminated) return fmi2Discard;
  *v = fmi2False;
  return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* v) {
  (void)c; (void)s; (void)v; return fmi2Discard;
}

int impInputDelta(ImpModel* m, int vr) {
  const int delta = m->i[vr] - m->seen[vr];
  m->seen[vr] = m->i[vr];
  return delta;
}

void impAcceptInputs(ImpModel* m, int n) {
  for (int k = 0; k < n && k < IMP_MAX_VARS; ++k) m->seen[k] = m->i[k];
}
