/* See kernel.h.  Written to evaluate exactly as the numba kernel does: the
 * same expressions in the same order (C's left-to-right + and * grouping is
 * Python's), IEEE double without contraction into fused multiply-adds
 * (compile with -ffp-contract=off), and the C library's sin, cos, sqrt,
 * tanh and atan2, which numba calls too. */
#include "kernel.h"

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

#if defined(__GNUC__)
#define ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define ALWAYS_INLINE static inline
#endif

/* inlined into each RK4 stage, where the compiler drops the counts it does not use */
ALWAYS_INLINE void bearing_force(double x, double y, double cpsi, double spsi, const RbBearing *b,
                                 double *fx, double *fy, int *n_loaded, double *max_load) {
    double u = x * cpsi + y * spsi;
    double v = y * cpsi - x * spsi;
    double fu = 0.0, fv = 0.0, largest = 0.0;
    int loaded = 0;
    for (int j = 0; j < b->n_balls; j++) {
        double deflection = u * b->ball_cos[j] + v * b->ball_sin[j] - b->clearance;
        if (deflection > 0.0) {
            double load = b->stiffness * deflection * sqrt(deflection);
            fu += load * b->ball_cos[j];
            fv += load * b->ball_sin[j];
            loaded += 1;
            if (load > largest) largest = load;
        }
    }
    *fx = fu * cpsi - fv * spsi;
    *fy = fu * spsi + fv * cpsi;
    *n_loaded = loaded;
    *max_load = largest;
}

void rb_bearing_force(double x, double y, double cpsi, double spsi, const RbBearing *b,
                      double *fx, double *fy, int *n_loaded, double *max_load) {
    bearing_force(x, y, cpsi, spsi, b, fx, fy, n_loaded, max_load);
}

void rb_ball_loads(double x, double y, double cpsi, double spsi, const RbBearing *b, double *loads) {
    double u = x * cpsi + y * spsi;
    double v = y * cpsi - x * spsi;
    for (int j = 0; j < b->n_balls; j++) {
        double deflection = u * b->ball_cos[j] + v * b->ball_sin[j] - b->clearance;
        loads[j] = deflection > 0.0 ? b->stiffness * deflection * sqrt(deflection) : 0.0;
    }
}

/* eqs. 11a/11b divided by m, with the bearing force (fbx, fby) they contain */
ALWAYS_INLINE void newton(double vx, double vy, double cphi, double sphi, double inv_mass, const RbBearing *b,
                          double fix_x, double fix_y, double rot_a, double rot_b, double fbx, double fby, double *ax,
                          double *ay) {
    double fx = fix_x + rot_a * cphi - rot_b * sphi - b->damping * vx - fbx;
    double fy = fix_y + rot_a * sphi + rot_b * cphi - b->damping * vy - fby;
    *ax = fx * inv_mass;
    *ay = fy * inv_mass;
}

/* the acceleration and the bearing force it contains */
ALWAYS_INLINE void acceleration(double x, double y, double vx, double vy, double cpsi, double spsi, double cphi,
                                double sphi, double inv_mass, const RbBearing *b, double fix_x, double fix_y,
                                double rot_a, double rot_b, double *ax, double *ay, double *fbx, double *fby,
                                double *largest) {
    int loaded;
    bearing_force(x, y, cpsi, spsi, b, fbx, fby, &loaded, largest);
    newton(vx, vy, cphi, sphi, inv_mass, b, fix_x, fix_y, rot_a, rot_b, *fbx, *fby, ax, ay);
}

/* -- surface faults (rotorbearing/bearing/contact.py fault_force, faults.py) ------------------ */
#define RB_HALF_PI (0.5 * RB_PI)

ALWAYS_INLINE void fault_force(double x, double y, double cpsi, double spsi, const RbBearing *b, double cd, double sd,
                               double co, double so, double ci, double si, double *fx, double *fy, int *n_loaded,
                               double *max_load, double *loads) {
    const RbFault *f = &b->fault;
    double u = x * cpsi + y * spsi;
    double v = y * cpsi - x * spsi;
    double kind = f->kind;
    int race_defect = kind == 1.0 || kind == 2.0;
    double depth = f->depth, ball_inner_depth = f->ball_inner_depth, half = f->half_width, cos_half = f->cos_half;
    double a_o = f->outer_amp, a_i = f->inner_amp;
    double fu = 0.0, fv = 0.0, largest = 0.0;
    int loaded = 0;
    for (int j = 0; j < b->n_balls; j++) {
        double deflection = u * b->ball_cos[j] + v * b->ball_sin[j] - b->clearance;
        if (a_o != 0.0) deflection += a_o * (f->outer_cos[j] * co - f->outer_sin[j] * so);
        if (a_i != 0.0) deflection += a_i * (f->inner_cos[j] * ci - f->inner_sin[j] * si);
        /* a defect only takes deflection away: a ball out of contact stays out */
        if (deflection > 0.0 && race_defect) {
            double c = b->ball_cos[j] * cd - b->ball_sin[j] * sd;
            if (c > cos_half) {
                double sn = b->ball_sin[j] * cd + b->ball_cos[j] * sd;
                deflection -= depth * cos(RB_HALF_PI * atan2(sn, c) / half);
            }
        } else if (deflection > 0.0 && kind == 3.0 && j == 0) {
            if (cd > cos_half) deflection -= depth * cos(RB_HALF_PI * atan2(sd, cd) / half);
            else if (-cd > cos_half) deflection -= ball_inner_depth * cos(RB_HALF_PI * atan2(-sd, -cd) / half);
        }
        double load = 0.0;
        if (deflection > 0.0) {
            load = b->stiffness * deflection * sqrt(deflection);
            fu += load * b->ball_cos[j];
            fv += load * b->ball_sin[j];
            loaded += 1;
            if (load > largest) largest = load;
        }
        if (loads) loads[j] = load;
    }
    *fx = fu * cpsi - fv * spsi;
    *fy = fu * spsi + fv * cpsi;
    *n_loaded = loaded;
    *max_load = largest;
}

void rb_fault_force(double x, double y, double cpsi, double spsi, const RbBearing *b, double cd, double sd, double co,
                    double so, double ci, double si, double *fx, double *fy, int *n_loaded, double *max_load,
                    double *loads) {
    fault_force(x, y, cpsi, spsi, b, cd, sd, co, so, ci, si, fx, fy, n_loaded, max_load, loads);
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

ALWAYS_INLINE void acceleration_faulty(double x, double y, double vx, double vy, double cpsi, double spsi, double cphi,
                                       double sphi, double inv_mass, const RbBearing *b, double fix_x, double fix_y,
                                       double rot_a, double rot_b, double cd, double sd, double co, double so,
                                       double ci, double si, double *ax, double *ay, double *fbx, double *fby,
                                       double *largest) {
    int loaded;
    fault_force(x, y, cpsi, spsi, b, cd, sd, co, so, ci, si, fbx, fby, &loaded, largest, NULL);
    newton(vx, vy, cphi, sphi, inv_mass, b, fix_x, fix_y, rot_a, rot_b, *fbx, *fby, ax, ay);
}

/* kernel._channel: cos, sin of off + m*a at step k's three stage times; at constant speed
 * from the last step's end (out[4], out[5] on entry) but every RB_CHANNEL_RESYNC steps */
ALWAYS_INLINE void channel(int on, double off, double m, int accelerating, double a0, double am, double ae, double ch,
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

/* faults.sagitta: how far a circle of radius rho lies beyond a chord of half-length h */
static double sagitta(double rho, double h) { return h * h / (rho + sqrt(rho * rho - h * h)); }

/* faults.effective_depths at one contact: depth, at most faults.drop_limit */
static double bridged_depth(double depth, double h, double r, double race_radius, int concave) {
    if (h >= r || h >= race_radius) return depth;
    double ball = sagitta(r, h), race = sagitta(race_radius, h);
    double limit = concave ? ball - race : ball + race;
    return limit < depth ? limit : depth;
}

void rb_set_up_fault(RbBearing *b, int location, double width, double depth, double angle, int outer_order,
                     double outer_amplitude, int inner_order, double inner_amplitude, double inner_race_radius,
                     double outer_race_radius, double ball_diameter) {
    RbFault *f = &b->fault;
    int defect = location != 0 && width > 0.0 && depth > 0.0;
    int outer = outer_order > 0 && outer_amplitude > 0.0;
    int inner = inner_order > 0 && inner_amplitude > 0.0;
    double *scalars[] = {&f->kind, &f->depth, &f->half_width, &f->cos_half, &f->angle, &f->spin, &f->outer_amp,
                         &f->outer_order, &f->inner_amp, &f->inner_order, &f->cos_angle, &f->sin_angle,
                         &f->ball_inner_depth};
    for (int i = 0; i < 13; i++) *scalars[i] = 0.0;
    f->on = defect || outer || inner;
    if (!f->on) return;
    if (defect) {
        double radius = location == 1 ? outer_race_radius : (location == 2 ? inner_race_radius : 0.5 * ball_diameter);
        double half = 0.5 * width / radius;
        /* faults.effective_depths: at most how far ball and race come together bridging the gap */
        double r = 0.5 * ball_diameter, h = radius * sin(0.5 * width / radius);
        double at_outer = location != 2 ? bridged_depth(depth, h, r, outer_race_radius, 1) : 0.0;
        double at_inner = location != 1 ? bridged_depth(depth, h, r, inner_race_radius, 0) : 0.0;
        f->kind = (double)location;
        f->depth = location == 2 ? at_inner : at_outer;
        f->ball_inner_depth = location == 3 ? at_inner : 0.0;
        f->half_width = half;
        f->cos_half = cos(half);
        f->angle = angle;
        f->cos_angle = cos(angle);
        f->sin_angle = sin(angle);
        /* faults.spin_ratio: cage_ratio * R_out / (D/2) */
        f->spin = rb_cage_ratio(inner_race_radius, outer_race_radius) * outer_race_radius / (0.5 * ball_diameter);
    }
    if (outer) { f->outer_amp = outer_amplitude; f->outer_order = (double)outer_order; }
    if (inner) { f->inner_amp = inner_amplitude; f->inner_order = (double)inner_order; }
    for (int j = 0; j < b->n_balls; j++) {
        double beta = 2.0 * RB_PI * (double)j / (double)b->n_balls;
        f->outer_cos[j] = outer ? cos((double)outer_order * beta) : 0.0;
        f->outer_sin[j] = outer ? sin((double)outer_order * beta) : 0.0;
        f->inner_cos[j] = inner ? cos((double)inner_order * beta) : 0.0;
        f->inner_sin[j] = inner ? sin((double)inner_order * beta) : 0.0;
    }
}

void rb_state_outputs(const double *s, double omega, double alpha, const RbBearing *b, double fix_x, double fix_y,
                      double rot_a, double rot_b, double *fx, double *fy, int *n_loaded, double *max_load,
                      double *ax, double *ay) {
    double cpsi = cos(s[5]), spsi = sin(s[5]), cphi = cos(s[4]), sphi = sin(s[4]);
    double ra = rot_a + b->unbalance * omega * omega, rb = rot_b + -b->unbalance * alpha;
    double inv_mass = 1.0 / b->mass;
    if (!b->fault.on) {
        bearing_force(s[0], s[1], cpsi, spsi, b, fx, fy, n_loaded, max_load);
    } else {
        double cd, sd, co, so, ci, si;
        rb_fault_angles(s[4], s[5], b, &cd, &sd, &co, &so, &ci, &si);
        fault_force(s[0], s[1], cpsi, spsi, b, cd, sd, co, so, ci, si, fx, fy, n_loaded, max_load, NULL);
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
    fault_force(s[0], s[1], cpsi, spsi, b, cd, sd, co, so, ci, si, &fx, &fy, &loaded, &largest, loads);
}

void rb_reset_stats(double *stats) {
    for (int i = 0; i < RB_STATS_SIZE; i++) stats[i] = 0.0;
    stats[RB_ST_X_MIN] = stats[RB_ST_Y_MIN] = INFINITY;
    stats[RB_ST_X_MAX] = stats[RB_ST_Y_MAX] = -INFINITY;
}

/* kernel._accumulate: one sample (weight w, its solver step) into the interval statistics */
ALWAYS_INLINE void accumulate(double *stats, double w, double dx, double dy, double ax, double ay, double fbx,
                              double fby, double max_load, double speed) {
    stats[RB_ST_WEIGHT] += w;
    stats[RB_ST_X] += w * dx;
    stats[RB_ST_Y] += w * dy;
    stats[RB_ST_XX] += w * dx * dx;
    stats[RB_ST_YY] += w * dy * dy;
    stats[RB_ST_AX] += w * ax;
    stats[RB_ST_AY] += w * ay;
    stats[RB_ST_AXX] += w * ax * ax;
    stats[RB_ST_AYY] += w * ay * ay;
    if (dx < stats[RB_ST_X_MIN]) stats[RB_ST_X_MIN] = dx;
    if (dx > stats[RB_ST_X_MAX]) stats[RB_ST_X_MAX] = dx;
    if (dy < stats[RB_ST_Y_MIN]) stats[RB_ST_Y_MIN] = dy;
    if (dy > stats[RB_ST_Y_MAX]) stats[RB_ST_Y_MAX] = dy;
    if (max_load > stats[RB_ST_LOAD_PEAK]) stats[RB_ST_LOAD_PEAK] = max_load;
    double fr2 = fbx * fbx + fby * fby;
    double fr = sqrt(fr2);
    double fr15 = fr * sqrt(fr);
    double revs = w * fabs(speed);
    stats[RB_ST_FR15] += w * fr15;
    stats[RB_ST_FR15_SPEED] += revs * fr15;
    stats[RB_ST_FR3_SPEED] += revs * fr2 * fr;
    stats[RB_ST_SPEED] += revs;
    stats[RB_ST_FR] += w * fr;
}

void rb_accumulate(double *stats, double w, double dx, double dy, double ax, double ay, double fbx, double fby,
                   double max_load, double speed) {
    accumulate(stats, w, dx, dy, ax, ay, fbx, fby, max_load, speed);
}

int rb_advance(double *s, int64_t n_steps, double h, double h_last, double omega, double alpha,
               const RbBearing *b, double fix_x, double fix_y, double rot_a, double rot_b, double *stats,
               int64_t *done) {
    double x = s[0], y = s[1], vx = s[2], vy = s[3], phi0 = s[4], psi0 = s[5];
    const double x_ref = x, y_ref = y;
    const double cage_ratio = b->cage_ratio, unbalance = b->unbalance, limit = b->limit;
    double inv_mass = 1.0 / b->mass;
    int64_t n_total = n_steps + (h_last > 0.0 ? 1 : 0);
    int accelerating = alpha != 0.0;
    /* unbalance_force(unbalance, omega, alpha) = (U*omega*omega, -U*alpha) */
    double ra = rot_a + unbalance * omega * omega;
    double rb = rot_b + -unbalance * alpha;
    int rotor_force = ra != 0.0 || rb != 0.0 || (accelerating && unbalance != 0.0);
    double step = h;
    /* the rotations are computed only where they are used: a short doStep pays for each */
    double c_half_psi = cos(0.5 * step * omega * cage_ratio), s_half_psi = sin(0.5 * step * omega * cage_ratio);
    double c_half_phi = 1.0, s_half_phi = 0.0;
    if (rotor_force) { c_half_phi = cos(0.5 * step * omega); s_half_phi = sin(0.5 * step * omega); }
    double cphi = 1.0, cphi_m = 1.0, cphi_e = 1.0, sphi = 0.0, sphi_m = 0.0, sphi_e = 0.0;
    double cpsi, spsi, cpsi_m, spsi_m, cpsi_e, spsi_e;
    double ra_m = ra, ra_e = ra;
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
        if (accelerating) {
            double a0 = omega * tau + 0.5 * alpha * tau * tau;
            double am = omega * (tau + hh) + 0.5 * alpha * (tau + hh) * (tau + hh);
            double ae = omega * (tau + step) + 0.5 * alpha * (tau + step) * (tau + step);
            cpsi = cos(psi0 + cage_ratio * a0); spsi = sin(psi0 + cage_ratio * a0);
            cpsi_m = cos(psi0 + cage_ratio * am); spsi_m = sin(psi0 + cage_ratio * am);
            cpsi_e = cos(psi0 + cage_ratio * ae); spsi_e = sin(psi0 + cage_ratio * ae);
            if (rotor_force) {
                cphi = cos(phi0 + a0); sphi = sin(phi0 + a0);
                cphi_m = cos(phi0 + am); sphi_m = sin(phi0 + am);
                cphi_e = cos(phi0 + ae); sphi_e = sin(phi0 + ae);
                double w0 = omega + alpha * tau, wm = omega + alpha * (tau + hh), we = omega + alpha * (tau + step);
                ra = rot_a + unbalance * w0 * w0;
                ra_m = rot_a + unbalance * wm * wm;
                ra_e = rot_a + unbalance * we * we;
            }
        } else {
            double psi = psi0 + omega * cage_ratio * tau;
            cpsi = cos(psi); spsi = sin(psi);
            cpsi_m = cpsi * c_half_psi - spsi * s_half_psi;
            spsi_m = spsi * c_half_psi + cpsi * s_half_psi;
            cpsi_e = cpsi_m * c_half_psi - spsi_m * s_half_psi;
            spsi_e = spsi_m * c_half_psi + cpsi_m * s_half_psi;
            if (rotor_force) {
                double phi = phi0 + omega * tau;
                cphi = cos(phi); sphi = sin(phi);
                cphi_m = cphi * c_half_phi - sphi * s_half_phi;
                sphi_m = sphi * c_half_phi + cphi * s_half_phi;
                cphi_e = cphi_m * c_half_phi - sphi_m * s_half_phi;
                sphi_e = sphi_m * c_half_phi + cphi_m * s_half_phi;
            }
        }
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
            acceleration_faulty(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, b, fix_x, fix_y, ra, rb, d[0], d[1],
                                o[0], o[1], w[0], w[1], &ax1, &ay1, &fbx, &fby, &largest);
            if (stats) accumulate(stats, step, x - x_ref, y - y_ref, ax1, ay1, fbx, fby, largest, omega + alpha * tau);
            vx2 = vx + hh * ax1; vy2 = vy + hh * ay1;
            acceleration_faulty(x + hh * vx, y + hh * vy, vx2, vy2, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, b, fix_x,
                                fix_y, ra_m, rb, d[2], d[3], o[2], o[3], w[2], w[3], &ax2, &ay2, &fbx, &fby, &largest);
            vx3 = vx + hh * ax2; vy3 = vy + hh * ay2;
            acceleration_faulty(x + hh * vx2, y + hh * vy2, vx3, vy3, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, b,
                                fix_x, fix_y, ra_m, rb, d[2], d[3], o[2], o[3], w[2], w[3], &ax3, &ay3, &fbx, &fby,
                                &largest);
            vx4 = vx + step * ax3; vy4 = vy + step * ay3;
            acceleration_faulty(x + step * vx3, y + step * vy3, vx4, vy4, cpsi_e, spsi_e, cphi_e, sphi_e, inv_mass, b,
                                fix_x, fix_y, ra_e, rb, d[4], d[5], o[4], o[5], w[4], w[5], &ax4, &ay4, &fbx, &fby,
                                &largest);
        } else {
            acceleration(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, b, fix_x, fix_y, ra, rb, &ax1, &ay1, &fbx,
                         &fby, &largest);
            if (stats) accumulate(stats, step, x - x_ref, y - y_ref, ax1, ay1, fbx, fby, largest, omega + alpha * tau);
            vx2 = vx + hh * ax1; vy2 = vy + hh * ay1;
            acceleration(x + hh * vx, y + hh * vy, vx2, vy2, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, b, fix_x,
                         fix_y, ra_m, rb, &ax2, &ay2, &fbx, &fby, &largest);
            vx3 = vx + hh * ax2; vy3 = vy + hh * ay2;
            acceleration(x + hh * vx2, y + hh * vy2, vx3, vy3, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, b, fix_x,
                         fix_y, ra_m, rb, &ax3, &ay3, &fbx, &fby, &largest);
            vx4 = vx + step * ax3; vy4 = vy + step * ay3;
            acceleration(x + step * vx3, y + step * vy3, vx4, vy4, cpsi_e, spsi_e, cphi_e, sphi_e, inv_mass, b,
                         fix_x, fix_y, ra_e, rb, &ax4, &ay4, &fbx, &fby, &largest);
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

double rb_cage_ratio(double inner_race_radius, double outer_race_radius) {
    return inner_race_radius / (inner_race_radius + outer_race_radius);
}

double rb_varying_compliance_frequency(double omega, int n_balls, double inner, double outer) {
    return fabs((double)n_balls * omega * rb_cage_ratio(inner, outer)) / (2.0 * RB_PI);
}
