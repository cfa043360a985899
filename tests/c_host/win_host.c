/* A win64 FMI 2.0 co-simulation host for the tests under Wine: it loads an
 * extracted FMU's DLL, checks that it exports every FMI 2.0 co-simulation
 * function, then runs it and prints "time,value" rows of one Real output.
 *
 *   win_host.exe DLL GUID RESOURCE_URI OUTPUT_VR STOP STEP
 *
 * Exit status 0 after a full run; 4 when fmi2Instantiate returns NULL (the
 * logger's messages are printed on stdout); 3 when the DLL does not load or
 * lacks a function. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <windows.h>

#include "fmi2FunctionTypes.h"
#include "step_loop.h"

static const char *NAMES[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
    "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
    "fmi2Reset", "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal",
    "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep",
    "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
    "fmi2GetStringStatus"};

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list args;
    (void)env; (void)category;
    va_start(args, message);
    printf("[%s status %d] ", instance ? instance : "?", (int)status);
    vprintf(message, args);
    printf("\n");
    va_end(args);
}

#define LOAD(name) fmi2##name##TYPE *name = (fmi2##name##TYPE *)(void *)GetProcAddress(lib, "fmi2" #name);

int main(int argc, char **argv) {
    if (argc != 7) { fprintf(stderr, "usage: %s DLL GUID RESOURCE_URI OUTPUT_VR STOP STEP\n", argv[0]); return 2; }
    HMODULE lib = LoadLibraryExA(argv[1], NULL, LOAD_WITH_ALTERED_SEARCH_PATH);
    if (!lib) { printf("cannot load %s: error %lu\n", argv[1], (unsigned long)GetLastError()); return 3; }
    for (size_t i = 0; i < sizeof NAMES / sizeof *NAMES; i++)
        if (!GetProcAddress(lib, NAMES[i])) { printf("missing %s\n", NAMES[i]); return 3; }
    LOAD(GetVersion) LOAD(Instantiate) LOAD(SetupExperiment) LOAD(EnterInitializationMode)
    LOAD(ExitInitializationMode) LOAD(DoStep) LOAD(GetReal) LOAD(Terminate) LOAD(FreeInstance)
    printf("fmi2GetVersion: %s\n", GetVersion());
    fflush(stdout);
    fmi2ValueReference vr = (fmi2ValueReference)atoi(argv[4]);
    double stop = atof(argv[5]), step = atof(argv[6]);
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = Instantiate("wine", fmi2CoSimulation, argv[2], argv[3], &callbacks, fmi2False, fmi2False);
    if (!c) { printf("fmi2Instantiate returned NULL\n"); return 4; }
    StepApi api = {SetupExperiment, EnterInitializationMode, ExitInitializationMode, NULL, DoStep, GetReal,
                   Terminate};
    int status = step_loop(&api, c, vr, stop, step, 0, NULL, stdout, 5);
    if (status != 0) return status;
    FreeInstance(c);
    fflush(stdout);
    return 0;
}
