/* The system FMUs (EVCompressor, EVCompressor2B): one FMI 2.0 co-simulation FMU that loads the native FMI 2.0
 * FMUs of its components from its resources and couples them as the harness's master does
 * (harness/engine/master.py, Jacobi), at the inner step coupling_step, whatever step its host takes.
 *
 * What it couples is data: resources/system.txt, written by the build from the harness's system (its
 * components, their start values, the connections, the dependency order, which components have direct
 * feedthrough, the variables it exposes and the rotor's accumulate_interval input).  On the first inner step of
 * each of the host's steps it sets the rotor's accumulate_interval to 0, on the others to 1: the rotor's interval
 * outputs (vibration levels, peak pressure, the friction and power means) then cover the host's whole step. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
#define LIBRARY_PLATFORM "win64"
#define LIBRARY_SUFFIX ".dll"
#else
#include <dlfcn.h>
#define LIBRARY_PLATFORM "linux64"
#define LIBRARY_SUFFIX ".so"
#endif

#include "fmi2Functions.h"

#define MAX_PARTS 8
#define MAX_LINKS 64
#define MAX_STARTS 64
#define MAX_EXPOSED 256
#define NAME_SIZE 128
#define PATH_SIZE 4096
#define MESSAGE_SIZE 1024
#define DEFAULT_COUPLING_STEP 1e-4
#define NO_VR 0xFFFFFFFFu

enum { REAL, INTEGER };
enum { PHASE_INSTANTIATED, PHASE_INITIALIZATION, PHASE_STEPPING, PHASE_TERMINATED, PHASE_FAILED };

struct System;

typedef struct {
    char name[NAME_SIZE], guid[NAME_SIZE];
    int feedthrough;
    void *library;
    fmi2Component component;
    fmi2CallbackFunctions callbacks;   /* its logger tells the host, its name before the message */
    struct System *system;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup_experiment;
    fmi2EnterInitializationModeTYPE *enter_initialization;
    fmi2ExitInitializationModeTYPE *exit_initialization;
    fmi2TerminateTYPE *terminate;
    fmi2ResetTYPE *reset;
    fmi2SetDebugLoggingTYPE *set_debug_logging;
    fmi2GetRealTYPE *get_real;
    fmi2SetRealTYPE *set_real;
    fmi2GetIntegerTYPE *get_integer;
    fmi2SetIntegerTYPE *set_integer;
    fmi2DoStepTYPE *do_step;
} Part;

/* a connection: the value moved from an output of part `from` to an input of part `to` */
typedef struct {
    int type, from, to;
    fmi2ValueReference from_vr, to_vr;
    double value;
} Link;

typedef struct {
    int type, part;
    fmi2ValueReference vr;
    double value;
} Start;

typedef struct {
    char name[NAME_SIZE];
    int type, part, settable;   /* settable: an input or a parameter */
    fmi2ValueReference vr;      /* the part's */
    fmi2ValueReference own;     /* the system FMU's */
} Exposed;

typedef struct System {
    char name[NAME_SIZE];
    fmi2CallbackFunctions host;
    int logging;
    Part parts[MAX_PARTS];
    int n_parts, order[MAX_PARTS];
    Link links[MAX_LINKS];
    int n_links;
    Start starts[MAX_STARTS];
    int n_starts;
    Exposed exposed[MAX_EXPOSED];
    int n_exposed;
    int accumulate_part;
    fmi2ValueReference accumulate_vr;
    fmi2ValueReference coupling_step_vr, time_vr;    /* the system's own variables */
    double coupling_step;
    double time_base;             /* the inner steps' times: time_base + n_steps * coupling_step */
    long long n_steps;
    int phase;
} System;

static void tell(System *s, fmi2Status status, const char *category, const char *format, ...) {
    if (!s->host.logger) return;
    if (status == fmi2OK && !s->logging) return;
    char message[MESSAGE_SIZE];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    s->host.logger(s->host.componentEnvironment, s->name, status, category, "%s", message);
}

/* a component's messages reach the host under the system's name, the component's name first */
static void part_logger(fmi2ComponentEnvironment environment, fmi2String instance, fmi2Status status,
                        fmi2String category, fmi2String format, ...) {
    Part *p = (Part *)environment;
    System *s = p->system;
    (void)instance;
    if (!s->host.logger) return;
    char message[MESSAGE_SIZE];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    s->host.logger(s->host.componentEnvironment, s->name, status, category, "%s: %s", p->name, message);
}

/* the path of a file: URI, percent-decoded: file:///x, file:/x, file://localhost/x -> /x; on Windows also
 * file:///C:/x and file://C:\x (hosts write both) -> C:/x; 0 if it is no file: URI */
static int uri_path(const char *uri, char *path, size_t size) {
    if (strncmp(uri, "file:", 5) != 0) return 0;
    const char *rest = uri + 5;
    if (strncmp(rest, "//localhost/", 12) == 0) rest += 11;
    while (rest[0] == '/' && rest[1] == '/') rest++;      /* one slash before the path */
#ifdef _WIN32
    if (rest[0] == '/' && rest[1] && rest[2] == ':') rest++;    /* /C:/... */
#endif
    size_t n = 0;
    for (const char *c = rest; *c && n + 1 < size; c++) {
        if (c[0] == '%' && c[1] && c[2]) {
            char hex[3] = {c[1], c[2], 0};
            path[n++] = (char)strtol(hex, NULL, 16);
            c += 2;
        } else {
            path[n++] = *c;
        }
    }
    path[n] = 0;
    while (n > 0 && (path[n - 1] == '/' || path[n - 1] == '\\')) path[--n] = 0;
    return 1;
}

static void *load_library(const char *path) {
#ifdef _WIN32
    return (void *)LoadLibraryA(path);
#else
    return dlopen(path, RTLD_NOW | RTLD_LOCAL);
#endif
}

static void *symbol(void *library, const char *name) {
#ifdef _WIN32
    return (void *)GetProcAddress((HMODULE)library, name);
#else
    return dlsym(library, name);
#endif
}

static void close_library(void *library) {
    if (!library) return;
#ifdef _WIN32
    FreeLibrary((HMODULE)library);
#else
    dlclose(library);
#endif
}

static int part_index(System *s, const char *name) {
    for (int i = 0; i < s->n_parts; i++)
        if (strcmp(s->parts[i].name, name) == 0) return i;
    return -1;
}

static int type_of(const char *text) { return strcmp(text, "Integer") == 0 ? INTEGER : REAL; }

/* resources/system.txt: one record a line (see system_build.py), read into s; 0, or 1 with the reason told */
static int read_description(System *s, const char *resources) {
    char path[PATH_SIZE], line[1024];
    snprintf(path, sizeof path, "%s/system.txt", resources);
    FILE *f = fopen(path, "r");
    if (!f) {
        tell(s, fmi2Error, "logStatusError", "cannot read the system's description %s", path);
        return 1;
    }
    int n_order = 0, bad = 0;
    while (!bad && fgets(line, sizeof line, f)) {
        char kind[32], a[NAME_SIZE], b[NAME_SIZE], c[NAME_SIZE], d[NAME_SIZE];
        unsigned int u, v;
        double x;
        if (line[0] == '#' || sscanf(line, "%31s", kind) != 1) continue;
        if (strcmp(kind, "component") == 0 && s->n_parts < MAX_PARTS && sscanf(line, "%*s %127s %127s %u", a, b, &u) == 3) {
            Part *p = &s->parts[s->n_parts++];
            snprintf(p->name, sizeof p->name, "%s", a);
            snprintf(p->guid, sizeof p->guid, "%s", b);
            p->feedthrough = (int)u;
        } else if (strcmp(kind, "order") == 0 && n_order < MAX_PARTS && sscanf(line, "%*s %127s", a) == 1) {
            int i = part_index(s, a);
            if (i < 0) bad = 1;
            else s->order[n_order++] = i;
        } else if (strcmp(kind, "start") == 0 && s->n_starts < MAX_STARTS
                   && sscanf(line, "%*s %127s %127s %u %lf", a, b, &u, &x) == 4) {
            Start *st = &s->starts[s->n_starts++];
            st->part = part_index(s, a);
            st->type = type_of(b);
            st->vr = u;
            st->value = x;
            bad = st->part < 0;
        } else if (strcmp(kind, "connect") == 0 && s->n_links < MAX_LINKS
                   && sscanf(line, "%*s %127s %127s %u %127s %u", a, b, &u, c, &v) == 5) {
            Link *l = &s->links[s->n_links++];
            l->type = type_of(a);
            l->from = part_index(s, b);
            l->from_vr = u;
            l->to = part_index(s, c);
            l->to_vr = v;
            l->value = 0.0;
            bad = l->from < 0 || l->to < 0;
        } else if (strcmp(kind, "accumulate") == 0 && sscanf(line, "%*s %127s %u", a, &u) == 2) {
            s->accumulate_part = part_index(s, a);
            s->accumulate_vr = u;
            bad = s->accumulate_part < 0;
        } else if (strcmp(kind, "coupling_step") == 0 && sscanf(line, "%*s %u", &u) == 1) {
            s->coupling_step_vr = u;
        } else if (strcmp(kind, "time") == 0 && sscanf(line, "%*s %u", &u) == 1) {
            s->time_vr = u;
        } else if (strcmp(kind, "variable") == 0 && s->n_exposed < MAX_EXPOSED
                   && sscanf(line, "%*s %127s %127s %127s %127s %u %u", a, b, c, d, &u, &v) == 6) {
            Exposed *e = &s->exposed[s->n_exposed++];
            snprintf(e->name, sizeof e->name, "%s", a);
            e->type = type_of(b);
            e->settable = strcmp(c, "parameter") == 0 || strcmp(c, "input") == 0;
            e->part = part_index(s, d);
            e->vr = u;
            e->own = v;
            bad = e->part < 0;
        } else {
            bad = 1;
        }
    }
    fclose(f);
    if (bad || n_order != s->n_parts || s->n_parts == 0) {
        tell(s, fmi2Error, "logStatusError", "the system's description %s is not valid: %s", path, line);
        return 1;
    }
    return 0;
}

static int load_part(System *s, Part *p, const char *resources, fmi2Boolean visible) {
    char path[PATH_SIZE], uri[PATH_SIZE + 16];
    snprintf(path, sizeof path, "%s/%s/binaries/%s/%s%s", resources, p->name, LIBRARY_PLATFORM, p->name,
             LIBRARY_SUFFIX);
    p->library = load_library(path);
    if (!p->library) {
        tell(s, fmi2Error, "logStatusError", "cannot load %s's binary %s", p->name, path);
        return 1;
    }
#define BIND(field, function) \
    if (!(p->field = (void *)symbol(p->library, function))) { \
        tell(s, fmi2Error, "logStatusError", "%s's binary %s has no %s", p->name, path, function); \
        return 1; \
    }
    BIND(instantiate, "fmi2Instantiate")
    BIND(free_instance, "fmi2FreeInstance")
    BIND(setup_experiment, "fmi2SetupExperiment")
    BIND(enter_initialization, "fmi2EnterInitializationMode")
    BIND(exit_initialization, "fmi2ExitInitializationMode")
    BIND(terminate, "fmi2Terminate")
    BIND(reset, "fmi2Reset")
    BIND(set_debug_logging, "fmi2SetDebugLogging")
    BIND(get_real, "fmi2GetReal")
    BIND(set_real, "fmi2SetReal")
    BIND(get_integer, "fmi2GetInteger")
    BIND(set_integer, "fmi2SetInteger")
    BIND(do_step, "fmi2DoStep")
#undef BIND
    p->system = s;
    p->callbacks.logger = part_logger;
    p->callbacks.allocateMemory = calloc;
    p->callbacks.freeMemory = free;
    p->callbacks.stepFinished = NULL;
    p->callbacks.componentEnvironment = p;
#ifdef _WIN32
    snprintf(uri, sizeof uri, "file:///%s/%s/resources", resources, p->name);
#else
    snprintf(uri, sizeof uri, "file://%s/%s/resources", resources, p->name);
#endif
    p->component = p->instantiate(p->name, fmi2CoSimulation, p->guid, uri, &p->callbacks, visible, s->logging);
    if (!p->component) {
        tell(s, fmi2Error, "logStatusError", "%s could not be instantiated", p->name);
        return 1;
    }
    return 0;
}

static fmi2Status set_value(Part *p, int type, fmi2ValueReference vr, double value) {
    if (type == INTEGER) {
        fmi2Integer i = (fmi2Integer)value;
        return p->set_integer(p->component, &vr, 1, &i);
    }
    fmi2Real r = value;
    return p->set_real(p->component, &vr, 1, &r);
}

static fmi2Status get_value(Part *p, int type, fmi2ValueReference vr, double *value) {
    fmi2Status status;
    if (type == INTEGER) {
        fmi2Integer i = 0;
        status = p->get_integer(p->component, &vr, 1, &i);
        *value = (double)i;
    } else {
        fmi2Real r = 0.0;
        status = p->get_real(p->component, &vr, 1, &r);
        *value = r;
    }
    return status;
}

static fmi2Status worst(fmi2Status a, fmi2Status b) { return a > b ? a : b; }

/* the outputs of part i that connections carry, read into them */
static fmi2Status read_outputs(System *s, int i) {
    fmi2Status status = fmi2OK;
    for (int k = 0; k < s->n_links && status <= fmi2Warning; k++)
        if (s->links[k].from == i)
            status = worst(status, get_value(&s->parts[i], s->links[k].type, s->links[k].from_vr, &s->links[k].value));
    return status;
}

/* the inputs of part i that connections feed, set from them */
static fmi2Status set_inputs(System *s, int i) {
    fmi2Status status = fmi2OK;
    for (int k = 0; k < s->n_links && status <= fmi2Warning; k++)
        if (s->links[k].to == i)
            status = worst(status, set_value(&s->parts[i], s->links[k].type, s->links[k].to_vr, s->links[k].value));
    return status;
}

static void free_system(System *s) {
    for (int i = 0; i < s->n_parts; i++) {
        Part *p = &s->parts[i];
        if (p->component) p->free_instance(p->component);
        close_library(p->library);
    }
    free(s);
}

static fmi2Status apply_starts(System *s) {
    fmi2Status status = fmi2OK;
    for (int k = 0; k < s->n_starts && status <= fmi2Warning; k++)
        status = worst(status, set_value(&s->parts[s->starts[k].part], s->starts[k].type, s->starts[k].vr,
                                         s->starts[k].value));
    return status;
}

/* ---- FMI 2.0 ---------------------------------------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources_uri,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible, fmi2Boolean logging) {
    if (!functions || !functions->logger) return NULL;
    System *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    snprintf(s->name, sizeof s->name, "%s", name ? name : "");
    s->host = *functions;
    s->logging = logging;
    s->coupling_step = DEFAULT_COUPLING_STEP;
    s->accumulate_part = -1;
    s->coupling_step_vr = s->time_vr = NO_VR;
    char resources[PATH_SIZE];
    (void)guid;    /* the host has checked it against the modelDescription it read */
    if (type != fmi2CoSimulation) {
        tell(s, fmi2Error, "logStatusError", "fmuType = %d is not allowed: this FMU is co-simulation only", (int)type);
        free(s);
        return NULL;
    }
    if (!resources_uri || !uri_path(resources_uri, resources, sizeof resources)) {
        tell(s, fmi2Error, "logStatusError", "fmuResourceLocation = %s is not allowed: must be a file: URI",
             resources_uri ? resources_uri : "(null)");
        free(s);
        return NULL;
    }
    if (read_description(s, resources) != 0) {
        free(s);
        return NULL;
    }
    for (int i = 0; i < s->n_parts; i++) {
        if (load_part(s, &s->parts[i], resources, visible) != 0) {
            free_system(s);
            return NULL;
        }
    }
    if (apply_starts(s) > fmi2Warning) {
        free_system(s);
        return NULL;
    }
    s->phase = PHASE_INSTANTIATED;
    return s;
}

void fmi2FreeInstance(fmi2Component c) {
    if (c) free_system((System *)c);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String categories[]) {
    System *s = (System *)c;
    fmi2Status status = fmi2OK;
    s->logging = on;
    for (int i = 0; i < s->n_parts; i++)
        status = worst(status, s->parts[i].set_debug_logging(s->parts[i].component, on, n, categories));
    return status;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolerance_defined, fmi2Real tolerance, fmi2Real start,
                               fmi2Boolean stop_defined, fmi2Real stop) {
    System *s = (System *)c;
    if (s->phase != PHASE_INSTANTIATED) {
        tell(s, fmi2Error, "logStatusError", "fmi2SetupExperiment is not allowed after initialization");
        return fmi2Error;
    }
    fmi2Status status = fmi2OK;
    for (int i = 0; i < s->n_parts && status <= fmi2Warning; i++)
        status = worst(status, s->parts[i].setup_experiment(s->parts[i].component, tolerance_defined, tolerance, start,
                                                            stop_defined, stop));
    s->time_base = start;
    s->n_steps = 0;
    return status;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    System *s = (System *)c;
    if (s->phase != PHASE_INSTANTIATED) {
        tell(s, fmi2Error, "logStatusError", "fmi2EnterInitializationMode is only allowed once, after instantiation");
        return fmi2Error;
    }
    fmi2Status status = fmi2OK;
    for (int i = 0; i < s->n_parts && status <= fmi2Warning; i++)
        status = worst(status, s->parts[i].enter_initialization(s->parts[i].component));
    if (status <= fmi2Warning) s->phase = PHASE_INITIALIZATION;
    return status;
}

/* as the harness's master leaves initialization: in dependency order, each part's inputs from the outputs read so
 * far, then its outputs read */
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    System *s = (System *)c;
    if (s->phase != PHASE_INITIALIZATION) {
        tell(s, fmi2Error, "logStatusError", "fmi2ExitInitializationMode is only allowed in initialization mode");
        return fmi2Error;
    }
    fmi2Status status = fmi2OK;
    for (int k = 0; k < s->n_parts && status <= fmi2Warning; k++) {
        int i = s->order[k];
        status = worst(status, set_inputs(s, i));
        if (status <= fmi2Warning) status = worst(status, s->parts[i].exit_initialization(s->parts[i].component));
        if (status <= fmi2Warning) status = worst(status, read_outputs(s, i));
    }
    s->phase = status <= fmi2Warning ? PHASE_STEPPING : PHASE_FAILED;
    return status;
}

/* one inner step of the harness's Jacobi scheme (master._loop): every part steps from t; the stateful parts'
 * outputs are read; then in dependency order each part's inputs are set, a feedthrough part's outputs read */
static fmi2Status inner_step(System *s, double t, double h, int first) {
    fmi2Status status = fmi2OK;
    if (s->accumulate_part >= 0)
        status = set_value(&s->parts[s->accumulate_part], INTEGER, s->accumulate_vr, first ? 0.0 : 1.0);
    for (int k = 0; k < s->n_parts && status <= fmi2Warning; k++) {
        Part *p = &s->parts[s->order[k]];
        status = worst(status, p->do_step(p->component, t, h, fmi2True));
        if (status > fmi2Warning) tell(s, status, "logStatusError", "%s's step from t = %.17g s failed", p->name, t);
    }
    for (int k = 0; k < s->n_parts && status <= fmi2Warning; k++)
        if (!s->parts[s->order[k]].feedthrough) status = worst(status, read_outputs(s, s->order[k]));
    for (int k = 0; k < s->n_parts && status <= fmi2Warning; k++) {
        int i = s->order[k];
        status = worst(status, set_inputs(s, i));
        if (s->parts[i].feedthrough && status <= fmi2Warning) status = worst(status, read_outputs(s, i));
    }
    return status;
}

static double system_time(const System *s) { return s->time_base + (double)s->n_steps * s->coupling_step; }

/* the host's step: whole inner steps and, where h is not a whole number of them, one shorter step last (the
 * harness's Grid.of); the inner steps' times are time_base + n coupling_step, as the harness's t0 + n step */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior) {
    System *s = (System *)c;
    (void)no_set_prior;
    if (s->phase != PHASE_STEPPING) {
        tell(s, fmi2Error, "logStatusError", s->phase == PHASE_FAILED ? "a step failed before: the system cannot go on"
                                                                        : "fmi2DoStep is only allowed after initialization");
        return fmi2Error;
    }
    double now = system_time(s);
    if (!(h > 0.0) || !isfinite(h)) {
        tell(s, fmi2Error, "logStatusError", "communicationStepSize = %.17g is not allowed: must be > 0 [s]", h);
        return fmi2Error;
    }
    if (fabs(t - now) > 1e-9 * (fabs(now) > 1.0 ? fabs(now) : 1.0)) {
        tell(s, fmi2Error, "logStatusError", "currentCommunicationPoint = %.17g is not allowed: must be the system's "
             "time %.17g [s]", t, now);
        return fmi2Error;
    }
    double hc = s->coupling_step;
    long long n_full = (long long)floor(h / hc * (1.0 + 1e-12));
    double last = h - (double)n_full * hc;
    if (last <= 1e-9 * hc) last = 0.0;
    fmi2Status status = fmi2OK;
    for (long long n = 0; n < n_full && status <= fmi2Warning; n++) {
        status = worst(status, inner_step(s, system_time(s), hc, n == 0));
        s->n_steps++;
    }
    if (last > 0.0 && status <= fmi2Warning) {
        status = worst(status, inner_step(s, system_time(s), last, n_full == 0));
        s->time_base = system_time(s) + last;
        s->n_steps = 0;
    }
    if (status > fmi2Warning) s->phase = PHASE_FAILED;
    return status;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    System *s = (System *)c;
    fmi2Status status = fmi2OK;
    for (int i = 0; i < s->n_parts; i++) status = worst(status, s->parts[i].terminate(s->parts[i].component));
    s->phase = PHASE_TERMINATED;
    return status;
}

fmi2Status fmi2Reset(fmi2Component c) {
    System *s = (System *)c;
    fmi2Status status = fmi2OK;
    for (int i = 0; i < s->n_parts; i++) status = worst(status, s->parts[i].reset(s->parts[i].component));
    for (int k = 0; k < s->n_links; k++) s->links[k].value = 0.0;
    s->coupling_step = DEFAULT_COUPLING_STEP;
    s->time_base = 0.0;
    s->n_steps = 0;
    if (status <= fmi2Warning) status = worst(status, apply_starts(s));
    s->phase = status <= fmi2Warning ? PHASE_INSTANTIATED : PHASE_FAILED;
    return status;
}

/* the exposed variable of value reference vr, or NULL (told) */
static const Exposed *exposed(System *s, fmi2ValueReference vr, int type, const char *function) {
    for (int i = 0; i < s->n_exposed; i++)
        if (s->exposed[i].own == vr && s->exposed[i].type == type) return &s->exposed[i];
    tell(s, fmi2Error, "logStatusError", "%s: value reference %u is not a variable of this type", function, vr);
    return NULL;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    System *s = (System *)c;
    fmi2Status status = fmi2OK;
    for (size_t i = 0; i < n && status <= fmi2Warning; i++) {
        if (vr[i] == s->coupling_step_vr) { value[i] = s->coupling_step; continue; }
        if (vr[i] == s->time_vr) { value[i] = system_time(s); continue; }
        const Exposed *e = exposed(s, vr[i], REAL, "fmi2GetReal");
        if (!e) return fmi2Error;
        double v;
        status = worst(status, get_value(&s->parts[e->part], REAL, e->vr, &v));
        value[i] = v;
    }
    return status;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]) {
    System *s = (System *)c;
    fmi2Status status = fmi2OK;
    for (size_t i = 0; i < n && status <= fmi2Warning; i++) {
        const Exposed *e = exposed(s, vr[i], INTEGER, "fmi2GetInteger");
        if (!e) return fmi2Error;
        double v;
        status = worst(status, get_value(&s->parts[e->part], INTEGER, e->vr, &v));
        value[i] = (fmi2Integer)v;
    }
    return status;
}

static fmi2Status set_coupling_step(System *s, double value) {
    if (s->phase != PHASE_INSTANTIATED && s->phase != PHASE_INITIALIZATION) {
        tell(s, fmi2Error, "logStatusError", "coupling_step is a fixed parameter: it cannot be set after initialization");
        return fmi2Error;
    }
    if (!(value > 0.0 && value <= 1.0)) {
        tell(s, fmi2Error, "logStatusError", "coupling_step = %.17g is not allowed: must be in (0, 1] [s]", value);
        return fmi2Error;
    }
    s->coupling_step = value;
    return fmi2OK;
}

/* every reference checked before any value is set */
static fmi2Status check_settable(System *s, const fmi2ValueReference vr[], size_t n, int type, const char *function) {
    for (size_t i = 0; i < n; i++) {
        if (type == REAL && vr[i] == s->coupling_step_vr) continue;
        if (type == REAL && vr[i] == s->time_vr) {
            tell(s, fmi2Error, "logStatusError", "%s: time is the system's: it cannot be set", function);
            return fmi2Error;
        }
        const Exposed *e = exposed(s, vr[i], type, function);
        if (!e) return fmi2Error;
        if (!e->settable) {
            tell(s, fmi2Error, "logStatusError", "%s: %s is an output: it cannot be set", function, e->name);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    System *s = (System *)c;
    if (check_settable(s, vr, n, REAL, "fmi2SetReal") != fmi2OK) return fmi2Error;
    fmi2Status status = fmi2OK;
    for (size_t i = 0; i < n && status <= fmi2Warning; i++) {
        if (vr[i] == s->coupling_step_vr) { status = worst(status, set_coupling_step(s, value[i])); continue; }
        const Exposed *e = exposed(s, vr[i], REAL, "fmi2SetReal");
        status = worst(status, set_value(&s->parts[e->part], REAL, e->vr, value[i]));
    }
    return status;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[]) {
    System *s = (System *)c;
    if (check_settable(s, vr, n, INTEGER, "fmi2SetInteger") != fmi2OK) return fmi2Error;
    fmi2Status status = fmi2OK;
    for (size_t i = 0; i < n && status <= fmi2Warning; i++) {
        const Exposed *e = exposed(s, vr[i], INTEGER, "fmi2SetInteger");
        status = worst(status, set_value(&s->parts[e->part], INTEGER, e->vr, (double)value[i]));
    }
    return status;
}

static fmi2Status none(fmi2Component c, const char *function) {
    tell((System *)c, fmi2Error, "logStatusError", "%s: this FMU has no such variables or capability", function);
    return fmi2Error;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[]) {
    (void)vr; (void)value;
    return n == 0 ? fmi2OK : none(c, "fmi2GetBoolean");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[]) {
    (void)vr; (void)value;
    return n == 0 ? fmi2OK : none(c, "fmi2SetBoolean");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String value[]) {
    (void)vr; (void)value;
    return n == 0 ? fmi2OK : none(c, "fmi2GetString");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String value[]) {
    (void)vr; (void)value;
    return n == 0 ? fmi2OK : none(c, "fmi2SetString");
}
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) { (void)state; return none(c, "fmi2GetFMUstate"); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) { (void)state; return none(c, "fmi2SetFMUstate"); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) { (void)state; return none(c, "fmi2FreeFMUstate"); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    (void)state; (void)size;
    return none(c, "fmi2SerializedFMUstateSize");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    (void)state; (void)bytes; (void)size;
    return none(c, "fmi2SerializeFMUstate");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    (void)bytes; (void)size; (void)state;
    return none(c, "fmi2DeSerializeFMUstate");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real du[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)du; (void)dz;
    return none(c, "fmi2GetDirectionalDerivative");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    return none(c, "fmi2SetRealInputDerivatives");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    return none(c, "fmi2GetRealOutputDerivatives");
}
fmi2Status fmi2CancelStep(fmi2Component c) { return none(c, "fmi2CancelStep"); }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Status *value) {
    (void)kind; (void)value;
    return none(c, "fmi2GetStatus");
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Real *value) {
    System *s = (System *)c;
    if (kind == fmi2LastSuccessfulTime) { *value = system_time(s); return fmi2OK; }
    return none(c, "fmi2GetRealStatus");
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Integer *value) {
    (void)kind; (void)value;
    return none(c, "fmi2GetIntegerStatus");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Boolean *value) {
    (void)kind; (void)value;
    return none(c, "fmi2GetBooleanStatus");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind kind, fmi2String *value) {
    (void)kind; (void)value;
    return none(c, "fmi2GetStringStatus");
}
