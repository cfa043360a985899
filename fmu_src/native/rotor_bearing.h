/* The RotorBearing model's own state (see rotor_bearing.c). */
#ifndef ROTORBEARING_ROTOR_BEARING_H
#define ROTORBEARING_ROTOR_BEARING_H

#include <stdint.h>

#include "envelope.h"
#include "kernel.h"

#define RB_KEPT_SIZE 4

/* values of a few arguments, kept with those arguments (see rotor_bearing.c's kept) */
typedef struct {
    double key[RB_KEPT_SIZE], value[RB_KEPT_SIZE];
    int valid;
} RbKept;

typedef struct {
    int initialized;
    RbBearing bearing;              /* derived from the parameters at initialization */
    double state[RB_STATE_SIZE];    /* x, y, vx, vy, rotor angle, cage angle */
    int64_t solver_steps;           /* whole RK4 steps done */
    double extra_time;              /* s, sum of shortened last steps */
    double speed;                   /* rad/s at the communication point, for f_vc */
    double stats[RB_STATS_SIZE];    /* the last interval's statistics */
    /* the interval outputs' constants, derived from the parameters */
    double pitch_diameter, pressure, load_friction;
    double dynamic_rating, static_rating, fatigue_limit;   /* N, the ones used */
    RbFilm film;
    /* the run's totals: friction energy [J], load history of the lives, the minimum-load warning given */
    double energy, cube_load_revolutions, revolutions, duration, modified_damage, warned_minimum_load;
    double viscosity;               /* m^2/s, the operating viscosity of the last step */
    double damage_capacity;         /* rb_damage_capacity of the dynamic rating used */
    /* what the outputs take from the operating point alone, kept with the arguments it came
     * from: a steady run's steps skip it (the same functions of the same arguments) */
    RbKept base_viscosity;          /* of oil_temperature, viscosity_40, viscosity_100: the curve's */
    RbKept friction;                /* of omega, alpha, step, viscosity: m0, p0, the film's speed factor */
    RbKept at_mean_speed;           /* of the mean speed, viscosity: kappa, a_ISO's film term, F_rm */
} ModelData;

#endif
