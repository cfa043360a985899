/* See static_contact.h. */
#include "static_contact.h"

#include <math.h>

#include "stepping.h"

#include "units.h"

#define RB_TWO_PI (2.0 * RB_PI)

/* static_contact._force_and_stiffness: the balls' force in the cage's axes and its stiffness */
static void force_and_stiffness(double u, double v, const RbBearing *b, double *fu, double *fv, double *kuu,
                                double *kuv, double *kvv) {
    double su = 0.0, sv = 0.0, a = 0.0, c2 = 0.0, d = 0.0;
    for (int j = 0; j < b->n_balls; j++) {
        double c = b->ball_cos[j], s = b->ball_sin[j];
        double deflection = u * c + v * s - b->clearance;
        if (deflection > 0.0) {
            double root = sqrt(deflection);
            double load = b->stiffness * deflection * root;
            double k = 1.5 * b->stiffness * root;
            su += load * c;
            sv += load * s;
            a += k * c * c;
            c2 += k * c * s;
            d += k * s * s;
        }
    }
    *fu = su; *fv = sv; *kuu = a; *kuv = c2; *kvv = d;
}

/* static_contact._newton: Newton's method in the cage's axes from (*u, *v), each step halved until the residual
 * falls; 1 when the residual reached the tolerance */
static int newton(double lu, double lv, double *u_io, double *v_io, double magnitude, const RbBearing *b) {
    double u = *u_io, v = *v_io, fu, fv, kuu, kuv, kvv;
    force_and_stiffness(u, v, b, &fu, &fv, &kuu, &kuv, &kvv);
    double ru = fu - lu, rv = fv - lv;
    double residual = sqrt(ru * ru + rv * rv);
    int converged = residual <= RB_STATIC_FORCE_TOLERANCE * magnitude;
    for (int it = 0; it < RB_STATIC_MAX_ITERATIONS; it++) {
        if (converged || kuu + kvv == 0.0) break;
        double mu = RB_STATIC_REGULARISATION * (kuu + kvv);
        double a = kuu + mu, bb = kuv, d = kvv + mu;
        double det = a * d - bb * bb;
        double du = -(d * ru - bb * rv) / det;
        double dv = -(a * rv - bb * ru) / det;
        double scale = 1.0, nru = ru, nrv = rv, trial = residual, nkuu = kuu, nkuv = kuv, nkvv = kvv;
        for (int k = 0; k < RB_STATIC_MAX_HALVINGS; k++) {
            force_and_stiffness(u + scale * du, v + scale * dv, b, &fu, &fv, &nkuu, &nkuv, &nkvv);
            nru = fu - lu;
            nrv = fv - lv;
            trial = sqrt(nru * nru + nrv * nrv);
            if (trial < residual) break;
            scale *= 0.5;
        }
        if (!(trial < residual)) break;     /* no step lowers it: a start the method cannot leave */
        u += scale * du;
        v += scale * dv;
        ru = nru; rv = nrv; residual = trial; kuu = nkuu; kuv = nkuv; kvv = nkvv;
        converged = residual <= RB_STATIC_FORCE_TOLERANCE * magnitude;
    }
    *u_io = u;
    *v_io = v;
    return converged;
}

/* static_contact._two_ball_start: the two balls either side of the load's line both compressed by one ball's
 * deflection under the load (a start whose stiffness has full rank) */
static void two_ball_start(double lu, double lv, double magnitude, const RbBearing *b, double *u, double *v) {
    int n = b->n_balls;
    double pitch = 2.0 * RB_PI / n;
    double angle = atan2(lv, lu);
    if (angle < 0.0) angle += 2.0 * RB_PI;
    int j = (int)floor(angle / pitch) % n;
    int k = (j + 1) % n;
    double reach = b->clearance + pow(magnitude / b->stiffness, 2.0 / 3.0);
    double det = b->ball_cos[j] * b->ball_sin[k] - b->ball_sin[j] * b->ball_cos[k];
    *u = reach * (b->ball_sin[k] - b->ball_sin[j]) / det;
    *v = reach * (b->ball_cos[j] - b->ball_cos[k]) / det;
}

int rb_static_equilibrium(double load_x, double load_y, double *x, double *y, double cpsi, double spsi,
                          const RbBearing *b) {
    double magnitude = sqrt(load_x * load_x + load_y * load_y);
    if (magnitude == 0.0) {
        *x = 0.0;
        *y = 0.0;
        return 1;
    }
    double lu = load_x * cpsi + load_y * spsi, lv = load_y * cpsi - load_x * spsi;
    double u = *x * cpsi + *y * spsi, v = *y * cpsi - *x * spsi;
    int converged = newton(lu, lv, &u, &v, magnitude, b);
    if (!converged) {
        two_ball_start(lu, lv, magnitude, b, &u, &v);
        converged = newton(lu, lv, &u, &v, magnitude, b);
    }
    *x = u * cpsi - v * spsi;
    *y = u * spsi + v * cpsi;
    return converged;
}

/* the sample's equilibrium found and within the displacement limit: RB_OK, else why not */
static int settled(int converged, double x, double y, const RbBearing *b) {
    if (!converged) return RB_NO_EQUILIBRIUM;
    return (fabs(x) < b->limit && fabs(y) < b->limit) ? RB_OK : RB_BEYOND_LIMIT;
}

int rb_quasi_static_advance(double *s, double duration, double omega, double alpha, const RbBearing *b,
                            double fix_x, double fix_y, double rot_a, double rot_b, double *stats) {
    double x_ref = s[0], y_ref = s[1];
    double stiffness_cbrt = pow(b->stiffness, 1.0 / 3.0), life[2];
    double mean_speed = omega + 0.5 * alpha * duration;
    /* unbalance_force(unbalance, w, alpha) = (U*w*w, -U*alpha) */
    double ra = rot_a + b->unbalance * mean_speed * mean_speed, rb = rot_b + -b->unbalance * alpha;
    int n_rotor = (ra != 0.0 || rb != 0.0) ? RB_QS_ROTOR_SAMPLES : 1;
    double w = duration / (n_rotor * RB_QS_CAGE_SAMPLES);
    double pitch = RB_TWO_PI / b->n_balls;
    double x = x_ref, y = y_ref;
    for (int i = 0; i < n_rotor; i++) {
        double phi = RB_TWO_PI * i / n_rotor;
        double cphi = cos(phi), sphi = sin(phi);
        double load_x = fix_x + ra * cphi - rb * sphi;
        double load_y = fix_y + ra * sphi + rb * cphi;
        for (int j = 0; j < RB_QS_CAGE_SAMPLES; j++) {
            double psi = pitch * j / RB_QS_CAGE_SAMPLES;
            double cpsi = cos(psi), spsi = sin(psi);
            int status = settled(rb_static_equilibrium(load_x, load_y, &x, &y, cpsi, spsi, b), x, y, b);
            if (status != RB_OK) return status;
            double fbx, fby, largest;
            int loaded;
            rb_bearing_force_life(x, y, cpsi, spsi, b, &fbx, &fby, &loaded, &largest, life);
            rb_accumulate(stats, w, x - x_ref, y - y_ref, 0.0, 0.0, fbx, fby, largest, mean_speed, life[0],
                          life[1] * stiffness_cbrt, 0.0, 0.0);
        }
    }
    double turned = omega * duration + 0.5 * alpha * duration * duration;
    double phi_end = s[4] + turned, psi_end = s[5] + b->cage_ratio * turned;
    double end_speed = omega + alpha * duration;
    ra = rot_a + b->unbalance * end_speed * end_speed;
    rb = rot_b + -b->unbalance * alpha;
    double cphi = cos(phi_end), sphi = sin(phi_end);
    int status = settled(rb_static_equilibrium(fix_x + ra * cphi - rb * sphi, fix_y + ra * sphi + rb * cphi, &x, &y,
                                               cos(psi_end), sin(psi_end), b), x, y, b);
    if (status != RB_OK) return status;
    s[0] = x; s[1] = y; s[2] = 0.0; s[3] = 0.0; s[4] = phi_end; s[5] = psi_end;
    return RB_OK;
}
