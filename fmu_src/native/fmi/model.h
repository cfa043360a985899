/* What each native model (rotor_bearing.c, motor_load.c, unbalance.c)
 * provides to the shared FMI glue (instance.c).  Each hook returns 0, or
 * non-zero with a message naming what went wrong in msg. */
#ifndef ROTORBEARING_MODEL_H
#define ROTORBEARING_MODEL_H

#include <stddef.h>

struct Instance;

/* Check the parameters' relations (their ranges are checked before), set up
 * the model from the values and compute the outputs. */
int model_initialize(struct Instance *inst, char *msg, size_t size);
/* Whether a step of h [s] can be taken at all (else it is refused, not a fault). */
int model_check_step(struct Instance *inst, double h, char *msg, size_t size);
/* Advance by h [s] from the current communication point. */
int model_step(struct Instance *inst, double h, char *msg, size_t size);
/* Outputs with direct feedthrough, after inputs were set while stepping. */
int model_inputs_changed(struct Instance *inst, char *msg, size_t size);
/* A state is being restored (into a scratch instance; its values, phase and time and, once
 * initialized, its parameters' ranges are checked): check the model's part and rebuild what
 * derives from the parameters. */
int model_restored(struct Instance *inst, char *msg, size_t size);
/* Array outputs (FMI 3.0): the number of values of variable vr, written to
 * values when it is not NULL; -1 if vr is not an array variable. */
long model_array(struct Instance *inst, unsigned int vr, double *values);

#endif
