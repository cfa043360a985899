/* What every stepped native model shares (rotorbearing/stepping.py): a communication step as whole
 * solver steps and a shortened last one, the kernels' status codes, and the steps a kernel took
 * counted, with the time a diverged run failed at. */
#ifndef ROTORBEARING_STEPPING_H
#define ROTORBEARING_STEPPING_H

#include <stdint.h>

/* a kernel's status codes, as stepping.OK, NOT_FINITE, BEYOND_LIMIT, NO_EQUILIBRIUM (the quasi-static fidelity) */
enum { RB_OK = 0, RB_NOT_FINITE = 1, RB_BEYOND_LIMIT = 2, RB_NO_EQUILIBRIUM = 3 };

/* A duration as whole steps of solver_step plus a shortened last one.  The caller keeps
 * duration/solver_step representable (the FMUs refuse more than max_solver_steps_per_step). */
void rb_split_duration(double duration, double solver_step, int64_t *n, double *rest);

/* SteppedModel.count: count the steps a kernel took of n_steps and one of h_last (status, done as it
 * reported them) into *solver_steps and *extra_time; 0, or 1 when it stopped at a fault, with the
 * time since the start it failed at [s] in *t_fail. */
int rb_count_steps(int64_t *solver_steps, double *extra_time, int status, int64_t done, int64_t n_steps,
                   double h_last, double solver_step, double *t_fail);

#endif
