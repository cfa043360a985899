/* See one_bearing_kernel.h.  Written to evaluate exactly as the numba kernel does: the
 * same expressions in the same order (C's left-to-right + and * grouping is
 * Python's), IEEE double without contraction into fused multiply-adds
 * (compile with -ffp-contract=off), and the C library's sin, cos, sqrt,
 * tanh and atan2, which numba calls too. */
#include "one_bearing_kernel.h"

#include <math.h>
#include <stddef.h>

/* eqs. 11a/11b divided by m, with the bearing force (fbx, fby) they contain */
RB_ALWAYS_INLINE void newton(double vx, double vy, double cphi, double sphi, double inv_mass, const RbBearing *b,
                             double fix_x, double fix_y, double rot_a, double rot_b, double fbx, double fby, double *ax,
                             double *ay) {
    double fx = fix_x + rot_a * cphi - rot_b * sphi - b->damping * vx - fbx;
    double fy = fix_y + rot_a * sphi + rot_b * cphi - b->damping * vy - fby;
    *ax = fx * inv_mass;
    *ay = fy * inv_mass;
}

/* the acceleration and the bearing force it contains */
RB_ALWAYS_INLINE void acceleration(double x, double y, double vx, double vy, double cpsi, double spsi, double cphi,
                                   double sphi, double inv_mass, const RbBearing *b, double fix_x, double fix_y,
                                   double rot_a, double rot_b, double *ax, double *ay, double *fbx, double *fby,
                                   double *largest, double *life) {
    int loaded;
    rb_bearing_force_inline(x, y, cpsi, spsi, b, fbx, fby, &loaded, largest, life);
    newton(vx, vy, cphi, sphi, inv_mass, b, fix_x, fix_y, rot_a, rot_b, *fbx, *fby, ax, ay);
}

RB_ALWAYS_INLINE void acceleration_faulty(double x, double y, double vx, double vy, double cpsi, double spsi, double cphi,
                                          double sphi, double inv_mass, const RbBearing *b, double fix_x, double fix_y,
                                          double rot_a, double rot_b, double cd, double sd, double co, double so,
                                          double ci, double si, double *ax, double *ay, double *fbx, double *fby,
                                          double *largest, double *life) {
    int loaded;
    rb_fault_force_inline(x, y, cpsi, spsi, b, cd, sd, co, so, ci, si, fbx, fby, &loaded, largest, NULL, life);
    newton(vx, vy, cphi, sphi, inv_mass, b, fix_x, fix_y, rot_a, rot_b, *fbx, *fby, ax, ay);
}

/* kernel._channel: cos, sin of off + m*a at step k's three stage times; at constant speed
 * from the last step's end (out[4], out[5] on entry) but every RB_CHANNEL_RESYNC steps */
RB_ALWAYS_INLINE void channel(int on, double off, double m, int accelerating, double a0, double am, double ae, double ch,
                              double sh, int64_t k, double *out) {
    if (!on) {
        out[0] = 1.0; out[1] = 0.0; out[2] = 1.0; out[3] = 0.0; out[4] = 1.0; out[5] = 0.0;
        return;
    }
    if (accelerating) {
        out[0] = cos(off + m * a0); out[1] = sin(off + m * a0);
        out[2] = cos(off + m * am); out[3] = sin(off + m * am);
        out[4] = cos(off + m * ae); out[5] = sin(off + m * ae);
        return;
    }
    double c, s;
    if (k % RB_CHANNEL_RESYNC == 0) { c = cos(off + m * a0); s = sin(off + m * a0); }
    else { c = out[4]; s = out[5]; }
    out[0] = c; out[1] = s;
    double c_m = c * ch - s * sh;
    double s_m = s * ch + c * sh;
    out[2] = c_m; out[3] = s_m;
    out[4] = c_m * ch - s_m * sh;
    out[5] = s_m * ch + c_m * sh;
}

void rb_state_outputs(const double *s, double omega, double alpha, const RbBearing *b, double fix_x, double fix_y,
                      double rot_a, double rot_b, double *fx, double *fy, int *n_loaded, double *max_load,
                      double *ax, double *ay) {
    double cpsi = cos(s[5]), spsi = sin(s[5]), cphi = cos(s[4]), sphi = sin(s[4]);
    double ra = rot_a + b->unbalance * omega * omega, rb = rot_b + -b->unbalance * alpha;
    double inv_mass = 1.0 / b->mass;
    if (!b->fault.on) {
        rb_bearing_force_inline(s[0], s[1], cpsi, spsi, b, fx, fy, n_loaded, max_load, NULL);
    } else {
        double cd, sd, co, so, ci, si;
        rb_fault_angles(s[4], s[5], b, &cd, &sd, &co, &so, &ci, &si);
        rb_fault_force_inline(s[0], s[1], cpsi, spsi, b, cd, sd, co, so, ci, si, fx, fy, n_loaded, max_load, NULL, NULL);
    }
    /* the force once: the acceleration's is the same evaluation */
    newton(s[2], s[3], cphi, sphi, inv_mass, b, fix_x, fix_y, ra, rb, *fx, *fy, ax, ay);
}

void rb_state_ball_loads(const double *s, const RbBearing *b, double *loads) {
    double cpsi = cos(s[5]), spsi = sin(s[5]);
    if (!b->fault.on) {
        rb_ball_loads(s[0], s[1], cpsi, spsi, b, loads);
        return;
    }
    double cd, sd, co, so, ci, si, fx, fy, largest;
    int loaded;
    rb_fault_angles(s[4], s[5], b, &cd, &sd, &co, &so, &ci, &si);
    rb_fault_force_inline(s[0], s[1], cpsi, spsi, b, cd, sd, co, so, ci, si, &fx, &fy, &loaded, &largest, loads, NULL);
}

int rb_advance(double *s, int64_t n_steps, double h, double h_last, double omega, double alpha,
               const RbBearing *b, double fix_x, double fix_y, double rot_a, double rot_b, double *stats,
               int64_t *done) {
    double x = s[0], y = s[1], vx = s[2], vy = s[3], phi0 = s[4], psi0 = s[5];
    const double x_ref = x, y_ref = y;
    const double cage_ratio = b->cage_ratio, unbalance = b->unbalance, limit = b->limit;
    double inv_mass = 1.0 / b->mass;
    /* K^(1/3): the life's sums (contact.bearing_force_life) */
    double stiffness_cbrt = stats ? pow(b->stiffness, 1.0 / 3.0) : 0.0, life[2] = {0.0, 0.0};
    int64_t n_total = n_steps + (h_last > 0.0 ? 1 : 0);
    int accelerating = alpha != 0.0;
    /* unbalance_force(unbalance, omega, alpha) = (U*omega*omega, -U*alpha) */
    double ra0 = rot_a + unbalance * omega * omega;
    double rb = rot_b + -unbalance * alpha;
    int rotor_force = ra0 != 0.0 || rb != 0.0 || (accelerating && unbalance != 0.0);
    double step = h;
    /* the rotations are computed only where they are used: a short doStep pays for each */
    double c_half_psi = cos(0.5 * step * omega * cage_ratio), s_half_psi = sin(0.5 * step * omega * cage_ratio);
    double c_half_phi = 1.0, s_half_phi = 0.0;
    if (rotor_force) { c_half_phi = cos(0.5 * step * omega); s_half_phi = sin(0.5 * step * omega); }
    /* the faults' angle channels: off + m*turned (defect, outer and inner waviness) */
    const RbFault *f = &b->fault;
    int faulty = f->on, d_on = 0, o_on = 0, i_on = 0, outer_defect = 0;
    double off_d = 0.0, m_d = 0.0, off_o = 0.0, m_o = 0.0, off_i = 0.0, m_i = 0.0;
    if (faulty) {
        d_on = f->kind == 2.0 || f->kind == 3.0;     /* the outer race's defect angle comes from the cage's */
        outer_defect = f->kind == 1.0;
        if (f->kind == 3.0) { off_d = f->angle + f->spin * phi0; m_d = f->spin; }
        else if (f->kind == 2.0) { off_d = psi0 - phi0 - f->angle; m_d = cage_ratio - 1.0; }
        else { off_d = psi0 - f->angle; m_d = cage_ratio; }
        o_on = f->outer_amp != 0.0;
        off_o = f->outer_order * psi0; m_o = f->outer_order * cage_ratio;
        i_on = f->inner_amp != 0.0;
        off_i = f->inner_order * (psi0 - phi0); m_i = f->inner_order * (cage_ratio - 1.0);
    }
    double ch_d = 1.0, sh_d = 0.0, ch_o = 1.0, sh_o = 0.0, ch_i = 1.0, sh_i = 0.0;
    if (faulty) {
        ch_d = cos(0.5 * step * omega * m_d); sh_d = sin(0.5 * step * omega * m_d);
        ch_o = cos(0.5 * step * omega * m_o); sh_o = sin(0.5 * step * omega * m_o);
        ch_i = cos(0.5 * step * omega * m_i); sh_i = sin(0.5 * step * omega * m_i);
    }
    double d[6] = {0.0}, o[6] = {0.0}, w[6] = {0.0};    /* the channels; [4], [5] the last step's end */
    for (int64_t k = 0; k < n_total; k++) {
        if (k == n_steps) {
            step = h_last;
            c_half_psi = cos(0.5 * step * omega * cage_ratio);
            s_half_psi = sin(0.5 * step * omega * cage_ratio);
            if (rotor_force) { c_half_phi = cos(0.5 * step * omega); s_half_phi = sin(0.5 * step * omega); }
            if (faulty) {
                ch_d = cos(0.5 * step * omega * m_d); sh_d = sin(0.5 * step * omega * m_d);
                ch_o = cos(0.5 * step * omega * m_o); sh_o = sin(0.5 * step * omega * m_o);
                ch_i = cos(0.5 * step * omega * m_i); sh_i = sin(0.5 * step * omega * m_i);
            }
        }
        double hh = 0.5 * step;
        double tau = (double)k * h;
        RbStageAngles g;
        rb_stage_angles(tau, hh, step, omega, alpha, phi0, psi0, cage_ratio, accelerating, rotor_force, unbalance, rot_a,
                        ra0, c_half_psi, s_half_psi, c_half_phi, s_half_phi, &g);
        double cpsi = g.cpsi, spsi = g.spsi, cpsi_m = g.cpsi_m, spsi_m = g.spsi_m, cpsi_e = g.cpsi_e, spsi_e = g.spsi_e;
        double cphi = g.cphi, sphi = g.sphi, cphi_m = g.cphi_m, sphi_m = g.sphi_m, cphi_e = g.cphi_e, sphi_e = g.sphi_e;
        double ra = g.ra, ra_m = g.ra_m, ra_e = g.ra_e;
        double ax1, ay1, ax2, ay2, ax3, ay3, ax4, ay4, fbx, fby, largest;
        double vx2, vy2, vx3, vy3, vx4, vy4;
        if (faulty) {
            double a0, am, ae;
            if (accelerating) {
                a0 = omega * tau + 0.5 * alpha * tau * tau;
                am = omega * (tau + hh) + 0.5 * alpha * (tau + hh) * (tau + hh);
                ae = omega * (tau + step) + 0.5 * alpha * (tau + step) * (tau + step);
            } else {
                a0 = am = ae = omega * tau;
            }
            channel(d_on, off_d, m_d, accelerating, a0, am, ae, ch_d, sh_d, k, d);
            if (outer_defect) {
                double ca = f->cos_angle, sa = f->sin_angle;
                d[0] = cpsi * ca + spsi * sa; d[1] = spsi * ca - cpsi * sa;
                d[2] = cpsi_m * ca + spsi_m * sa; d[3] = spsi_m * ca - cpsi_m * sa;
                d[4] = cpsi_e * ca + spsi_e * sa; d[5] = spsi_e * ca - cpsi_e * sa;
            }
            channel(o_on, off_o, m_o, accelerating, a0, am, ae, ch_o, sh_o, k, o);
            channel(i_on, off_i, m_i, accelerating, a0, am, ae, ch_i, sh_i, k, w);
            /* two inlined forms, with and without the life's sums: no test in the contact's loop */
            if (stats) {
                acceleration_faulty(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, b, fix_x, fix_y, ra, rb, d[0],
                                    d[1], o[0], o[1], w[0], w[1], &ax1, &ay1, &fbx, &fby, &largest, life);
                rb_accumulate_inline(stats, step, x - x_ref, y - y_ref, ax1, ay1, fbx, fby, largest,
                                     omega + alpha * tau, life[0], life[1] * stiffness_cbrt, 0.0, 0.0);
            } else {
                acceleration_faulty(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, b, fix_x, fix_y, ra, rb, d[0],
                                    d[1], o[0], o[1], w[0], w[1], &ax1, &ay1, &fbx, &fby, &largest, NULL);
            }
            vx2 = vx + hh * ax1; vy2 = vy + hh * ay1;
            acceleration_faulty(x + hh * vx, y + hh * vy, vx2, vy2, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, b, fix_x,
                                fix_y, ra_m, rb, d[2], d[3], o[2], o[3], w[2], w[3], &ax2, &ay2, &fbx, &fby, &largest, NULL);
            vx3 = vx + hh * ax2; vy3 = vy + hh * ay2;
            acceleration_faulty(x + hh * vx2, y + hh * vy2, vx3, vy3, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, b,
                                fix_x, fix_y, ra_m, rb, d[2], d[3], o[2], o[3], w[2], w[3], &ax3, &ay3, &fbx, &fby,
                                &largest, NULL);
            vx4 = vx + step * ax3; vy4 = vy + step * ay3;
            acceleration_faulty(x + step * vx3, y + step * vy3, vx4, vy4, cpsi_e, spsi_e, cphi_e, sphi_e, inv_mass, b,
                                fix_x, fix_y, ra_e, rb, d[4], d[5], o[4], o[5], w[4], w[5], &ax4, &ay4, &fbx, &fby,
                                &largest, NULL);
        } else {
            if (stats) {
                acceleration(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, b, fix_x, fix_y, ra, rb, &ax1, &ay1,
                             &fbx, &fby, &largest, life);
                rb_accumulate_inline(stats, step, x - x_ref, y - y_ref, ax1, ay1, fbx, fby, largest,
                                     omega + alpha * tau, life[0], life[1] * stiffness_cbrt, 0.0, 0.0);
            } else {
                acceleration(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, b, fix_x, fix_y, ra, rb, &ax1, &ay1,
                             &fbx, &fby, &largest, NULL);
            }
            vx2 = vx + hh * ax1; vy2 = vy + hh * ay1;
            acceleration(x + hh * vx, y + hh * vy, vx2, vy2, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, b, fix_x,
                         fix_y, ra_m, rb, &ax2, &ay2, &fbx, &fby, &largest, NULL);
            vx3 = vx + hh * ax2; vy3 = vy + hh * ay2;
            acceleration(x + hh * vx2, y + hh * vy2, vx3, vy3, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, b, fix_x,
                         fix_y, ra_m, rb, &ax3, &ay3, &fbx, &fby, &largest, NULL);
            vx4 = vx + step * ax3; vy4 = vy + step * ay3;
            acceleration(x + step * vx3, y + step * vy3, vx4, vy4, cpsi_e, spsi_e, cphi_e, sphi_e, inv_mass, b,
                         fix_x, fix_y, ra_e, rb, &ax4, &ay4, &fbx, &fby, &largest, NULL);
        }
        double sixth = step / 6.0;
        double x_new = x + sixth * (vx + 2.0 * (vx2 + vx3) + vx4);
        double y_new = y + sixth * (vy + 2.0 * (vy2 + vy3) + vy4);
        double vx_new = vx + sixth * (ax1 + 2.0 * (ax2 + ax3) + ax4);
        double vy_new = vy + sixth * (ay1 + 2.0 * (ay2 + ay3) + ay4);
        /* NaN fails every comparison, so this also catches non-finite values */
        if (!(fabs(x_new) < limit && fabs(y_new) < limit && fabs(vx_new) < INFINITY && fabs(vy_new) < INFINITY)) {
            int finite = isfinite(x_new) && isfinite(y_new) && isfinite(vx_new) && isfinite(vy_new);
            s[0] = x; s[1] = y; s[2] = vx; s[3] = vy;
            double turned = omega * tau + 0.5 * alpha * tau * tau;
            s[4] = phi0 + turned;
            s[5] = psi0 + cage_ratio * turned;
            *done = k;
            return finite ? RB_BEYOND_LIMIT : RB_NOT_FINITE;
        }
        x = x_new; y = y_new; vx = vx_new; vy = vy_new;
    }
    double duration = (double)n_steps * h + (h_last > 0.0 ? h_last : 0.0);
    double turned = omega * duration + 0.5 * alpha * duration * duration;
    s[0] = x; s[1] = y; s[2] = vx; s[3] = vy;
    s[4] = phi0 + turned;
    s[5] = psi0 + cage_ratio * turned;
    *done = n_total;
    return RB_OK;
}
