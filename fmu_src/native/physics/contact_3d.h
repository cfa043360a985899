/* The bearing's contact in three dimensions, as rotorbearing/bearing/contact_3d.py: the balls' restoring force
 * and moment on an inner ring displaced radially and axially (its tilt held), each ball compressed along the
 * line through its grooves' curvature centres (b->groove_distance apart unloaded), its contact angle, and the
 * range of the loaded balls' angles.  The RK4 loop inlines rb_bearing_force_3d_inline, as numba inlines
 * bearing_force_3d; a test holds the two equal. */
#ifndef ROTORBEARING_CONTACT_3D_H
#define ROTORBEARING_CONTACT_3D_H

#include <math.h>

#include "contact.h"


/* contact_3d._series: the weight series from w[at] at e (Horner) */
RB_ALWAYS_INLINE double rb_weight_series(const double *w, int at, double e) {
    double value = w[at + RB_LIFE_WEIGHT_TERMS - 1];
    for (int k = RB_LIFE_WEIGHT_TERMS - 2; k >= 0; k--) value = value * e + w[at + k];
    return value;
}

/* contact_3d.bearing_force_3d: (Fx, Fy, Fz) [N], (Mx, My) [N.m] with lever R_i, loaded balls, largest load; with
 * life (not NULL) contact_3d.bearing_force_3d_life's sums at each ball's contact angle (b->life_weights) */
RB_ALWAYS_INLINE void rb_bearing_force_3d_inline(double x, double y, double z, double cpsi, double spsi,
                                                 const RbBearing *b, double *fx, double *fy, double *fz, double *mx,
                                                 double *my, int *n_loaded, double *max_load, double *life) {
    double u = x * cpsi + y * spsi;
    double v = y * cpsi - x * spsi;
    double centred = b->groove_distance - b->clearance;
    double zz = z * z;
    /* a ball whose centres are closer than A (1e-12 spare over A^2's rounding) is out of contact: no sqrt */
    double reach = b->groove_distance * b->groove_distance * (1.0 - 1e-12);
    double fu = 0.0, fv = 0.0, fa = 0.0, mu = 0.0, mv = 0.0, largest = 0.0, cubes = 0.0, thirds = 0.0;
    const double *w = b->life_weights;
    int loaded = 0;
    for (int j = 0; j < b->n_balls; j++) {
        double radial = centred + u * b->ball_cos[j] + v * b->ball_sin[j];
        double squared = radial * radial + zz;
        if (squared <= reach) continue;
        double distance = sqrt(squared);
        double deflection = distance - b->groove_distance;
        if (deflection > 0.0 && radial > 0.0) {
            double root = sqrt(deflection);
            double load = b->stiffness * deflection * root;
            double along = load / distance;
            double radial_part = along * radial;
            double axial_part = along * z;
            fu += radial_part * b->ball_cos[j];
            fv += radial_part * b->ball_sin[j];
            fa += axial_part;
            mu += axial_part * b->ball_cos[j];
            mv += axial_part * b->ball_sin[j];
            loaded += 1;
            if (load > largest) largest = load;
            if (life) {
                double cosine = radial / distance;
                double e = 1.0 - cosine, inner_weight, outer_weight;
                if (e <= w[1]) {
                    inner_weight = rb_weight_series(w, 2, e);
                    outer_weight = rb_weight_series(w, 2 + RB_LIFE_WEIGHT_TERMS, e);
                } else {
                    double g0 = w[0], g = g0 * cosine;
                    double inner = log(1.0 - g0) - log(1.0 - g);
                    double outer = log(1.0 + g0) - log(1.0 + g);
                    inner_weight = exp(RB_INNER_EXPONENT * inner - outer);
                    outer_weight = exp(RB_OUTER_EXPONENT * outer - RB_OUTER_ROOT_EXPONENT * inner);
                }
                double cube = load * load * load;
                cubes += cube * inner_weight;
                thirds += cube * root * outer_weight;
            }
        }
    }
    *fx = fu * cpsi - fv * spsi;
    *fy = fu * spsi + fv * cpsi;
    *fz = fa;
    *mx = b->lever * (mu * spsi + mv * cpsi);
    *my = -b->lever * (mu * cpsi - mv * spsi);
    *n_loaded = loaded;
    *max_load = largest;
    if (life) {
        life[0] = cubes;
        life[1] = thirds;
    }
}

/* contact_3d.ball_loads_3d: each ball's load [N] and contact angle [rad] */
void rb_ball_loads_3d(double x, double y, double z, double cpsi, double spsi, const RbBearing *b, double *loads,
                      double *angles);

/* contact_3d.contact_angle_range: the smallest and largest angle of the loaded balls ((0, 0): none loaded) */
void rb_contact_angle_range(int n_balls, const double *loads, const double *angles, double *low, double *high);

#endif
