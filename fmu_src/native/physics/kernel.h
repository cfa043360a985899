/* The native kernel: the same equations, in the same order of operations, as the numba kernel of
 * RotorBearing (rotorbearing/one_bearing/kernel.py: the RK4 advance) and the bearing's contact
 * (rotorbearing/bearing/contact.py, faults.py: the balls' forces, inlined beside the RK4 loop).
 * A test holds the two equal; any change to the physics goes into both. */
#ifndef ROTORBEARING_KERNEL_H
#define ROTORBEARING_KERNEL_H

#include <stdint.h>

#include "stepping.h"    /* the status codes rb_advance returns */

#define RB_MAX_BALLS 100
/* kernel.CHANNEL_RESYNC: a fault channel's angle from exact trigonometry every this many steps */
#define RB_CHANNEL_RESYNC 64
#define RB_STATE_SIZE 6


/* surface faults, as rotorbearing/bearing/faults.py's fault array: a localized defect
 * (kind 0 none, 1 outer race, 2 inner race, 3 ball) and race waviness */
typedef struct {
    int on;                      /* any fault acts: else the defect-free arithmetic */
    double kind, depth, half_width, cos_half, angle, spin, outer_amp, outer_order, inner_amp, inner_order, cos_angle,
        sin_angle, ball_inner_depth;  /* depth: a race defect's, a ball defect's at the outer race (F_DEPTH) */
    double outer_cos[RB_MAX_BALLS], outer_sin[RB_MAX_BALLS], inner_cos[RB_MAX_BALLS], inner_sin[RB_MAX_BALLS];
} RbFault;

typedef struct {
    double mass, damping, clearance, stiffness, unbalance, limit, cage_ratio;
    int n_balls;
    double ball_cos[RB_MAX_BALLS], ball_sin[RB_MAX_BALLS];
    RbFault fault;
} RbBearing;

/* faults.fault_array: the fault from the parameters (b->n_balls and b->cage_ratio set) */
void rb_set_up_fault(RbBearing *b, int location, double width, double depth, double angle, int outer_order,
                     double outer_amplitude, int inner_order, double inner_amplitude, double inner_race_radius,
                     double outer_race_radius, double ball_diameter);

/* kernel.state_outputs: bearing force, loaded balls, largest load and the rotor's
 * acceleration at state s, with the forces at speed omega and acceleration alpha */
void rb_state_outputs(const double *s, double omega, double alpha, const RbBearing *b, double fix_x, double fix_y,
                      double rot_a, double rot_b, double *fx, double *fy, int *n_loaded, double *max_load,
                      double *ax, double *ay);

void rb_ball_tables(int n_balls, double *ball_cos, double *ball_sin);

/* Restoring force of the balls (Fx, Fy), loaded balls, largest ball load. */
void rb_bearing_force(double x, double y, double cpsi, double spsi, const RbBearing *b,
                      double *fx, double *fy, int *n_loaded, double *max_load);

/* kernel.fault_force: rb_bearing_force with the faults of b->fault, at the fault channels' cos and sin
 * (cd, sd), (co, so), (ci, si) of rb_fault_angles; fills loads unless it is NULL */
void rb_fault_force(double x, double y, double cpsi, double spsi, const RbBearing *b, double cd, double sd, double co,
                    double so, double ci, double si, double *fx, double *fy, int *n_loaded, double *max_load,
                    double *loads);
/* kernel.fault_angles: the channels of rb_fault_force at rotor angle phi and cage angle psi */
void rb_fault_angles(double phi, double psi, const RbBearing *b, double *cd, double *sd, double *co, double *so,
                     double *ci, double *si);

/* The contact load of each ball [N] (0 where it is out of contact). */
void rb_ball_loads(double x, double y, double cpsi, double spsi, const RbBearing *b, double *loads);
/* The same at state s, with the faults */
void rb_state_ball_loads(const double *s, const RbBearing *b, double *loads);

/* interval statistics, as kernel.ST_*: sums weighted by the solver step of the
 * samples at the start of every step, x and y about the call's first sample */
enum { RB_ST_WEIGHT, RB_ST_X, RB_ST_Y, RB_ST_XX, RB_ST_YY, RB_ST_AX, RB_ST_AY, RB_ST_AXX, RB_ST_AYY, RB_ST_X_MIN,
       RB_ST_X_MAX, RB_ST_Y_MIN, RB_ST_Y_MAX, RB_ST_LOAD_PEAK, RB_ST_FR15, RB_ST_FR15_SPEED, RB_ST_FR3_SPEED,
       RB_ST_SPEED, RB_ST_FR, RB_STATS_SIZE };

void rb_reset_stats(double *stats);
/* kernel._accumulate: one sample (weight w, its solver step) into the interval statistics */
void rb_accumulate(double *stats, double w, double dx, double dy, double ax, double ay, double fbx, double fby,
                   double max_load, double speed);

/* Advance s[6] by n_steps RK4 steps of h and one of h_last (if > 0); the
 * speed is omega + alpha*tau.  Accumulates into stats unless it is NULL.
 * Returns the status; *done the steps done. */
int rb_advance(double *s, int64_t n_steps, double h, double h_last, double omega, double alpha,
               const RbBearing *b, double fix_x, double fix_y, double rot_a, double rot_b, double *stats,
               int64_t *done);

double rb_cage_ratio(double inner_race_radius, double outer_race_radius);
double rb_varying_compliance_frequency(double omega, int n_balls, double inner, double outer);

#define RB_PI 3.141592653589793
#define RB_RPM (2.0 * RB_PI / 60.0)

#endif
