/* A C host that puts the FMUs' life cycle through what hosts do: several FMUs
 * in one process, an instance freed and another instantiated, the library
 * unloaded and loaded again, and a process that exits with everything still
 * loaded and instantiated.
 *
 *   lifecycle_host MODE STEPS DIR MODEL_IDENTIFIER GUID OUTPUT_VR [DIR MODEL GUID VR ...]
 *
 * MODE: "free"   instantiate, run and free each FMU, then once more each;
 *       "unload" the same, with dlclose after the first round and dlopen again;
 *       "keep"   instantiate and run each, then exit without freeing or unloading;
 *       "late"   instantiate and run each, and free them from an exit handler
 *                registered before the FMUs were loaded (as a C++ host's static
 *                destructors do), so that it runs after the FMUs' own.
 * Prints "MODEL ROUND VALUE" per run; exit status 0 when every call succeeded. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"
#include "host_logger.h"

#define MAX_FMUS 8

typedef struct {
    const char *dir, *model, *guid;
    fmi2ValueReference vr;
    void *lib;
    fmi2Component c;
} fmu_t;

static int load(fmu_t *f) {
    char path[4096];
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", f->dir, f->model);
    f->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!f->lib) fprintf(stderr, "cannot load %s: %s\n", path, dlerror());
    return f->lib != NULL;
}

#define SYMBOL(f, name) ((fmi2##name##TYPE *)dlsym((f)->lib, "fmi2" #name))
#define CHECK(call) if ((call) > fmi2Warning) { fprintf(stderr, "%s: %s failed\n", f->model, #call); return 0; }

static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
static fmu_t fmus[MAX_FMUS];
static int n_fmus;

static int run(fmu_t *f, int steps, int round) {
    char resources[4200];
    snprintf(resources, sizeof resources, "file://%s/resources", f->dir);
    f->c = SYMBOL(f, Instantiate)(f->model, fmi2CoSimulation, f->guid, resources, &callbacks, fmi2False, fmi2False);
    if (!f->c) { fprintf(stderr, "%s: fmi2Instantiate failed\n", f->model); return 0; }
    CHECK(SYMBOL(f, SetupExperiment)(f->c, fmi2False, 0.0, 0.0, fmi2False, 0.0))
    CHECK(SYMBOL(f, EnterInitializationMode)(f->c))
    CHECK(SYMBOL(f, ExitInitializationMode)(f->c))
    for (int k = 0; k < steps; k++) CHECK(SYMBOL(f, DoStep)(f->c, k * 1e-4, 1e-4, fmi2True))
    fmi2Real value;
    CHECK(SYMBOL(f, GetReal)(f->c, &f->vr, 1, &value))
    printf("%s %d %.17g\n", f->model, round, value);
    return 1;
}

static int finish(fmu_t *f) {
    CHECK(SYMBOL(f, Terminate)(f->c))
    SYMBOL(f, FreeInstance)(f->c);
    f->c = NULL;
    return 1;
}

static void free_late(void) {
    for (int i = 0; i < n_fmus; i++) {
        fmu_t *f = &fmus[i];
        SYMBOL(f, Terminate)(f->c);   /* may fail: the FMU may already have let go of Python */
        SYMBOL(f, FreeInstance)(f->c);
    }
    printf("freed late\n");
}

int main(int argc, char **argv) {
    if (argc < 7 || (argc - 3) % 4 != 0 || (argc - 3) / 4 > MAX_FMUS) {
        fprintf(stderr, "usage: %s free|unload|keep|late STEPS DIR MODEL GUID VR [DIR MODEL GUID VR ...]\n", argv[0]);
        return 2;
    }
    const char *mode = argv[1];
    int steps = atoi(argv[2]), n = (argc - 3) / 4;
    if (strcmp(mode, "late") == 0) atexit(free_late);
    for (int i = 0; i < n; i++) {
        fmus[i] = (fmu_t){argv[3 + 4 * i], argv[4 + 4 * i], argv[5 + 4 * i],
                          (fmi2ValueReference)atoi(argv[6 + 4 * i]), NULL, NULL};
        if (!load(&fmus[i])) return 3;
    }
    for (int i = 0; i < n; i++, n_fmus++)
        if (!run(&fmus[i], steps, 1)) return 4;
    if (strcmp(mode, "keep") == 0 || strcmp(mode, "late") == 0) return 0;  /* instances alive at exit */
    for (int i = 0; i < n; i++)
        if (!finish(&fmus[i])) return 4;
    if (strcmp(mode, "unload") == 0) {
        for (int i = 0; i < n; i++) dlclose(fmus[i].lib);
        for (int i = 0; i < n; i++)
            if (!load(&fmus[i])) return 3;
    }
    for (int i = 0; i < n; i++)
        if (!run(&fmus[i], steps, 2) || !finish(&fmus[i])) return 4;
    if (strcmp(mode, "unload") == 0)
        for (int i = 0; i < n; i++) dlclose(fmus[i].lib);
    return 0;
}
