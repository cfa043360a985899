/* See one_bearing_kernel_3d.h.  Evaluates exactly as the numba kernel does (one_bearing_kernel.c says how). */
#include "one_bearing_kernel_3d.h"

#include <math.h>
#include <stddef.h>

/* kernel_3d._acceleration_3d: the rotor's acceleration and the bearing's radial force and largest load */
RB_ALWAYS_INLINE void acceleration_3d(double x, double y, double z, double vx, double vy, double vz, double cpsi,
                                      double spsi, double cphi, double sphi, double inv_mass, const RbBearing *b,
                                      double spring_stiffness, double fix_x, double fix_y, double fix_z, double rot_a,
                                      double rot_b, double *ax, double *ay, double *az, double *fbx, double *fby,
                                      double *largest, double *life, double *fbz) {
    double mx, my;
    int loaded;
    rb_bearing_force_3d_inline(x, y, z, cpsi, spsi, b, fbx, fby, fbz, &mx, &my, &loaded, largest, life);
    double fx = fix_x + rot_a * cphi - rot_b * sphi - b->damping * vx - *fbx;
    double fy = fix_y + rot_a * sphi + rot_b * cphi - b->damping * vy - *fby;
    double fz = fix_z - spring_stiffness * z - b->damping * vz - *fbz;
    *ax = fx * inv_mass;
    *ay = fy * inv_mass;
    *az = fz * inv_mass;
}

int rb_advance_3d(double *s, int64_t n_steps, double h, double h_last, double omega, double alpha,
                  const RbBearing *b, double spring_stiffness, double fix_x, double fix_y, double fix_z, double rot_a,
                  double rot_b, double *stats, int64_t *done) {
    double x = s[0], y = s[1], vx = s[2], vy = s[3], phi0 = s[4], psi0 = s[5], z = s[6], vz = s[7];
    const double x_ref = x, y_ref = y;
    const double cage_ratio = b->cage_ratio, unbalance = b->unbalance, limit = b->limit;
    double inv_mass = 1.0 / b->mass;
    /* K^(1/3): the life's sums (contact_3d.bearing_force_3d_life) */
    double stiffness_cbrt = stats ? pow(b->stiffness, 1.0 / 3.0) : 0.0, life[2] = {0.0, 0.0};
    int64_t n_total = n_steps + (h_last > 0.0 ? 1 : 0);
    int accelerating = alpha != 0.0;
    double ra0 = rot_a + unbalance * omega * omega;
    double rb = rot_b + -unbalance * alpha;
    int rotor_force = ra0 != 0.0 || rb != 0.0 || (accelerating && unbalance != 0.0);
    double step = h;
    double c_half_psi = cos(0.5 * step * omega * cage_ratio), s_half_psi = sin(0.5 * step * omega * cage_ratio);
    double c_half_phi = 1.0, s_half_phi = 0.0;
    if (rotor_force) { c_half_phi = cos(0.5 * step * omega); s_half_phi = sin(0.5 * step * omega); }
    for (int64_t k = 0; k < n_total; k++) {
        if (k == n_steps) {
            step = h_last;
            c_half_psi = cos(0.5 * step * omega * cage_ratio);
            s_half_psi = sin(0.5 * step * omega * cage_ratio);
            if (rotor_force) { c_half_phi = cos(0.5 * step * omega); s_half_phi = sin(0.5 * step * omega); }
        }
        double hh = 0.5 * step;
        double tau = (double)k * h;
        RbStageAngles g;
        rb_stage_angles(tau, hh, step, omega, alpha, phi0, psi0, cage_ratio, accelerating, rotor_force, unbalance, rot_a,
                        ra0, c_half_psi, s_half_psi, c_half_phi, s_half_phi, &g);
        double cpsi = g.cpsi, spsi = g.spsi, cpsi_m = g.cpsi_m, spsi_m = g.spsi_m, cpsi_e = g.cpsi_e, spsi_e = g.spsi_e;
        double cphi = g.cphi, sphi = g.sphi, cphi_m = g.cphi_m, sphi_m = g.sphi_m, cphi_e = g.cphi_e, sphi_e = g.sphi_e;
        double ra = g.ra, ra_m = g.ra_m, ra_e = g.ra_e;
        double ax1, ay1, az1, ax2, ay2, az2, ax3, ay3, az3, ax4, ay4, az4, fbx, fby, fbz, largest;
        /* two inlined forms, with and without the life's sums: no test in the contact's loop */
        if (stats) {
            acceleration_3d(x, y, z, vx, vy, vz, cpsi, spsi, cphi, sphi, inv_mass, b, spring_stiffness, fix_x, fix_y,
                            fix_z, ra, rb, &ax1, &ay1, &az1, &fbx, &fby, &largest, life, &fbz);
            rb_accumulate_inline(stats, step, x - x_ref, y - y_ref, ax1, ay1, fbx, fby, largest, omega + alpha * tau,
                                 life[0], life[1] * stiffness_cbrt, fbz, b->axial_factor);
        } else {
            acceleration_3d(x, y, z, vx, vy, vz, cpsi, spsi, cphi, sphi, inv_mass, b, spring_stiffness, fix_x, fix_y,
                            fix_z, ra, rb, &ax1, &ay1, &az1, &fbx, &fby, &largest, NULL, &fbz);
        }
        double vx2 = vx + hh * ax1, vy2 = vy + hh * ay1, vz2 = vz + hh * az1;
        acceleration_3d(x + hh * vx, y + hh * vy, z + hh * vz, vx2, vy2, vz2, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass,
                        b, spring_stiffness, fix_x, fix_y, fix_z, ra_m, rb, &ax2, &ay2, &az2, &fbx, &fby, &largest, NULL,
                        &fbz);
        double vx3 = vx + hh * ax2, vy3 = vy + hh * ay2, vz3 = vz + hh * az2;
        acceleration_3d(x + hh * vx2, y + hh * vy2, z + hh * vz2, vx3, vy3, vz3, cpsi_m, spsi_m, cphi_m, sphi_m,
                        inv_mass, b, spring_stiffness, fix_x, fix_y, fix_z, ra_m, rb, &ax3, &ay3, &az3, &fbx, &fby,
                        &largest, NULL, &fbz);
        double vx4 = vx + step * ax3, vy4 = vy + step * ay3, vz4 = vz + step * az3;
        acceleration_3d(x + step * vx3, y + step * vy3, z + step * vz3, vx4, vy4, vz4, cpsi_e, spsi_e, cphi_e, sphi_e,
                        inv_mass, b, spring_stiffness, fix_x, fix_y, fix_z, ra_e, rb, &ax4, &ay4, &az4, &fbx, &fby,
                        &largest, NULL, &fbz);
        double sixth = step / 6.0;
        double x_new = x + sixth * (vx + 2.0 * (vx2 + vx3) + vx4);
        double y_new = y + sixth * (vy + 2.0 * (vy2 + vy3) + vy4);
        double z_new = z + sixth * (vz + 2.0 * (vz2 + vz3) + vz4);
        double vx_new = vx + sixth * (ax1 + 2.0 * (ax2 + ax3) + ax4);
        double vy_new = vy + sixth * (ay1 + 2.0 * (ay2 + ay3) + ay4);
        double vz_new = vz + sixth * (az1 + 2.0 * (az2 + az3) + az4);
        /* NaN fails every comparison, so this also catches non-finite values */
        if (!(fabs(x_new) < limit && fabs(y_new) < limit && fabs(z_new) < limit && fabs(vx_new) < INFINITY
              && fabs(vy_new) < INFINITY && fabs(vz_new) < INFINITY)) {
            int finite = isfinite(x_new) && isfinite(y_new) && isfinite(z_new) && isfinite(vx_new)
                         && isfinite(vy_new) && isfinite(vz_new);
            s[0] = x; s[1] = y; s[2] = vx; s[3] = vy; s[6] = z; s[7] = vz;
            double turned = omega * tau + 0.5 * alpha * tau * tau;
            s[4] = phi0 + turned;
            s[5] = psi0 + cage_ratio * turned;
            *done = k;
            return finite ? RB_BEYOND_LIMIT : RB_NOT_FINITE;
        }
        x = x_new; y = y_new; z = z_new; vx = vx_new; vy = vy_new; vz = vz_new;
    }
    double duration = (double)n_steps * h + (h_last > 0.0 ? h_last : 0.0);
    double turned = omega * duration + 0.5 * alpha * duration * duration;
    s[0] = x; s[1] = y; s[2] = vx; s[3] = vy; s[6] = z; s[7] = vz;
    s[4] = phi0 + turned;
    s[5] = psi0 + cage_ratio * turned;
    *done = n_total;
    return RB_OK;
}

void rb_record_3d(const double *s, double omega, double alpha, const RbBearing *b, double spring_stiffness,
                  double fix_x, double fix_y, double fix_z, double rot_a, double rot_b, double *loads, double *angles,
                  double *row) {
    double cpsi = cos(s[5]), spsi = sin(s[5]), cphi = cos(s[4]), sphi = sin(s[4]);
    double ra = rot_a + b->unbalance * omega * omega, rb = rot_b + -b->unbalance * alpha;
    double fx, fy, fz, mx, my, largest, ax, ay, az, fbx, fby, largest_again, fz_again;
    int loaded;
    rb_bearing_force_3d_inline(s[0], s[1], s[6], cpsi, spsi, b, &fx, &fy, &fz, &mx, &my, &loaded, &largest, NULL);
    acceleration_3d(s[0], s[1], s[6], s[2], s[3], s[7], cpsi, spsi, cphi, sphi, 1.0 / b->mass, b, spring_stiffness,
                    fix_x, fix_y, fix_z, ra, rb, &ax, &ay, &az, &fbx, &fby, &largest_again, NULL, &fz_again);
    rb_ball_loads_3d(s[0], s[1], s[6], cpsi, spsi, b, loads, angles);
    double low, high;
    rb_contact_angle_range(b->n_balls, loads, angles, &low, &high);
    for (int j = 0; j < 6; j++) row[j] = s[j];
    row[RB_R3_FX] = fx;
    row[RB_R3_FY] = fy;
    row[RB_R3_LOADED] = (double)loaded;
    row[RB_R3_LARGEST] = largest;
    row[RB_R3_AX] = ax;
    row[RB_R3_AY] = ay;
    row[RB_R3_Z] = s[6];
    row[RB_R3_VZ] = s[7];
    row[RB_R3_FZ] = fz;
    row[RB_R3_MX] = mx;
    row[RB_R3_MY] = my;
    row[RB_R3_ANGLE_MIN] = low;
    row[RB_R3_ANGLE_MAX] = high;
    row[RB_R3_AZ] = az;
}
