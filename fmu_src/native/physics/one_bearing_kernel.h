/* The rotor on one bearing, natively: the same equations, in the same order of operations, as the numba
 * kernel (rotorbearing/one_bearing/kernel.py: the RK4 advance, with the bearing's contact of contact.h
 * inlined into each stage, as numba inlines rotorbearing/bearing/contact.py's).  A test holds the two
 * equal; any change to the physics goes into both. */
#ifndef ROTORBEARING_ONE_BEARING_KERNEL_H
#define ROTORBEARING_ONE_BEARING_KERNEL_H

#include <math.h>
#include <stdint.h>

#include "contact.h"
#include "faults.h"
#include "kinematics.h"
#include "stepping.h"    /* the status codes rb_advance returns */

/* kernel.CHANNEL_RESYNC: a fault channel's angle from exact trigonometry every this many steps */
#define RB_CHANNEL_RESYNC 64
#define RB_STATE_SIZE 6

/* kernel.stage_angles: cos and sin of the cage's and the rotor's angles at a step's three stage times, and
 * the rotor-fixed force along the rotor there (ra: unchanged from ra0 unless accelerating with it) */
typedef struct {
    double cpsi, spsi, cpsi_m, spsi_m, cpsi_e, spsi_e, cphi, sphi, cphi_m, sphi_m, cphi_e, sphi_e, ra, ra_m, ra_e;
} RbStageAngles;

RB_ALWAYS_INLINE void rb_stage_angles(double tau, double hh, double step, double omega, double alpha, double phi0,
                                      double psi0, double cage_ratio, int accelerating, int rotor_force,
                                      double unbalance, double rot_a, double ra0, double c_half_psi,
                                      double s_half_psi, double c_half_phi, double s_half_phi, RbStageAngles *g) {
    g->cphi = g->cphi_m = g->cphi_e = 1.0;
    g->sphi = g->sphi_m = g->sphi_e = 0.0;
    g->ra = g->ra_m = g->ra_e = ra0;
    if (accelerating) {
        double a0 = omega * tau + 0.5 * alpha * tau * tau;
        double am = omega * (tau + hh) + 0.5 * alpha * (tau + hh) * (tau + hh);
        double ae = omega * (tau + step) + 0.5 * alpha * (tau + step) * (tau + step);
        g->cpsi = cos(psi0 + cage_ratio * a0); g->spsi = sin(psi0 + cage_ratio * a0);
        g->cpsi_m = cos(psi0 + cage_ratio * am); g->spsi_m = sin(psi0 + cage_ratio * am);
        g->cpsi_e = cos(psi0 + cage_ratio * ae); g->spsi_e = sin(psi0 + cage_ratio * ae);
        if (rotor_force) {
            g->cphi = cos(phi0 + a0); g->sphi = sin(phi0 + a0);
            g->cphi_m = cos(phi0 + am); g->sphi_m = sin(phi0 + am);
            g->cphi_e = cos(phi0 + ae); g->sphi_e = sin(phi0 + ae);
            /* unbalance_force(unbalance, w, alpha)[0] = U*w*w */
            double w0 = omega + alpha * tau, wm = omega + alpha * (tau + hh), we = omega + alpha * (tau + step);
            g->ra = rot_a + unbalance * w0 * w0;
            g->ra_m = rot_a + unbalance * wm * wm;
            g->ra_e = rot_a + unbalance * we * we;
        }
    } else {
        double psi = psi0 + omega * cage_ratio * tau;
        g->cpsi = cos(psi); g->spsi = sin(psi);
        g->cpsi_m = g->cpsi * c_half_psi - g->spsi * s_half_psi;
        g->spsi_m = g->spsi * c_half_psi + g->cpsi * s_half_psi;
        g->cpsi_e = g->cpsi_m * c_half_psi - g->spsi_m * s_half_psi;
        g->spsi_e = g->spsi_m * c_half_psi + g->cpsi_m * s_half_psi;
        if (rotor_force) {
            double phi = phi0 + omega * tau;
            g->cphi = cos(phi); g->sphi = sin(phi);
            g->cphi_m = g->cphi * c_half_phi - g->sphi * s_half_phi;
            g->sphi_m = g->sphi * c_half_phi + g->cphi * s_half_phi;
            g->cphi_e = g->cphi_m * c_half_phi - g->sphi_m * s_half_phi;
            g->sphi_e = g->sphi_m * c_half_phi + g->cphi_m * s_half_phi;
        }
    }
}

/* kernel.state_outputs: bearing force, loaded balls, largest load and the rotor's
 * acceleration at state s, with the forces at speed omega and acceleration alpha */
void rb_state_outputs(const double *s, double omega, double alpha, const RbBearing *b, double fix_x, double fix_y,
                      double rot_a, double rot_b, double *fx, double *fy, int *n_loaded, double *max_load,
                      double *ax, double *ay);

/* Each ball's contact load [N] at state s, with the faults */
void rb_state_ball_loads(const double *s, const RbBearing *b, double *loads);

/* Advance s[6] by n_steps RK4 steps of h and one of h_last (if > 0); the
 * speed is omega + alpha*tau.  Accumulates into stats unless it is NULL.
 * Returns the status; *done the steps done. */
int rb_advance(double *s, int64_t n_steps, double h, double h_last, double omega, double alpha,
               const RbBearing *b, double fix_x, double fix_y, double rot_a, double rot_b, double *stats,
               int64_t *done);

#endif
