/* The part of an FMI 2.0 co-simulation FMU that is the same for every IMP model: instances,
   value access by type, the step sequence and logging. A model defines one ImpModelClass named
   kImpModelClass and an instance struct that starts with an ImpModel; fmi2_model.c exports the
   fmi2* functions on top of it. */
#pragma once

#include "runtime/behavior/fmi2.h"

#define IMP_MAX_VARS 64 /* value references 0..63 */

typedef enum { IMP_T_NONE, IMP_T_REAL, IMP_T_INTEGER, IMP_T_BOOLEAN } ImpVarType;

typedef struct {
  fmi2CallbackFunctions cb;
  char name[128];
  int loggingOn;
  double time;
  double r[IMP_MAX_VARS]; /* Real values by value reference */
  int i[IMP_MAX_VARS];    /* Integer and Boolean values by value reference */
  int seen[IMP_MAX_VARS]; /* counter inputs as last taken by impInputDelta */
} ImpModel;

typedef struct {
  const char* guid;
  size_t instanceSize;                  /* sizeof the model's struct (starts with ImpModel) */
  ImpVarType (*typeOf)(fmi2ValueReference vr);
  int (*isSettable)(fmi2ValueReference vr);
  void (*reset)(ImpModel* m);           /* start values */
  void (*exitInitialization)(ImpModel* m);
  fmi2Status (*step)(ImpModel* m, double h);  /* m->time is already the end of the step */
} ImpModelClass;

extern const ImpModelClass kImpModelClass;

void impLog(ImpModel* m, fmi2Status status, const char* message);

/* Counter inputs: Integer inputs the MR side adds 1 to per press (or sets, as a knob's
   angle). impInputDelta() is the change of input `vr` since it was last taken;
   impAcceptInputs() takes inputs 0..n-1 as they are (start values are not presses). */
int impInputDelta(ImpModel* m, int vr);
void impAcceptInputs(ImpModel* m, int n);
