/* The rotor on one bearing with the contact in three dimensions, natively: the same equations, in the same
 * order of operations, as the numba kernel (rotorbearing/one_bearing/kernel_3d.py), with contact_3d.h's force
 * inlined into each RK4 stage.  A test holds the two equal; any change to the physics goes into both. */
#ifndef ROTORBEARING_ONE_BEARING_KERNEL_3D_H
#define ROTORBEARING_ONE_BEARING_KERNEL_3D_H

#include <stdint.h>

#include "contact_3d.h"
#include "one_bearing_kernel.h"    /* rb_stage_angles */
#include "stepping.h"    /* the status codes rb_advance_3d returns */

/* kernel_3d.STATE_SIZE: x, y, vx, vy, rotor angle, cage angle, z, vz */
#define RB_STATE_SIZE_3D 8
/* kernel_3d.RECORD_COLUMNS_3D */
enum { RB_R3_X, RB_R3_Y, RB_R3_VX, RB_R3_VY, RB_R3_PHI, RB_R3_PSI, RB_R3_FX, RB_R3_FY, RB_R3_LOADED, RB_R3_LARGEST,
       RB_R3_AX, RB_R3_AY, RB_R3_Z, RB_R3_VZ, RB_R3_FZ, RB_R3_MX, RB_R3_MY, RB_R3_ANGLE_MIN, RB_R3_ANGLE_MAX,
       RB_R3_AZ, RB_RECORD_3D_SIZE };

/* Advance s[8] by n_steps RK4 steps of h and one of h_last (if > 0); the speed is omega + alpha*tau, the
 * axial force fix_z less spring_stiffness*z.  Accumulates into stats unless it is NULL.  Returns the status;
 * *done the steps done. */
int rb_advance_3d(double *s, int64_t n_steps, double h, double h_last, double omega, double alpha,
                  const RbBearing *b, double spring_stiffness, double fix_x, double fix_y, double fix_z, double rot_a,
                  double rot_b, double *stats, int64_t *done);

/* kernel_3d.write_record_3d: a row of RB_RECORD_3D_SIZE at state s, each ball's load and contact angle into
 * loads and angles */
void rb_record_3d(const double *s, double omega, double alpha, const RbBearing *b, double spring_stiffness,
                  double fix_x, double fix_y, double fix_z, double rot_a, double rot_b, double *loads, double *angles,
                  double *row);

#endif
