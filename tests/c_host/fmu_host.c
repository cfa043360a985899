/* A minimal FMI 2.0 co-simulation host in C, as a Modelica or Simulink tool
 * would be: it loads an extracted FMU's shared library, steps it through the
 * C API and prints "time,value" rows of one Real output.
 *
 *   fmu_host UNZIPPED_DIR MODEL_IDENTIFIER GUID OUTPUT_VR STOP STEP [VR=VALUE ...]
 *
 * The project's FMUs bring up their Python themselves.  Optionally the host
 * loads the library named by $FMU_HOST_LIBPYTHON with RTLD_GLOBAL first, as a
 * host of pythonfmu's plain binary must.  See the note before the end of main
 * on exiting. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"
#include "step_loop.h"

#ifdef _WIN32   /* the same host cross-compiled for Windows (MinGW-w64), for the native FMUs */
#include <windows.h>
#define PLATFORM "win64"
#define SUFFIX ".dll"
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
static const char *load_error(void) { return "LoadLibrary failed"; }
#else
#include <dlfcn.h>
#define PLATFORM "linux64"
#define SUFFIX ".so"
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *lib, const char *name) { return dlsym(lib, name); }
static const char *load_error(void) { return dlerror(); }
#endif

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s status %d] ", instance ? instance : "?", (int)status);
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
}

#define LOAD(name)                                                                 \
    fmi2##name##TYPE *name = (fmi2##name##TYPE *)symbol(lib, "fmi2" #name);        \
    if (!name) { fprintf(stderr, "missing fmi2" #name "\n"); return 3; }

int main(int argc, char **argv) {
    if (argc < 7) {
        fprintf(stderr, "usage: %s DIR MODEL_IDENTIFIER GUID OUTPUT_VR STOP STEP [VR=VALUE ...]\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1], *model = argv[2], *guid = argv[3];
    fmi2ValueReference out_vr = (fmi2ValueReference)atoi(argv[4]);
    double stop = atof(argv[5]), step = atof(argv[6]);

#ifndef _WIN32
    const char *libpython = getenv("FMU_HOST_LIBPYTHON");
    if (libpython && libpython[0] && !dlopen(libpython, RTLD_NOW | RTLD_GLOBAL)) {
        fprintf(stderr, "cannot load %s: %s\n", libpython, dlerror());
        return 3;
    }
#endif
    char path[4096], resources[4096];
    snprintf(path, sizeof path, "%s/binaries/" PLATFORM "/%s" SUFFIX, dir, model);
    snprintf(resources, sizeof resources, "file://%s/resources", dir);
    void *lib = open_library(path);
    if (!lib) { fprintf(stderr, "cannot load %s: %s\n", path, load_error()); return 3; }

    LOAD(Instantiate) LOAD(SetupExperiment) LOAD(EnterInitializationMode) LOAD(ExitInitializationMode)
    LOAD(DoStep) LOAD(GetReal) LOAD(SetReal) LOAD(Terminate) LOAD(FreeInstance)

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = Instantiate("c_host", fmi2CoSimulation, guid, resources, &callbacks, fmi2False, fmi2True);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 4; }
    StepApi api = {SetupExperiment, EnterInitializationMode, ExitInitializationMode, SetReal, DoStep, GetReal,
                   Terminate};
    int status = step_loop(&api, c, out_vr, stop, step, argc - 7, argv + 7, stderr, 4);
    if (status != 0) return status;
    FreeInstance(c);
    /* Only for pythonfmu's plain binary, with $FMU_HOST_FINALIZE set: its
     * export library resets a static shared_ptr from its destructor function
     * after the C++ runtime has destroyed it, and the process aborts at exit
     * unless its finalizePythonInterpreter ran first.  The project's launcher
     * exports no such function: it takes care of this itself. */
    void (*finalize)(void) = (void (*)(void))symbol(lib, "finalizePythonInterpreter");
    if (finalize && getenv("FMU_HOST_FINALIZE"))
        finalize();
    return 0;
}
