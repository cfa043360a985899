/* The step loop the C hosts share: set up, initialize (with optional start
 * values "VR=VALUE"), then step to STOP and print "time,value" rows of one
 * Real output.  Returns 0 after a full run, or `failed` after printing which
 * call failed to `errors`. */
#ifndef STEP_LOOP_H
#define STEP_LOOP_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

typedef struct {
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2SetRealTYPE *SetReal;       /* may be NULL when there are no start values */
    fmi2DoStepTYPE *DoStep;
    fmi2GetRealTYPE *GetReal;
    fmi2TerminateTYPE *Terminate;
} StepApi;

#define STEP_LOOP_CHECK(call)                                                      \
    if ((call) > fmi2Warning) { fprintf(errors, "%s failed\n", #call); return failed; }

static int step_loop(const StepApi *api, fmi2Component c, fmi2ValueReference out_vr, double stop, double step,
                     int n_starts, char **starts, FILE *errors, int failed) {
    STEP_LOOP_CHECK(api->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, stop))
    STEP_LOOP_CHECK(api->EnterInitializationMode(c))
    for (int i = 0; i < n_starts; i++) {
        fmi2ValueReference vr = (fmi2ValueReference)atoi(starts[i]);
        const char *eq = strchr(starts[i], '=');
        fmi2Real value = eq ? atof(eq + 1) : 0.0;
        STEP_LOOP_CHECK(api->SetReal(c, &vr, 1, &value))
    }
    STEP_LOOP_CHECK(api->ExitInitializationMode(c))
    long n = (long)(stop / step + 0.5);   /* time is k * step, never a running sum */
    fmi2Real value;
    STEP_LOOP_CHECK(api->GetReal(c, &out_vr, 1, &value))
    printf("%.17g,%.17g\n", 0.0, value);
    for (long k = 0; k < n; k++) {
        STEP_LOOP_CHECK(api->DoStep(c, k * step, step, fmi2True))
        STEP_LOOP_CHECK(api->GetReal(c, &out_vr, 1, &value))
        printf("%.17g,%.17g\n", (k + 1) * step, value);
    }
    STEP_LOOP_CHECK(api->Terminate(c))
    return 0;
}

#endif
