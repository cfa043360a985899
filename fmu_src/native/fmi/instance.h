/* The FMI state machine, value access with checks, error messages and FMU
 * states, shared by every native model and by the FMI 2.0 and 3.0 APIs
 * (fmi2_functions.c, fmi3_functions.c), which only translate types. */
#ifndef ROTORBEARING_INSTANCE_H
#define ROTORBEARING_INSTANCE_H

#include <stddef.h>
#include <stdint.h>

#include "model_config.h"

/* the statuses of both FMI versions have these values */
enum { STATUS_OK = 0, STATUS_WARNING = 1, STATUS_DISCARD = 2, STATUS_ERROR = 3, STATUS_FATAL = 4 };

typedef enum { PHASE_INSTANTIATED, PHASE_CONFIGURATION, PHASE_INITIALIZATION, PHASE_STEPPING,
               PHASE_TERMINATED } Phase;

#define MESSAGE_SIZE 1024

/* Everything an FMU state holds: plain data, copied as it is. */
typedef struct {
    double values[N_VARIABLES];
    int phase;
    int faulted;
    char fault[MESSAGE_SIZE];        /* the first model fault, sticky until reset */
    double start_time;
    double time_base;                /* time = time_base + n_steps * step_size */
    int64_t n_steps;
    double step_size;
    ModelData model;
} InstanceData;

struct Instance;
typedef void LogFunction(struct Instance *inst, int status, const char *category, const char *message);

typedef struct Instance {
    char name[256];
    int fmi_version;                 /* 2 or 3: the names of the types in messages */
    LogFunction *log;
    void *host;                      /* the API layer's callbacks and environment */
    int logging_on;
    InstanceData d;
} Instance;

Instance *instance_new(const char *name, int fmi_version, LogFunction *log, void *host, int logging_on);
void instance_free(Instance *inst);
void instance_reset(Instance *inst);

/* messages go to the host's logger; report returns STATUS_ERROR for `return report(...)` */
int report(Instance *inst, const char *format, ...);
void format_value(char *out, size_t size, double value);
const char *type_name(const Instance *inst, unsigned int vr);

/* value access: every reference and value checked before any is stored */
int instance_set(Instance *inst, const unsigned int *vr, size_t n, const double *values);
int instance_get(Instance *inst, const unsigned int *vr, size_t n, double *values);
/* whether vr is a scalar variable of the model (the table may have rows that are none) */
int instance_is_variable(unsigned int vr);
int instance_check_references(Instance *inst, const unsigned int *vr, size_t n, int kind, const char *kind_name);

int instance_setup_experiment(Instance *inst, double start_time);
int instance_enter_initialization(Instance *inst);
int instance_exit_initialization(Instance *inst);
int instance_do_step(Instance *inst, double current_time, double step_size);
/* for the models' model_check_step: a step of more than max_steps solver steps is refused (the
 * words of rotorbearing/stepping.py's step_count_problem); 0 if it can be taken */
int step_count_problem(double h, double solver_step, double max_steps, char *msg, size_t size);
int instance_terminate(Instance *inst);
double instance_time(const Instance *inst);

/* FMU states: a copy of InstanceData; serialized with a header and a checksum.  A state is
 * checked in full (every value, the phase, the time, the model) whenever it comes in. */
InstanceData *instance_get_state(Instance *inst);
int instance_set_state(Instance *inst, const InstanceData *state);
size_t instance_serialized_size(void);
void instance_serialize(const InstanceData *state, unsigned char *bytes);
/* *state: NULL, and a new state is allocated; or a state of this FMU's, overwritten (as getFMUstate
 * treats it).  On failure *state is left as it was. */
int instance_deserialize(Instance *inst, const unsigned char *bytes, size_t size, InstanceData **state);

/* variable access for the models */
#define VALUE(inst, vr) ((inst)->d.values[(vr)])

#endif
