/* See instance.h.  The checks and messages follow the pythonfmu FMUs'
 * (fmu_src/rotorbearing_fmi/fmi_slave.py), so both flavours refuse the same
 * input with the same words; a failed call returns STATUS_ERROR and leaves
 * the instance usable. */
#include "instance.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

/* -- messages ------------------------------------------------------------------- */
void format_value(char *out, size_t size, double value) {
    /* as Python's repr: the shortest form that reads back the same, with a
     * decimal point or an exponent */
    if (isnan(value)) { snprintf(out, size, "nan"); return; }
    if (isinf(value)) { snprintf(out, size, value > 0 ? "inf" : "-inf"); return; }
    /* 15 digits are the shortest for a normal number whenever that many or fewer suffice; a
     * subnormal one has fewer significant digits (5e-324) */
    int first = value != 0.0 && fabs(value) < DBL_MIN ? 1 : 15;
    for (int digits = first; digits <= 17; digits++) {
        snprintf(out, size, "%.*g", digits, value);
        if (strtod(out, NULL) == value) break;
    }
    if (!strpbrk(out, ".e")) strncat(out, ".0", size - strlen(out) - 1);
}

int report(Instance *inst, const char *format, ...) {
    char message[MESSAGE_SIZE];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    if (inst->log) inst->log(inst, STATUS_ERROR, "logStatusError", message);
    return STATUS_ERROR;
}

static const char *kind_name(const Instance *inst, int integer, int fmi3_type) {
    if (inst->fmi_version == 2) return integer ? "Integer" : "Real";
    return fmi3_type == TYPE_FLOAT64 ? "Float64" : fmi3_type == TYPE_INT32 ? "Int32" : "UInt64";
}

const char *type_name(const Instance *inst, unsigned int vr) {
    return kind_name(inst, VARIABLES[vr].integer, VARIABLES[vr].fmi3_type);
}

static void describe(unsigned int vr, double value, char *out, size_t size) {
    if (VARIABLES[vr].integer && value == floor(value)) snprintf(out, size, "%.0f", value);
    else format_value(out, size, value);
}

/* -- lifecycle ------------------------------------------------------------------- */
static void set_start_values(Instance *inst) {
    memset(&inst->d, 0, sizeof inst->d);
    for (unsigned int vr = 0; vr < N_VARIABLES; vr++) inst->d.values[vr] = VARIABLES[vr].start;
    inst->d.phase = PHASE_INSTANTIATED;
}

Instance *instance_new(const char *name, int fmi_version, LogFunction *log, void *host, int logging_on) {
    Instance *inst = (Instance *)calloc(1, sizeof(Instance));
    if (!inst) return NULL;
    snprintf(inst->name, sizeof inst->name, "%s", name ? name : "");
    inst->fmi_version = fmi_version;
    inst->log = log;
    inst->host = host;
    inst->logging_on = logging_on;
    set_start_values(inst);
    return inst;
}

void instance_free(Instance *inst) { free(inst); }

void instance_reset(Instance *inst) { set_start_values(inst); }

double instance_time(const Instance *inst) {
    return inst->d.time_base + (double)inst->d.n_steps * inst->d.step_size;
}

/* -- values ---------------------------------------------------------------------- */
/* kind: FMI 2.0 integer (0/1), FMI 3.0 type (TYPE_*) */
static int matches(const Instance *inst, unsigned int vr, int kind) {
    return inst->fmi_version == 2 ? VARIABLES[vr].integer == kind : VARIABLES[vr].fmi3_type == kind;
}

int instance_is_variable(unsigned int vr) { return vr < N_VARIABLES && VARIABLES[vr].name != NULL; }

int instance_check_references(Instance *inst, const unsigned int *vr, size_t n, int kind, const char *kind_label) {
    if (n > 0 && !vr) return report(inst, "the value references are NULL");
    for (size_t i = 0; i < n; i++) {
        if (!instance_is_variable(vr[i]))
            return report(inst, "value reference %u is not a variable of %s", vr[i], MODEL_NAME);
        if (!matches(inst, vr[i], kind))
            return report(inst, "value reference %u (%s, a %s) is not a variable of type %s", vr[i],
                          VARIABLES[vr[i]].name, type_name(inst, vr[i]), kind_label);
    }
    return STATUS_OK;
}

/* Why value cannot be stored in variable vr, whether a setter or a restored state gives it (the
 * pythonfmu FMUs' fmi_slave.value_problem); 0 if it can.  The message is written on failure only:
 * this is on every set's path. */
static int value_problem(const Instance *inst, unsigned int vr, double value, char *msg, size_t size) {
    const VariableInfo *v = &VARIABLES[vr];
    char text[64];
    if (v->integer) {
        const char *allowed = NULL;
        char range[64];
        if (!(value == floor(value))) allowed = "an integer";
        else if (!(value >= -2147483648.0 && value <= 2147483647.0)) allowed = "a 32-bit integer";
        else if (((v->structural && inst->fmi_version == 3) || (v->causality == CAUSALITY_INPUT && v->checked))
                 && !(v->lo <= value && value <= v->hi)) {
            snprintf(range, sizeof range, "an integer in [%.0f, %.0f]", v->lo, v->hi);    /* it sizes arrays at once */
            allowed = range;
        }
        if (!allowed) return 0;
        describe(vr, value, text, sizeof text);
        snprintf(msg, size, "%s = %s is not allowed: must be %s", v->name, text, allowed);
        return 1;
    }
    if (!isfinite(value)) {
        format_value(text, sizeof text, value);
        snprintf(msg, size, "%s = %s is not allowed: must be a finite number [%s]", v->name, text, v->unit);
        return 1;
    }
    if (v->causality == CAUSALITY_INPUT && v->checked && !(v->lo <= value && value <= v->hi)) {
        format_value(text, sizeof text, value);
        snprintf(msg, size, "%s = %s is not allowed: must be in [%g, %g] [%s]", v->name, text, v->lo, v->hi, v->unit);
        return 1;
    }
    return 0;
}

static int accepted(Instance *inst, unsigned int vr, double value) {
    const VariableInfo *v = &VARIABLES[vr];
    char text[64], old[64], msg[MESSAGE_SIZE];
#define TEXTS (describe(vr, value, text, sizeof text), describe(vr, inst->d.values[vr], old, sizeof old), text)
    if (v->causality == CAUSALITY_OUTPUT)
        return report(inst, "%s is an output and cannot be set (value %s refused)", v->name, TEXTS);
    if (v->causality == CAUSALITY_CALCULATED_PARAMETER)
        return report(inst, "%s is a calculated parameter and cannot be set (value %s refused)", v->name, TEXTS);
    if (v->causality == CAUSALITY_PARAMETER && inst->d.phase >= PHASE_STEPPING)
        return report(inst, "%s is a fixed parameter and cannot be set after initialization (value %s refused; "
                      "it stays %s)", v->name, TEXTS, old);
    /* FMI 3.0: a structural parameter only in configuration mode, and nothing else there */
    if (inst->fmi_version == 3 && v->structural && inst->d.phase != PHASE_CONFIGURATION)
        return report(inst, "%s is a structural parameter and can be set only in configuration mode (value %s "
                      "refused; it stays %s)", v->name, TEXTS, old);
    if (inst->fmi_version == 3 && !v->structural && inst->d.phase == PHASE_CONFIGURATION)
        return report(inst, "%s is not a structural parameter and cannot be set in configuration mode (value %s "
                      "refused)", v->name, TEXTS);
#undef TEXTS
    if (value_problem(inst, vr, value, msg, sizeof msg)) return report(inst, "%s", msg);
    return STATUS_OK;
}

int instance_set(Instance *inst, const unsigned int *vr, size_t n, const double *values) {
    if (n > 0 && !values) return report(inst, "the values are NULL");
    if (inst->d.phase == PHASE_TERMINATED) return report(inst, "setting values refused: the FMU is terminated");
    for (size_t i = 0; i < n; i++) {     /* all or nothing: check every value before storing any */
        int status = accepted(inst, vr[i], values[i]);
        if (status != STATUS_OK) return status;
    }
    for (size_t i = 0; i < n; i++) inst->d.values[vr[i]] = values[i];
    if (inst->d.phase == PHASE_STEPPING && !inst->d.faulted) {
        char msg[MESSAGE_SIZE];
        if (model_inputs_changed(inst, msg, sizeof msg) != 0) return report(inst, "%s", msg);
    }
    return STATUS_OK;
}

int instance_get(Instance *inst, const unsigned int *vr, size_t n, double *values) {
    if (n > 0 && !values) return report(inst, "the value buffer is NULL");
    for (size_t i = 0; i < n; i++) values[i] = inst->d.values[vr[i]];
    return STATUS_OK;
}

/* -- the state machine ------------------------------------------------------------ */
int instance_setup_experiment(Instance *inst, double start_time) {
    char text[64];
    if (inst->d.phase != PHASE_INSTANTIATED)
        return report(inst, "setupExperiment refused: it must come before enterInitializationMode");
    if (!isfinite(start_time)) {
        format_value(text, sizeof text, start_time);
        return report(inst, "startTime = %s is not allowed: must be finite [s]", text);
    }
    inst->d.start_time = inst->d.time_base = start_time;
    return STATUS_OK;
}

int instance_enter_initialization(Instance *inst) {
    if (inst->d.phase != PHASE_INSTANTIATED)
        return report(inst, "enterInitializationMode refused: the FMU is already past instantiation "
                      "(reset it first)");
    inst->d.phase = PHASE_INITIALIZATION;
    return STATUS_OK;
}

static void fail(Instance *inst, const char *message) {
    if (!inst->d.faulted) {
        inst->d.faulted = 1;
        snprintf(inst->d.fault, sizeof inst->d.fault, "%s", message);
    }
    report(inst, "%s", message);
}

/* the ranges of the parameters, checked once their values are final */
static int check_parameter_ranges(Instance *inst, char *msg, size_t size) {
    for (unsigned int vr = 0; vr < N_VARIABLES; vr++) {
        const VariableInfo *v = &VARIABLES[vr];
        double value = inst->d.values[vr];
        if (v->causality != CAUSALITY_PARAMETER || !v->checked) continue;
        if (v->integer) {
            if (!(v->lo <= value && value <= v->hi)) {
                snprintf(msg, size, "%s = %.0f is not allowed: must be an integer in [%.0f, %.0f]", v->name, value,
                         v->lo, v->hi);
                return 1;
            }
            continue;
        }
        int ok = isfinite(value) && (value > v->lo || (v->lo_inclusive && value == v->lo))
                 && (value < v->hi || (v->hi_inclusive && value == v->hi));
        if (!ok) {
            char text[64];
            format_value(text, sizeof text, value);
            snprintf(msg, size, "%s = %s is not allowed: must be a finite number in %s%g, %g%s [%s]", v->name, text,
                     v->lo_inclusive ? "[" : "(", v->lo, v->hi, v->hi_inclusive ? "]" : ")", v->unit);
            return 1;
        }
    }
    return 0;
}

int instance_exit_initialization(Instance *inst) {
    char msg[MESSAGE_SIZE];
    if (inst->d.phase != PHASE_INITIALIZATION)
        return report(inst, "exitInitializationMode refused: the FMU is not in initialization mode "
                      "(call enterInitializationMode first)");
    inst->d.phase = PHASE_STEPPING;
    if (check_parameter_ranges(inst, msg, sizeof msg) != 0 || model_initialize(inst, msg, sizeof msg) != 0) {
        fail(inst, msg);
        return STATUS_ERROR;
    }
    return STATUS_OK;
}

int instance_do_step(Instance *inst, double current_time, double step_size) {
    char now_text[64], t_text[64], h_text[64], msg[MESSAGE_SIZE], fault[MESSAGE_SIZE + 128];
    double now = instance_time(inst);
    /* the values are formatted on the error paths only: this is every step's path */
#define T_TEXT (format_value(t_text, sizeof t_text, current_time), t_text)
    if (inst->d.faulted) return report(inst, "doStep at t = %s s refused: %s", T_TEXT, inst->d.fault);
    if (inst->d.phase != PHASE_STEPPING)
        return report(inst, inst->d.phase == PHASE_TERMINATED ? "doStep refused: the FMU is terminated" :
                      "doStep refused: the FMU is not initialized (call exitInitializationMode first)");
    if (!(isfinite(step_size) && step_size > 0.0)) {
        format_value(h_text, sizeof h_text, step_size);
        return report(inst, "doStep refused: communicationStepSize = %s is not allowed: must be a finite number "
                      "> 0 [s]", h_text);
    }
    if (!(isfinite(current_time) && fabs(current_time - now) <= 1e-9 * fmax(1.0, fabs(now)))) {
        format_value(now_text, sizeof now_text, now);
        return report(inst, "doStep refused: currentCommunicationPoint = %s s, but the FMU is at t = %s s", T_TEXT,
                      now_text);
    }
    if (!isfinite(now + step_size)) {
        format_value(h_text, sizeof h_text, step_size);
        return report(inst, "doStep refused: communicationStepSize = %s s would take the time past the largest "
                      "finite number", h_text);
    }
    if (model_check_step(inst, step_size, msg, sizeof msg) != 0)      /* refused before anything changed: no fault */
        return report(inst, "doStep refused: %s", msg);
    if (model_step(inst, step_size, msg, sizeof msg) != 0) {
        snprintf(fault, sizeof fault, "doStep from t = %s s: %s", T_TEXT, msg);
        fail(inst, fault);
        return STATUS_ERROR;
    }
    if (step_size != inst->d.step_size) {
        inst->d.time_base = now;
        inst->d.n_steps = 0;
        inst->d.step_size = step_size;
    }
    inst->d.n_steps += 1;
    return STATUS_OK;
#undef T_TEXT
}

int step_count_problem(double h, double solver_step, double max_steps, char *msg, size_t size) {
    char h_text[64], step_text[64];
    if (h / solver_step <= max_steps) return 0;
    format_value(h_text, sizeof h_text, h);
    format_value(step_text, sizeof step_text, solver_step);
    snprintf(msg, size, "communicationStepSize = %s s would take more than max_solver_steps_per_step = %.0f solver "
             "steps of solver_step = %s s (take shorter steps, or raise max_solver_steps_per_step)", h_text, max_steps,
             step_text);
    return 1;
}

int instance_terminate(Instance *inst) {
    if (inst->d.phase != PHASE_STEPPING && inst->d.phase != PHASE_INITIALIZATION)
        return report(inst, "terminate refused: the FMU is not initialized");
    inst->d.phase = PHASE_TERMINATED;
    return STATUS_OK;
}

/* -- FMU states -------------------------------------------------------------------- */
#define STATE_MAGIC "rotorbearing-fmu"
#define STATE_VERSION 1u

typedef struct {
    char magic[16];
    uint32_t version;
    uint32_t data_size;
    char model[32];
    uint64_t checksum;
} StateHeader;

static uint64_t checksum(const unsigned char *bytes, size_t n) {   /* FNV-1a */
    uint64_t hash = 1469598103934665603ull;
    for (size_t i = 0; i < n; i++) { hash ^= bytes[i]; hash *= 1099511628211ull; }
    return hash;
}

/* the largest step count a restored state may hold: counts stay exact as doubles */
#define MAX_STEP_COUNT 9007199254740992LL

/* Why the state s cannot be restored (fmi_slave._state_problem): every value as a setter checks
 * it, then the phase, the fault, the model's initialized flag against the phase, and the time. */
static int state_problem(const Instance *inst, const InstanceData *s, char *msg, size_t size) {
    char problem[MESSAGE_SIZE];
    for (unsigned int vr = 0; vr < N_VARIABLES; vr++)
        if (value_problem(inst, vr, s->values[vr], problem, sizeof problem)) {
            snprintf(msg, size, "the state's %s", problem);
            return 1;
        }
    const char *bad = NULL;
    int before = s->phase < PHASE_STEPPING;       /* instantiated, configuration or initialization mode */
    if (s->phase < PHASE_INSTANTIATED || s->phase > PHASE_TERMINATED
        || (s->phase == PHASE_CONFIGURATION && inst->fmi_version != 3))
        bad = "phase is not valid";
    else if (memchr(s->fault, 0, sizeof s->fault) == NULL || (s->faulted != 0 && s->faulted != 1)
             || (!s->faulted && s->fault[0] != 0) || (s->faulted && before))
        bad = "fault is not valid";
    else if ((s->model.initialized != 0 && s->model.initialized != 1) || (s->model.initialized && before)
             || (!s->model.initialized && s->phase == PHASE_STEPPING && !s->faulted))
        bad = "model does not match its phase";
    else if (s->n_steps < 0 || s->n_steps > MAX_STEP_COUNT || (before && s->n_steps != 0))
        bad = "step count is not valid";
    else if (!isfinite(s->start_time) || !isfinite(s->time_base) || !(s->step_size >= 0.0 && isfinite(s->step_size))
             || (s->n_steps > 0 && s->step_size == 0.0) || !isfinite(s->time_base + (double)s->n_steps * s->step_size))
        bad = "time is not valid";
    if (!bad) return 0;
    snprintf(msg, size, "the state's %s", bad);
    return 1;
}

/* A state checked before anything of it is used: as above, then the parameters' ranges (once
 * initialized) and the model's own part, in a scratch instance.  On success *out holds it with
 * everything that derives from the parameters rebuilt; on failure nothing is written. */
static int checked_state(Instance *inst, const InstanceData *state, InstanceData *out, const char *what) {
    char msg[MESSAGE_SIZE];
    Instance *scratch = (Instance *)malloc(sizeof(Instance));
    if (!scratch) return report(inst, "%s failed: out of memory", what);
    *scratch = *inst;
    scratch->d = *state;
    int bad = state_problem(inst, state, msg, sizeof msg) != 0
              || (state->model.initialized && check_parameter_ranges(scratch, msg, sizeof msg) != 0)
              || model_restored(scratch, msg, sizeof msg) != 0;
    if (!bad) *out = scratch->d;
    free(scratch);
    return bad ? report(inst, "%s refused: %s", what, msg) : STATUS_OK;
}

InstanceData *instance_get_state(Instance *inst) {
    InstanceData *copy = (InstanceData *)malloc(sizeof(InstanceData));
    if (!copy) { report(inst, "getFMUstate failed: out of memory"); return NULL; }
    *copy = inst->d;
    return copy;
}

int instance_set_state(Instance *inst, const InstanceData *state) {
    if (!state) return report(inst, "setFMUstate refused: the state is NULL");
    return checked_state(inst, state, &inst->d, "setFMUstate");   /* a state that does not fit loses nothing */
}

size_t instance_serialized_size(void) { return sizeof(StateHeader) + sizeof(InstanceData); }

void instance_serialize(const InstanceData *state, unsigned char *bytes) {
    StateHeader header;
    memset(&header, 0, sizeof header);
    memcpy(header.magic, STATE_MAGIC, sizeof header.magic);
    header.version = STATE_VERSION;
    header.data_size = (uint32_t)sizeof(InstanceData);
    snprintf(header.model, sizeof header.model, "%s", MODEL_NAME);
    header.checksum = checksum((const unsigned char *)state, sizeof(InstanceData));
    memcpy(bytes, &header, sizeof header);
    memcpy(bytes + sizeof header, state, sizeof(InstanceData));
}

int instance_deserialize(Instance *inst, const unsigned char *bytes, size_t size, InstanceData **state) {
    StateHeader header;
    if (!bytes || size != instance_serialized_size())
        return report(inst, "deserializing the FMU state refused: %lu bytes, expected %lu", (unsigned long)size,
                      (unsigned long)instance_serialized_size());
    memcpy(&header, bytes, sizeof header);
    if (memcmp(header.magic, STATE_MAGIC, sizeof header.magic) != 0 || header.version != STATE_VERSION
        || header.data_size != sizeof(InstanceData) || strncmp(header.model, MODEL_NAME, sizeof header.model) != 0)
        return report(inst, "deserializing the FMU state refused: not a state of %s (this version)", MODEL_NAME);
    if (header.checksum != checksum(bytes + sizeof header, sizeof(InstanceData)))
        return report(inst, "deserializing the FMU state refused: its checksum does not match (the bytes were "
                      "altered)");
    /* a host can recompute the checksum: the data is checked as setFMUstate checks it */
    InstanceData *read = (InstanceData *)malloc(sizeof(InstanceData));
    InstanceData *target = *state ? *state : (InstanceData *)malloc(sizeof(InstanceData));
    if (!read || !target) {
        free(read);
        if (target != *state) free(target);
        return report(inst, "deserializing the FMU state failed: out of memory");
    }
    memcpy(read, bytes + sizeof header, sizeof(InstanceData));
    int status = checked_state(inst, read, target, "deserializing the FMU state");
    free(read);
    if (status != STATUS_OK) {
        if (target != *state) free(target);
        return status;
    }
    *state = target;
    return STATUS_OK;
}
