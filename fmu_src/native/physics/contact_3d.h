/* The bearing's contact in three dimensions, as rotorbearing/bearing/contact_3d.py: the balls' restoring force
 * and moment on an inner ring displaced radially and axially (its tilt held), each ball compressed along the
 * line through its grooves' curvature centres (b->groove_distance apart unloaded), its contact angle, and the
 * range of the loaded balls' angles.  The RK4 loop inlines rb_bearing_force_3d_inline, as numba inlines
 * bearing_force_3d; a test holds the two equal. */
#ifndef ROTORBEARING_CONTACT_3D_H
#define ROTORBEARING_CONTACT_3D_H

#include <math.h>

#include "contact.h"

/* contact_3d's exponents of a contact's capacity, raised to each race's life exponent */
#define RB_INNER_EXPONENT (3.0 * 1.39)
#define RB_OUTER_EXPONENT ((10.0 / 3.0) * 1.39)
#define RB_OUTER_ROOT_EXPONENT ((10.0 / 3.0) * (1.0 / 3.0))

/* contact_3d.bearing_force_3d: (Fx, Fy, Fz) [N], (Mx, My) [N.m] with lever R_i, loaded balls, largest load; with
 * life (not NULL) contact_3d.bearing_force_3d_life's sums at each ball's contact angle (b->ball_to_pitch D/d_m) */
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
    /* log(1 -+ g) at alpha = 0; each ball's weights as one exp of logs */
    double inner_free = life ? log(1.0 - b->ball_to_pitch) : 0.0, outer_free = life ? log(1.0 + b->ball_to_pitch) : 0.0;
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
                double g = b->ball_to_pitch * (radial / distance);
                double inner = inner_free - log(1.0 - g);
                double outer = outer_free - log(1.0 + g);
                double cube = load * load * load;
                cubes += cube * exp(RB_INNER_EXPONENT * inner - outer);
                thirds += cube * root * exp(RB_OUTER_EXPONENT * outer - RB_OUTER_ROOT_EXPONENT * inner);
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
