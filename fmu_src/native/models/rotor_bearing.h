/* The RotorBearing model's own state (see rotor_bearing.c). */
#ifndef ROTORBEARING_ROTOR_BEARING_H
#define ROTORBEARING_ROTOR_BEARING_H

#include <stdint.h>

#include "bearing_run.h"
#include "interval_outputs.h"
#include "one_bearing_kernel.h"
#include "one_bearing_kernel_3d.h"
#include "static_contact.h"

typedef struct {
    int initialized;
    RbBearing bearing;              /* derived from the parameters at initialization */
    int three_dimensional;          /* contact_model 1: the contact of contact_3d.h and the state's z, vz */
    double state[RB_STATE_SIZE_3D]; /* x, y, vx, vy, rotor angle, cage angle; z, vz (contact_model 1) */
    int64_t solver_steps;           /* whole RK4 steps done */
    double extra_time;              /* s, sum of shortened last steps */
    double speed;                   /* rad/s at the communication point, for f_vc */
    RbBearingRun run;               /* the interval outputs' statistics, constants and the run's totals */
} ModelData;

#endif
