/* The part of an FMI 2.0 co-simulation FMU that is the same for every IMP model: instances,
   value access by type, the step sequence and logging. A model defines one ImpModelClass named
   kImpModelClass and an instance struct that starts with an ImpModel; fmi2_model.c exports the
   fmi2* functions on top of it. */
#pragma once

#include "runtime/behavior/fmi2.h"

#define IMP_MAX_VARS 64    /* value references 0..63 */
#define IMP_MAX_STRING 256 /* bytes of a String value, with its NUL */
#define IMP_MAX_PATH 4096

typedef enum { IMP_T_NONE, IMP_T_REAL, IMP_T_INTEGER, IMP_T_BOOLEAN, IMP_T_STRING } ImpVarType;

typedef struct {
  fmi2CallbackFunctions cb;
  char name[128];
  int loggingOn;
  double time;
  double r[IMP_MAX_VARS]; /* Real values by value reference */
  int i[IMP_MAX_VARS];    /* Integer and Boolean values by value reference */
  int seen[IMP_MAX_VARS]; /* counter inputs as last taken by impInputDelta */
  char s[IMP_MAX_VARS][IMP_MAX_STRING]; /* String values by value reference */
  char resourceDir[IMP_MAX_PATH];       /* the resources/ folder as a path ("" if the URI was not file:) */
  double stopTime;                      /* as given to fmi2SetupExperiment, if stopTimeDefined */
  int stopTimeDefined;
  int terminated; /* the model asks to end the simulation (fmi2GetBooleanStatus(fmi2Terminated)) */
} ImpModel;

typedef struct {
  const char* guid;
  size_t instanceSize;                  /* sizeof the model's struct (starts with ImpModel) */
  ImpVarType (*typeOf)(fmi2ValueReference vr);
  int (*isSettable)(fmi2ValueReference vr);
  void (*reset)(ImpModel* m);           /* start values */
  void (*exitInitialization)(ImpModel* m);
  /* m->time is already the end of the step. A model that gets only part of the way returns
     fmi2Discard with m->time set to where it got (fmi2LastSuccessfulTime) and m->terminated
     set if it wants the simulation to end there. */
  fmi2Status (*step)(ImpModel* m, double h);
} ImpModelClass;

extern const ImpModelClass kImpModelClass;

void impLog(ImpModel* m, fmi2Status status, const char* message);

/* `file` inside the FMU's resources/ folder as a path in `out`; 0 on success, -1 if the host
   gave no file: URI or the path does not fit. */
int impResourcePath(const ImpModel* m, const char* file, char* out, size_t n);

/* Optional, for test models: called with each lifecycle call and fmi2DoStep as it returns. A
   weak symbol, so a model that does not define it needs nothing. */
void impTraceCall(const char* call, fmi2Status status) __attribute__((weak));

/* Counter inputs: Integer inputs the MR side adds 1 to per press (or sets, as a knob's
   angle). impInputDelta() is the change of input `vr` since it was last taken;
   impAcceptInputs() takes inputs 0..n-1 as they are (start values are not presses). */
int impInputDelta(ImpModel* m, int vr);
void impAcceptInputs(ImpModel* m, int n);
