/* See contact_3d.h: the out-of-line forms, for the outputs at a communication point. */
#include "contact_3d.h"

#include <math.h>

void rb_ball_loads_3d(double x, double y, double z, double cpsi, double spsi, const RbBearing *b, double *loads,
                      double *angles) {
    double u = x * cpsi + y * spsi;
    double v = y * cpsi - x * spsi;
    double centred = b->groove_distance - b->clearance;
    double zz = z * z;
    for (int j = 0; j < b->n_balls; j++) {
        double radial = centred + u * b->ball_cos[j] + v * b->ball_sin[j];
        double distance = sqrt(radial * radial + zz);
        double deflection = distance - b->groove_distance;
        int loaded = deflection > 0.0 && radial > 0.0;
        loads[j] = loaded ? b->stiffness * deflection * sqrt(deflection) : 0.0;
        angles[j] = atan2(z, radial);
    }
}

void rb_contact_angle_range(int n_balls, const double *loads, const double *angles, double *low, double *high) {
    double lo = INFINITY, hi = -INFINITY;
    for (int j = 0; j < n_balls; j++) {
        if (loads[j] > 0.0) {
            if (angles[j] < lo) lo = angles[j];
            if (angles[j] > hi) hi = angles[j];
        }
    }
    if (lo > hi) { lo = 0.0; hi = 0.0; }
    *low = lo;
    *high = hi;
}
