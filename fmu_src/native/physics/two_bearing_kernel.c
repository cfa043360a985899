/* See two_bearing_kernel.h.  Written to evaluate exactly as the numba kernel does (see one_bearing_kernel.c): the same
 * expressions in the same order, IEEE double without fused multiply-adds (-ffp-contract=off), the C
 * library's sin, cos and sqrt. */
#include "two_bearing_kernel.h"

#include <math.h>
#include <stddef.h>

#if defined(__GNUC__)
#define ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define ALWAYS_INLINE static inline
#endif

/* the rotor's state at one RK4 stage: x, y, vx, vy, tilt_x, tilt_y, tilt_rate_x, tilt_rate_y */
typedef struct {
    double x, y, vx, vy, tx, ty, wx, wy;
} Stage;

/* what _accelerations returns: the rates of the velocities, and each bearing's force and largest ball load; with
 * the life's sums, each bearing's (rb_bearing_force_life) in life_a, life_b */
typedef struct {
    double ax, ay, bx, by, fax, fay, la, fbx, fby, lb;
    double life_a[2], life_b[2];
} Rates;

/* two_bearing._bearing: bearing i at the rotor's state q, its cage at (c, sn) and angle psi, the rotor at phi:
 * the force on the rotor (gx, gy: restoring force and damping at the station), the restoring force (fx, fy),
 * loaded balls and largest ball load; the life's sums into life unless it is NULL */
ALWAYS_INLINE void station(const TbRotor *r, int i, const Stage *q, double c, double sn, double phi, double psi,
                           double *gx, double *gy, double *fx, double *fy, int *n_loaded, double *max_load,
                           double *life) {
    const RbBearing *b = &r->bearing[i];
    double z = r->position[i];
    double xs = q->x + z * q->ty;
    double ys = q->y - z * q->tx;
    if (b->fault.on) {
        double cd, sd, co, so, ci, si;
        rb_fault_angles(phi, psi, b, &cd, &sd, &co, &so, &ci, &si);
        rb_fault_force(xs, ys, c, sn, b, cd, sd, co, so, ci, si, fx, fy, n_loaded, max_load, NULL, life);
    } else {
        rb_bearing_force_life(xs, ys, c, sn, b, fx, fy, n_loaded, max_load, life);
    }
    double damping = b->damping;
    *gx = -(*fx + damping * (q->vx + z * q->wy));
    *gy = -(*fy + damping * (q->vy - z * q->wx));
}

/* two_bearing._accelerations at state q: the rotor at (cphi, sphi) and angle phi, the cages at (cpa, spa),
 * (cpb, spb) and angles psi_a, psi_b, the unbalances' reactions at speed and alpha */
ALWAYS_INLINE void accelerations(const Stage *q, double cphi, double sphi, double cpa, double spa, double cpb,
                                 double spb, double phi, double psi_a, double psi_b, double speed, double alpha,
                                 const TbRotor *r, const double *loads, int life, Rates *out) {
    double fix_x = loads[TB_FIX_X], fix_y = loads[TB_FIX_Y];
    /* _rotor_loads: kernel.unbalance_force of each unbalance, the couple's turned by its phase */
    double ua = r->static_unbalance * speed * speed, ub = -r->static_unbalance * alpha;
    double ca = r->couple_unbalance * speed * speed, cb = -r->couple_unbalance * alpha;
    double cc = r->couple_cos, sc = r->couple_sin;
    double fa = loads[TB_ROT_A] + ua, fb = loads[TB_ROT_B] + ub;
    double ma = loads[TB_MOM_A] + (ca * cc - cb * sc), mb = loads[TB_MOM_B] + (ca * sc + cb * cc);
    double frx = fa * cphi - fb * sphi;
    double fry = fa * sphi + fb * cphi;
    double mrx = ma * cphi - mb * sphi;
    double mry = ma * sphi + mb * cphi;
    double gax, gay, gbx, gby;
    int loaded;
    station(r, 0, q, cpa, spa, phi, psi_a, &gax, &gay, &out->fax, &out->fay, &loaded, &out->la,
            life ? out->life_a : NULL);
    station(r, 1, q, cpb, spb, phi, psi_b, &gbx, &gby, &out->fbx, &out->fby, &loaded, &out->lb,
            life ? out->life_b : NULL);
    double zl = r->load_position, zu = r->unbalance_position, za = r->position[0], zb = r->position[1];
    double fx = fix_x + frx + gax + gbx;
    double fy = fix_y + fry + gay + gby;
    double my = zl * fix_x + zu * frx + za * gax + zb * gbx + mrx;
    double mx = -(zl * fix_y + zu * fry + za * gay + zb * gby + mry);
    double inv_mass = 1.0 / r->mass;
    double inv_it = 1.0 / r->transverse_inertia;
    double gyro = r->polar_inertia * speed;
    out->ax = fx * inv_mass;
    out->ay = fy * inv_mass;
    out->bx = (mx - gyro * q->wy) * inv_it;
    out->by = (my + gyro * q->wx) * inv_it;
}

/* two_bearing._turn: cos and sin of an angle turned by the rotation (ch, sh) */
ALWAYS_INLINE void turn(double c, double s, double ch, double sh, double *c_out, double *s_out) {
    *c_out = c * ch - s * sh;
    *s_out = s * ch + c * sh;
}

/* two_bearing._half_turns: the half-step rotations at constant speed of the rotor (by angle a) and the cages */
static void half_turns(double a, double ratio_a, double ratio_b, double *t) {
    t[0] = cos(a); t[1] = sin(a);
    t[2] = cos(ratio_a * a); t[3] = sin(ratio_a * a);
    t[4] = cos(ratio_b * a); t[5] = sin(ratio_b * a);
}

/* two_bearing._store */
static void store(double *s, const Stage *q, double phi0, double psi_a0, double psi_b0, double ratio_a, double ratio_b,
                  double turned) {
    s[0] = q->x; s[1] = q->y; s[2] = q->vx; s[3] = q->vy; s[4] = q->tx; s[5] = q->ty; s[6] = q->wx; s[7] = q->wy;
    s[8] = phi0 + turned;
    s[9] = psi_a0 + ratio_a * turned;
    s[10] = psi_b0 + ratio_b * turned;
}

/* q0 + k * (the rates of state q and its velocities' rates) */
ALWAYS_INLINE void stage_from(const Stage *q0, double k, const Stage *q, const Rates *d, Stage *out) {
    out->x = q0->x + k * q->vx;
    out->y = q0->y + k * q->vy;
    out->tx = q0->tx + k * q->wx;
    out->ty = q0->ty + k * q->wy;
    out->vx = q0->vx + k * d->ax;
    out->vy = q0->vy + k * d->ay;
    out->wx = q0->wx + k * d->bx;
    out->wy = q0->wy + k * d->by;
}

int tb_advance(double *s, int64_t n_steps, double h, double h_last, double omega, double alpha, const TbRotor *r,
               const double *loads, double *stats_a, double *stats_b, int64_t *done) {
    Stage q = {s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]};
    double phi0 = s[8], psi_a0 = s[9], psi_b0 = s[10];
    double za = r->position[0], zb = r->position[1];
    double ratio_a = r->bearing[0].cage_ratio, ratio_b = r->bearing[1].cage_ratio;
    double limit = r->limit;
    int collect = stats_a != NULL;
    /* K^(1/3) of each bearing: the life's sums */
    double cbrt_a = collect ? pow(r->bearing[0].stiffness, 1.0 / 3.0) : 0.0;
    double cbrt_b = collect ? pow(r->bearing[1].stiffness, 1.0 / 3.0) : 0.0;
    double xa_ref = q.x + za * q.ty, ya_ref = q.y - za * q.tx;
    double xb_ref = q.x + zb * q.ty, yb_ref = q.y - zb * q.tx;
    int64_t n_total = n_steps + (h_last > 0.0 ? 1 : 0);
    int accelerating = alpha != 0.0;
    /* without a load turning with the rotor its angle's cos and sin multiply zeros: not computed */
    int turning = loads[TB_ROT_A] != 0.0 || loads[TB_ROT_B] != 0.0 || loads[TB_MOM_A] != 0.0 || loads[TB_MOM_B] != 0.0
                  || r->static_unbalance != 0.0 || r->couple_unbalance != 0.0;
    double cphi = 1.0, cphi_m = 1.0, cphi_e = 1.0, sphi = 0.0, sphi_m = 0.0, sphi_e = 0.0;
    double step = h;
    double t[6];         /* ch, sh, cha, sha, chb, shb */
    half_turns(0.5 * h * omega, ratio_a, ratio_b, t);
    for (int64_t k = 0; k < n_total; k++) {
        if (k == n_steps) {
            step = h_last;
            half_turns(0.5 * h_last * omega, ratio_a, ratio_b, t);
        }
        double hh = 0.5 * step;
        double tau = (double)k * h;
        double a0 = omega * tau + 0.5 * alpha * tau * tau;
        double am = omega * (tau + hh) + 0.5 * alpha * (tau + hh) * (tau + hh);
        double ae = omega * (tau + step) + 0.5 * alpha * (tau + step) * (tau + step);
        if (turning) { cphi = cos(phi0 + a0); sphi = sin(phi0 + a0); }
        double cpa = cos(psi_a0 + ratio_a * a0), spa = sin(psi_a0 + ratio_a * a0);
        double cpb = cos(psi_b0 + ratio_b * a0), spb = sin(psi_b0 + ratio_b * a0);
        double cpa_m, spa_m, cpa_e, spa_e, cpb_m, spb_m, cpb_e, spb_e;
        if (accelerating) {
            if (turning) {
                cphi_m = cos(phi0 + am); sphi_m = sin(phi0 + am);
                cphi_e = cos(phi0 + ae); sphi_e = sin(phi0 + ae);
            }
            cpa_m = cos(psi_a0 + ratio_a * am); spa_m = sin(psi_a0 + ratio_a * am);
            cpa_e = cos(psi_a0 + ratio_a * ae); spa_e = sin(psi_a0 + ratio_a * ae);
            cpb_m = cos(psi_b0 + ratio_b * am); spb_m = sin(psi_b0 + ratio_b * am);
            cpb_e = cos(psi_b0 + ratio_b * ae); spb_e = sin(psi_b0 + ratio_b * ae);
        } else {
            if (turning) {
                turn(cphi, sphi, t[0], t[1], &cphi_m, &sphi_m);
                turn(cphi_m, sphi_m, t[0], t[1], &cphi_e, &sphi_e);
            }
            turn(cpa, spa, t[2], t[3], &cpa_m, &spa_m);
            turn(cpa_m, spa_m, t[2], t[3], &cpa_e, &spa_e);
            turn(cpb, spb, t[4], t[5], &cpb_m, &spb_m);
            turn(cpb_m, spb_m, t[4], t[5], &cpb_e, &spb_e);
        }
        double speed0 = omega + alpha * tau;
        double speed_m = omega + alpha * (tau + hh);
        double speed_e = omega + alpha * (tau + step);
        Rates d1, d2, d3, d4;
        Stage q2, q3, q4;
        accelerations(&q, cphi, sphi, cpa, spa, cpb, spb, phi0 + a0, psi_a0 + ratio_a * a0, psi_b0 + ratio_b * a0,
                      speed0, alpha, r, loads, collect, &d1);
        if (collect) {
            rb_accumulate(stats_a, step, q.x + za * q.ty - xa_ref, q.y - za * q.tx - ya_ref, d1.ax + za * d1.by,
                          d1.ay - za * d1.bx, d1.fax, d1.fay, d1.la, speed0, d1.life_a[0], d1.life_a[1] * cbrt_a, 0.0,
                          0.0);
            rb_accumulate(stats_b, step, q.x + zb * q.ty - xb_ref, q.y - zb * q.tx - yb_ref, d1.ax + zb * d1.by,
                          d1.ay - zb * d1.bx, d1.fbx, d1.fby, d1.lb, speed0, d1.life_b[0], d1.life_b[1] * cbrt_b, 0.0,
                          0.0);
        }
        /* stage 2 (t + h/2, after half a step of stage 1's rates) */
        stage_from(&q, hh, &q, &d1, &q2);
        accelerations(&q2, cphi_m, sphi_m, cpa_m, spa_m, cpb_m, spb_m, phi0 + am, psi_a0 + ratio_a * am,
                      psi_b0 + ratio_b * am, speed_m, alpha, r, loads, 0, &d2);
        /* stage 3 (t + h/2, after half a step of stage 2's rates) */
        stage_from(&q, hh, &q2, &d2, &q3);
        accelerations(&q3, cphi_m, sphi_m, cpa_m, spa_m, cpb_m, spb_m, phi0 + am, psi_a0 + ratio_a * am,
                      psi_b0 + ratio_b * am, speed_m, alpha, r, loads, 0, &d3);
        /* stage 4 (t + h, after a whole step of stage 3's rates) */
        stage_from(&q, step, &q3, &d3, &q4);
        accelerations(&q4, cphi_e, sphi_e, cpa_e, spa_e, cpb_e, spb_e, phi0 + ae, psi_a0 + ratio_a * ae,
                      psi_b0 + ratio_b * ae, speed_e, alpha, r, loads, 0, &d4);
        double sixth = step / 6.0;
        Stage next;
        next.x = q.x + sixth * (q.vx + 2.0 * (q2.vx + q3.vx) + q4.vx);
        next.y = q.y + sixth * (q.vy + 2.0 * (q2.vy + q3.vy) + q4.vy);
        next.tx = q.tx + sixth * (q.wx + 2.0 * (q2.wx + q3.wx) + q4.wx);
        next.ty = q.ty + sixth * (q.wy + 2.0 * (q2.wy + q3.wy) + q4.wy);
        next.vx = q.vx + sixth * (d1.ax + 2.0 * (d2.ax + d3.ax) + d4.ax);
        next.vy = q.vy + sixth * (d1.ay + 2.0 * (d2.ay + d3.ay) + d4.ay);
        next.wx = q.wx + sixth * (d1.bx + 2.0 * (d2.bx + d3.bx) + d4.bx);
        next.wy = q.wy + sixth * (d1.by + 2.0 * (d2.by + d3.by) + d4.by);
        /* NaN fails every comparison, so this also catches non-finite values */
        if (!(fabs(next.x) < limit && fabs(next.y) < limit
              && fabs(next.x + za * next.ty) < limit && fabs(next.y - za * next.tx) < limit
              && fabs(next.x + zb * next.ty) < limit && fabs(next.y - zb * next.tx) < limit
              && fabs(next.vx) < INFINITY && fabs(next.vy) < INFINITY
              && fabs(next.wx) < INFINITY && fabs(next.wy) < INFINITY)) {
            int finite = isfinite(next.x) && isfinite(next.y) && isfinite(next.tx) && isfinite(next.ty)
                         && isfinite(next.vx) && isfinite(next.vy) && isfinite(next.wx) && isfinite(next.wy);
            store(s, &q, phi0, psi_a0, psi_b0, ratio_a, ratio_b, a0);
            *done = k;
            return finite ? RB_BEYOND_LIMIT : RB_NOT_FINITE;
        }
        q = next;
    }
    double duration = (double)n_steps * h + (h_last > 0.0 ? h_last : 0.0);
    store(s, &q, phi0, psi_a0, psi_b0, ratio_a, ratio_b, omega * duration + 0.5 * alpha * duration * duration);
    *done = n_total;
    return RB_OK;
}

void tb_write_record(const double *s, double speed, double alpha, const TbRotor *r, const double *loads,
                     double *row) {
    Stage q = {s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]};
    double phi = s[8], psi[2] = {s[9], s[10]};
    Rates d;
    accelerations(&q, cos(phi), sin(phi), cos(psi[0]), sin(psi[0]), cos(psi[1]), sin(psi[1]), phi, psi[0], psi[1],
                  speed, alpha, r, loads, 0, &d);
    for (int j = 0; j < 9; j++) row[j] = s[j];
    row[9] = d.ax;
    row[10] = d.ay;
    for (int i = 0; i < 2; i++) {
        double *at = row + TB_ROTOR_COLUMNS + i * TB_BEARING_COLUMNS;
        double z = r->position[i], gx, gy, fx, fy, max_load;
        int n_loaded;
        station(r, i, &q, cos(psi[i]), sin(psi[i]), phi, psi[i], &gx, &gy, &fx, &fy, &n_loaded, &max_load, NULL);
        at[TB_B_X] = s[0] + z * s[5];
        at[TB_B_Y] = s[1] - z * s[4];
        at[TB_B_FORCE_X] = fx;
        at[TB_B_FORCE_Y] = fy;
        at[TB_B_N_LOADED] = n_loaded;
        at[TB_B_MAX_LOAD] = max_load;
        at[TB_B_CAGE_ANGLE] = psi[i];
        at[TB_B_AX] = d.ax + z * d.by;
        at[TB_B_AY] = d.ay - z * d.bx;
    }
}

void tb_station_ball_loads(const double *s, const TbRotor *r, int i, double *loads) {
    const RbBearing *b = &r->bearing[i];
    double z = r->position[i], psi = s[TB_S_CAGE_A + i];
    double xs = s[0] + z * s[5];
    double ys = s[1] - z * s[4];
    double c = cos(psi), sn = sin(psi);
    if (b->fault.on) {
        double cd, sd, co, so, ci, si, fx, fy, largest;
        int loaded;
        rb_fault_angles(s[8], psi, b, &cd, &sd, &co, &so, &ci, &si);
        rb_fault_force(xs, ys, c, sn, b, cd, sd, co, so, ci, si, &fx, &fy, &loaded, &largest, loads, NULL);
    } else {
        rb_ball_loads(xs, ys, c, sn, b, loads);
    }
}
