/* The FMI 2.0 functions every IMP model answers the same way (see fmi2_model.h), and the
   optional capabilities none of them offers (state saving, derivatives, asynchronous steps).
   Linked into each model's shared object. */
#include <ctype.h>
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

static fmi2Status traced(const char* call, fmi2Status status) {
  if (impTraceCall != NULL) impTraceCall(call, status);
  return status;
}

/* RFC 3986: file:///a/b%20c/ is the folder "/a/b c/"; the path ends at '?' or '#'. */
static void resourceDirFromUri(const char* uri, char* out, size_t n) {
  const char* p = NULL;
  size_t k = 0;
  out[0] = '\0';
  if (uri == NULL) return;
  if (strncmp(uri, "file:///", 8) == 0) p = uri + 7;
  else if (strncmp(uri, "file://localhost/", 17) == 0) p = uri + 16;
  else if (strncmp(uri, "file:/", 6) == 0 && uri[6] != '/') p = uri + 5;
  else return;
  for (; *p != '\0' && *p != '#' && *p != '?' && k + 1 < n; ++p) {
    if (p[0] == '%' && isxdigit((unsigned char)p[1]) && isxdigit((unsigned char)p[2])) {
      const char hex[3] = {p[1], p[2], '\0'};
      out[k++] = (char)strtol(hex, NULL, 16);
      p += 2;
    } else {
      out[k++] = *p;
    }
  }
  out[k] = '\0';
}

int impResourcePath(const ImpModel* m, const char* file, char* out, size_t n) {
  const size_t len = strlen(m->resourceDir);
  if (len == 0) return -1;
  const int wrote = snprintf(out, n, "%s%s%s", m->resourceDir, m->resourceDir[len - 1] == '/' ? "" : "/", file);
  return wrote > 0 && (size_t)wrote < n ? 0 : -1;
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
  resourceDirFromUri(resources, m->resourceDir, sizeof m->resourceDir);
  kImpModelClass.reset(m);
  traced("fmi2Instantiate", fmi2OK);
  return m;
}

void fmi2FreeInstance(fmi2Component c) {
  traced("fmi2FreeInstance", fmi2OK);
  free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDef, fmi2Real stop) {
  (void)tolDef;
  (void)tol;
  if (c == NULL) return fmi2Error;
  ImpModel* m = (ImpModel*)c;
  m->time = start;
  m->stopTimeDefined = stopDef;
  m->stopTime = stop;
  return traced("fmi2SetupExperiment", fmi2OK);
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  return traced("fmi2EnterInitializationMode", c ? fmi2OK : fmi2Error);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  if (c == NULL) return fmi2Error;
  kImpModelClass.exitInitialization((ImpModel*)c);
  return traced("fmi2ExitInitializationMode", fmi2OK);
}

fmi2Status fmi2Terminate(fmi2Component c) { return traced("fmi2Terminate", c ? fmi2OK : fmi2Error); }

fmi2Status fmi2Reset(fmi2Component c) {
  if (c == NULL) return fmi2Error;
  ImpModel* m = (ImpModel*)c;
  const fmi2CallbackFunctions cb = m->cb;
  char name[sizeof m->name], resources[sizeof m->resourceDir];
  memcpy(name, m->name, sizeof name);
  memcpy(resources, m->resourceDir, sizeof resources);
  const int logging = m->loggingOn;
  memset(m, 0, kImpModelClass.instanceSize);
  m->cb = cb;
  memcpy(m->name, name, sizeof name);
  memcpy(m->resourceDir, resources, sizeof resources);
  m->loggingOn = logging;
  kImpModelClass.reset(m);
  return traced("fmi2Reset", fmi2OK);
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

/* Every value reference checked before any value moves, so a bad one leaves nothing half-set. */
static fmi2Status checkVrs(fmi2Component c, const fmi2ValueReference vr[], size_t n, ImpVarType want, int forSet) {
  if (c == NULL) return fmi2Error;
  for (size_t k = 0; k < n; ++k)
    if (checkVr((ImpModel*)c, vr[k], want, forSet) != fmi2OK) return fmi2Error;
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  if (checkVrs(c, vr, n, IMP_T_REAL, 0) != fmi2OK) return fmi2Error;
  for (size_t k = 0; k < n; ++k) v[k] = ((ImpModel*)c)->r[vr[k]];
  return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
  if (checkVrs(c, vr, n, IMP_T_REAL, 1) != fmi2OK) return fmi2Error;
  for (size_t k = 0; k < n; ++k) ((ImpModel*)c)->r[vr[k]] = v[k];
  return fmi2OK;
}

/* Integer and Boolean share the int store; the type check keeps them apart. */
static fmi2Status getInts(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[], ImpVarType t) {
  if (checkVrs(c, vr, n, t, 0) != fmi2OK) return fmi2Error;
  for (size_t k = 0; k < n; ++k) v[k] = ((ImpModel*)c)->i[vr[k]];
  return fmi2OK;
}

static fmi2Status setInts(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[], ImpVarType t) {
  if (checkVrs(c, vr, n, t, 1) != fmi2OK) return fmi2Error;
  for (size_t k = 0; k < n; ++k) ((ImpModel*)c)->i[vr[k]] = v[k];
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
  return traced("fmi2DoStep", status);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {
  if (c == NULL || s != fmi2LastSuccessfulTime) return fmi2Discard;
  *v = ((ImpModel*)c)->time;
  return traced("fmi2GetRealStatus", fmi2OK);
}

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

/* The values stay valid until the instance's next call, as the standard asks of the host. */
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
  if (checkVrs(c, vr, n, IMP_T_STRING, 0) != fmi2OK) return fmi2Error;
  for (size_t k = 0; k < n; ++k) v[k] = ((ImpModel*)c)->s[vr[k]];
  return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
  if (checkVrs(c, vr, n, IMP_T_STRING, 1) != fmi2OK) return fmi2Error;
  ImpModel* m = (ImpModel*)c;
  for (size_t k = 0; k < n; ++k)
    if (v[k] == NULL || strlen(v[k]) >= IMP_MAX_STRING) {
      char text[96];
      snprintf(text, sizeof text, "value reference %u: no text, or longer than %d bytes", vr[k], IMP_MAX_STRING - 1);
      impLog(m, fmi2Error, text);
      return fmi2Error;
    }
  for (size_t k = 0; k < n; ++k) strcpy(m->s[vr[k]], v[k]);
  return fmi2OK;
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
  *v = ((ImpModel*)c)->terminated ? fmi2True : fmi2False;
  return traced("fmi2GetBooleanStatus", fmi2OK);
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
