/* The radial bearing in equilibrium and RotorBearing's quasi-static step (fidelity 1): the same arithmetic,
 * operation for operation, as rotorbearing/bearing/static_contact.py and
 * rotorbearing/one_bearing/kernel_quasi_static.py. */
#ifndef ROTORBEARING_STATIC_CONTACT_H
#define ROTORBEARING_STATIC_CONTACT_H

#include "contact.h"

/* static_contact.MAX_ITERATIONS, FORCE_TOLERANCE, MAX_HALVINGS, REGULARISATION */
#define RB_STATIC_MAX_ITERATIONS 60
#define RB_STATIC_FORCE_TOLERANCE 1e-11
#define RB_STATIC_MAX_HALVINGS 40
#define RB_STATIC_REGULARISATION 1e-12
/* kernel_quasi_static.ROTOR_SAMPLES, CAGE_SAMPLES */
#define RB_QS_ROTOR_SAMPLES 8
#define RB_QS_CAGE_SAMPLES 4

/* static_contact.static_equilibrium: the displacement (*x, *y) [m], from its value on entry, at which the balls
 * of b carry the load (load_x, load_y) [N], the cage at psi (its cos and sin); 1 when the residual reached the
 * tolerance, else 0 */
int rb_static_equilibrium(double load_x, double load_y, double *x, double *y, double cpsi, double spsi,
                          const RbBearing *b);

/* kernel_quasi_static.quasi_static_advance: the state s advanced by duration [s] in the bearing's equilibrium,
 * the samples' statistics into stats; RB_OK, RB_NO_EQUILIBRIUM when an equilibrium was not found, RB_BEYOND_LIMIT
 * when it lies beyond b->limit (s then unchanged) */
int rb_quasi_static_advance(double *s, double duration, double omega, double alpha, const RbBearing *b,
                            double fix_x, double fix_y, double rot_a, double rot_b, double *stats);

#endif
