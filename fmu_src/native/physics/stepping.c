/* See stepping.h.  The arithmetic of rotorbearing/stepping.py, operation for operation. */
#include "stepping.h"

#include <math.h>

/* rotorbearing/stepping.py: a duration within 1e-9 of whole steps counts as whole */
void rb_split_duration(double duration, double solver_step, int64_t *n, double *rest) {
    double whole = nearbyint(duration / solver_step);     /* Python's round(): half to even */
    double a = whole * solver_step;
    if (whole >= 1.0 && fabs(a - duration) <= 1e-9 * fmax(fabs(a), fabs(duration))) {
        *n = (int64_t)whole;
        *rest = 0.0;
        return;
    }
    double below = floor(duration / solver_step);
    double left = duration - below * solver_step;
    *n = (int64_t)below;
    *rest = left <= 1e-9 * solver_step ? 0.0 : left;
}

int rb_count_steps(int64_t *solver_steps, double *extra_time, int status, int64_t done, int64_t n_steps,
                   double h_last, double solver_step, double *t_fail) {
    if (status != RB_OK) {
        int64_t whole = done < n_steps ? done : n_steps;
        *t_fail = (double)*solver_steps * solver_step + *extra_time + (double)whole * solver_step;
        *solver_steps += whole;
        return 1;
    }
    *solver_steps += n_steps;      /* at most 2^31 a step (model_check_step) onto at most 2^53 */
    *extra_time += h_last;
    return 0;
}
