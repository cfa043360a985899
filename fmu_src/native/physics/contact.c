/* See contact.h: the out-of-line forms of the contact, for the callers outside an RK4 loop. */
#include "contact.h"

#include <math.h>
#include <stddef.h>

void rb_ball_tables(int n_balls, double *ball_cos, double *ball_sin) {
    for (int j = 0; j < n_balls; j++) {
        /* numpy: 2*pi*arange(n)/n, i.e. (2*pi*j)/n */
        double beta = 2.0 * RB_PI * (double)j / (double)n_balls;
        ball_cos[j] = cos(beta);
        ball_sin[j] = sin(beta);
    }
}

void rb_bearing_force(double x, double y, double cpsi, double spsi, const RbBearing *b,
                      double *fx, double *fy, int *n_loaded, double *max_load) {
    rb_bearing_force_inline(x, y, cpsi, spsi, b, fx, fy, n_loaded, max_load, NULL);
}

void rb_bearing_force_life(double x, double y, double cpsi, double spsi, const RbBearing *b,
                           double *fx, double *fy, int *n_loaded, double *max_load, double *life) {
    rb_bearing_force_inline(x, y, cpsi, spsi, b, fx, fy, n_loaded, max_load, life);
}

void rb_ball_loads(double x, double y, double cpsi, double spsi, const RbBearing *b, double *loads) {
    double u = x * cpsi + y * spsi;
    double v = y * cpsi - x * spsi;
    for (int j = 0; j < b->n_balls; j++) {
        double deflection = u * b->ball_cos[j] + v * b->ball_sin[j] - b->clearance;
        loads[j] = deflection > 0.0 ? b->stiffness * deflection * sqrt(deflection) : 0.0;
    }
}

void rb_fault_force(double x, double y, double cpsi, double spsi, const RbBearing *b, double cd, double sd, double co,
                    double so, double ci, double si, double *fx, double *fy, int *n_loaded, double *max_load,
                    double *loads, double *life) {
    rb_fault_force_inline(x, y, cpsi, spsi, b, cd, sd, co, so, ci, si, fx, fy, n_loaded, max_load, loads, life);
}

void rb_fault_angles(double phi, double psi, const RbBearing *b, double *cd, double *sd, double *co, double *so,
                     double *ci, double *si) {
    const RbFault *f = &b->fault;
    double d;
    if (f->kind == 3.0) d = f->angle + f->spin * phi;
    else d = psi - phi - f->angle;
    *cd = cos(d); *sd = sin(d);
    if (f->kind == 1.0) {       /* as the advance does it: the cage's angle turned back by the defect's */
        double cpsi = cos(psi), spsi = sin(psi);
        *cd = cpsi * f->cos_angle + spsi * f->sin_angle;
        *sd = spsi * f->cos_angle - cpsi * f->sin_angle;
    }
    double o = f->outer_order * psi;
    double i = f->inner_order * (psi - phi);
    *co = cos(o); *so = sin(o); *ci = cos(i); *si = sin(i);
}

void rb_reset_stats(double *stats) {
    for (int i = 0; i < RB_STATS_SIZE; i++) stats[i] = 0.0;
    stats[RB_ST_X_MIN] = stats[RB_ST_Y_MIN] = INFINITY;
    stats[RB_ST_X_MAX] = stats[RB_ST_Y_MAX] = -INFINITY;
}

void rb_accumulate(double *stats, double w, double dx, double dy, double ax, double ay, double fbx, double fby,
                   double max_load, double speed, double inner_damage, double outer_damage, double axial,
                   double axial_factor) {
    rb_accumulate_inline(stats, w, dx, dy, ax, ay, fbx, fby, max_load, speed, inner_damage, outer_damage, axial,
                         axial_factor);
}

/* life.py's ISO 281:2007 Table 3 (f_0 F_a / C_0, e, Y; X = 0.56 past e), as life.equivalent_factors reads it */
static const double XY_RATIOS[] = {0.172, 0.345, 0.689, 1.03, 1.38, 2.07, 3.45, 5.17, 6.89};
static const double XY_E[] = {0.19, 0.22, 0.26, 0.28, 0.30, 0.34, 0.38, 0.42, 0.44};
static const double XY_Y[] = {2.30, 1.99, 1.71, 1.55, 1.45, 1.31, 1.15, 1.04, 1.00};
#define XY_ROWS 9
#define X_AXIAL 0.56

static double xy_value(const double *values, double ratio) {
    int last = XY_ROWS - 2;
    for (int i = 0; i <= last; i++) {
        if (ratio <= XY_RATIOS[i + 1] || i == last) {
            double x0 = XY_RATIOS[i], x1 = XY_RATIOS[i + 1];
            return values[i] + (values[i + 1] - values[i]) * (ratio - x0) / (x1 - x0);
        }
    }
    return values[last + 1];
}

double rb_equivalent_dynamic_load(double radial, double axial, double axial_factor) {
    radial = fabs(radial);
    axial = fabs(axial);
    if (axial == 0.0) return radial;
    double ratio = axial_factor * axial;
    ratio = ratio < XY_RATIOS[0] ? XY_RATIOS[0] : (ratio > XY_RATIOS[XY_ROWS - 1] ? XY_RATIOS[XY_ROWS - 1] : ratio);
    if (radial > 0.0 && axial / radial <= xy_value(XY_E, ratio)) return radial;
    return X_AXIAL * radial + xy_value(XY_Y, ratio) * axial;
}
