/* A plain C timing host for a native FMI 2.0 co-simulation FMU: it loads the
 * extracted FMU's library with dlopen and times doStep loops, nothing else in
 * the loop (no getReal, no Python), so the FMU's own cost per step shows.
 *
 *   dostep_host UNZIPPED_DIR MODEL_IDENTIFIER GUID SPAN REPEATS STEP [STEP ...]
 *
 * For each repeat, each STEP in turn (interleaved, so that the machine's load
 * falls on every step size alike): a fresh instance, initialized, then SPAN
 * simulated seconds of doStep(k*STEP, STEP).  Prints one line a STEP:
 *   STEP best_rtf median_rtf
 * with rtf = simulated s per wall s.  Exit status 0 when every call succeeded. */
#define _POSIX_C_SOURCE 199309L
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2FunctionTypes.h"
#include "host_logger.h"

#define MAX_STEPS 8
#define MAX_REPEATS 101

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int compare(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2DoStepTYPE *do_step;
    fmi2TerminateTYPE *terminate;
    fmi2FreeInstanceTYPE *free_instance;
} Api;

/* one timed run: simulated s per wall s, or a negative value on a failed call */
static double run(const Api *api, const char *resources, const char *guid, double span, double step) {
    static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = api->instantiate("timing", fmi2CoSimulation, guid, resources, &callbacks, fmi2False, fmi2False);
    if (!c) return -1.0;
    double rtf = -1.0;
    long n = (long)(span / step + 0.5);
    if (api->setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) <= fmi2Warning && api->enter(c) <= fmi2Warning
        && api->exit_init(c) <= fmi2Warning) {
        int ok = 1;
        double start = now();
        for (long k = 0; k < n && ok; k++) ok = api->do_step(c, (double)k * step, step, fmi2True) <= fmi2Warning;
        double wall = now() - start;
        if (ok) rtf = (double)n * step / wall;
        api->terminate(c);
    }
    api->free_instance(c);
    return rtf;
}

#define LOAD(field, name)                                                               \
    api.field = (fmi2##name##TYPE *)dlsym(lib, "fmi2" #name);                           \
    if (!api.field) { fprintf(stderr, "missing fmi2" #name "\n"); return 3; }

int main(int argc, char **argv) {
    if (argc < 7) {
        fprintf(stderr, "usage: %s UNZIPPED_DIR MODEL_IDENTIFIER GUID SPAN REPEATS STEP [STEP ...]\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1], *model = argv[2], *guid = argv[3];
    double span = atof(argv[4]);
    int repeats = atoi(argv[5]), n_steps = argc - 6;
    if (!(span > 0.0) || repeats < 1 || repeats > MAX_REPEATS || n_steps > MAX_STEPS) {
        fprintf(stderr, "SPAN must be > 0, REPEATS in [1, %d], at most %d STEPs\n", MAX_REPEATS, MAX_STEPS);
        return 2;
    }
    double steps[MAX_STEPS], rtf[MAX_STEPS][MAX_REPEATS];
    for (int i = 0; i < n_steps; i++) {
        steps[i] = atof(argv[6 + i]);
        if (!(steps[i] > 0.0 && steps[i] <= span)) {
            fprintf(stderr, "STEP = %s must be in (0, SPAN]\n", argv[6 + i]);
            return 2;
        }
    }
    char path[4096], resources[4200];
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, model);
    snprintf(resources, sizeof resources, "file://%s/resources", dir);
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "cannot load %s: %s\n", path, dlerror()); return 3; }
    Api api;
    LOAD(instantiate, Instantiate);
    LOAD(setup, SetupExperiment);
    LOAD(enter, EnterInitializationMode);
    LOAD(exit_init, ExitInitializationMode);
    LOAD(do_step, DoStep);
    LOAD(terminate, Terminate);
    LOAD(free_instance, FreeInstance);
    for (int r = 0; r < repeats; r++)
        for (int i = 0; i < n_steps; i++) {
            rtf[i][r] = run(&api, resources, guid, span, steps[i]);
            if (rtf[i][r] < 0.0) { fprintf(stderr, "a call failed at step %g\n", steps[i]); return 4; }
        }
    for (int i = 0; i < n_steps; i++) {
        qsort(rtf[i], (size_t)repeats, sizeof(double), compare);
        double median = repeats % 2 ? rtf[i][repeats / 2] : 0.5 * (rtf[i][repeats / 2 - 1] + rtf[i][repeats / 2]);
        printf("%.17g %.6g %.6g\n", steps[i], rtf[i][repeats - 1], median);
    }
    return 0;
}
