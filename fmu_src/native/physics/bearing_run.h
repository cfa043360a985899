/* One ball bearing through a native model's run, as rotorbearing/bearing/run.py's BearingRun: its parameters'
 * relations, the kernel's bearing from them, its operating clearance and viscosity from its envelope inputs,
 * the run's totals and the checks of a restored state (its outputs of each interval: interval_outputs.h).
 * Shared by the models with a bearing (rotor_bearing.c: one; two_bearing.c: two, their variables prefixed),
 * which name the bearing's variables by an RbBearingRefs (bearing_config.h, written by the build from the
 * core's tables). */
#ifndef ROTORBEARING_BEARING_RUN_H
#define ROTORBEARING_BEARING_RUN_H

#include <stddef.h>
#include <stdint.h>

#include "bearing_config.h"    /* RB_OUT_*, RbBearingRefs, RB_BEARING_REFS: written by the build */
#include "contact.h"
#include "envelope.h"

struct Instance;

#define RB_KEPT_SIZE 4
/* interval_outputs.SETTLING_TIME_CONSTANTS: the start transient's time constants the warning waits for */
#define RB_SETTLING_TIME_CONSTANTS 5.0

/* values of a few arguments, kept with those arguments (rb_kept) */
typedef struct {
    double key[RB_KEPT_SIZE], value[RB_KEPT_SIZE];
    int valid;
} RbKept;

/* Whether k holds the values of these n arguments, bit for bit; if not, it takes them and the caller
 * computes k->value from them */
int rb_kept(RbKept *k, const double *key, int n);

/* interval_outputs.I_*: the interval accumulator's layout after its statistics (RB_ST_*) */
enum { RB_I_X_REF = RB_STATS_SIZE, RB_I_Y_REF, RB_I_VISCOUS_TORQUE, RB_I_VISCOUS_POWER, RB_I_SLOWEST, RB_I_DURATION,
       RB_I_STEPS, RB_INTERVAL_SIZE };

/* what a bearing's outputs take from its parameters, its interval statistics and its run's totals */
typedef struct {
    double stats[RB_STATS_SIZE];    /* the last step's statistics */
    double interval[RB_INTERVAL_SIZE];   /* the interval's, gathered over its steps (interval_outputs.I_*) */
    /* the interval outputs' constants, derived from the parameters */
    double pitch_diameter, pressure, load_friction;
    double dynamic_rating, static_rating, fatigue_limit;   /* N, the ones used */
    RbFilm film;
    /* the run's totals: friction energy [J], load history of the lives, the minimum-load warning given */
    double energy, cube_load_revolutions, revolutions, duration, modified_damage, warned_minimum_load;
    /* and the reference life's race damages, over a_ISO too (interval_outputs.T_INNER_DAMAGE ...) */
    double inner_damage, outer_damage, modified_inner_damage, modified_outer_damage;
    double warned_axial_load;       /* 1 once the axial-load warning was given */
    double warned_fit_lost;         /* 1 once the lost housing fit's warning was given */
    RbFitState fits;                /* the rings' fits at the operating point of the last step */
    double outer_ring_temperature;  /* K, of the last step's operating point */
    double viscosity;               /* m^2/s, the operating viscosity of the last step */
    double settling_time;           /* s: the minimum-load warning judges intervals that begin after it */
    double damage_capacity;         /* rb_damage_capacity of the dynamic rating used */
    double inner_capacity, outer_capacity;   /* Z Q_ci^3 [N^3], Z Q_ce^(10/3) [N^(10/3)] at the contact angle 0 */
    /* what the outputs take from the operating point alone, kept with the arguments it came
     * from: a steady run's steps skip it (the same functions of the same arguments) */
    RbKept base_viscosity;          /* of oil_temperature, viscosity_40, viscosity_100: the curve's */
    RbKept friction;                /* of omega, alpha, step, viscosity: m0, p0, the film's speed factor */
    RbKept at_mean_speed;           /* of the mean speed, viscosity: kappa, a_ISO's film term, F_rm */
    RbKept outer_a_iso;             /* of a_ISO: a_ISO^(10/9), the outer race's modified damage */
} RbBearingRun;

/* The relations between the bearing's parameters (parameters.validate, in its order): the races and the balls'
 * fit, the defect's width; then those of the operating envelope (parameters._check_envelope).  0, or 1 with
 * the message in msg. */
int rb_check_bearing_geometry(struct Instance *inst, const RbBearingRefs *r, char *msg, size_t size);
int rb_check_bearing_envelope(struct Instance *inst, const RbBearingRefs *r, char *msg, size_t size);

/* interval_outputs.settling_time: when a start transient that decays as exp(-decay_rate t) has settled [s] */
double rb_settling_time(double decay_rate);

/* The kernel's bearing b (all but mass, unbalance and limit) and the outputs' constants in run from the
 * parameters (all but the settling time, the rotor's); the ratings used into their calculated parameters. */
void rb_set_up_bearing(struct Instance *inst, const RbBearingRefs *r, RbBearing *b, RbBearingRun *run);

/* The operating clearance (into b) and viscosity (into run) from the envelope inputs, held over the next step,
 * and into their outputs. */
void rb_set_conditions(struct Instance *inst, const RbBearingRefs *r, RbBearing *b, RbBearingRun *run);

/* A restored state's bearing (the checks of rotorbearing/bearing/run.py's BearingRun.restore): its totals, then its
 * kept operating clearance (put into b, whose other fields rb_set_up_bearing rebuilt) and viscosity.  0, or 1
 * with the message in msg. */
int rb_restored_totals(const RbBearingRun *run, char *msg, size_t size);
/* A restored state's interval accumulator (run.restored_interval): finite, a whole count of steps of no less than 0. */
int rb_restored_interval(const RbBearingRun *run, char *msg, size_t size);
/* A restored state's progress: the state vector (n values, finite, the centre's x and y, its first two, within
 * the displacement limit, as the kernel keeps them), the step count, the speed and the time beyond whole steps. */
int rb_restored_progress(const double *state, int n, double limit, int64_t solver_steps, double speed,
                         double extra_time, char *msg, size_t size);
int rb_restored_conditions(struct Instance *inst, const RbBearingRefs *r, RbBearing *b, const RbBearingRun *run,
                           double clearance, char *msg, size_t size);

#endif
