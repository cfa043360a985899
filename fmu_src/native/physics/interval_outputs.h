/* One ball bearing's outputs of each communication interval, the same arithmetic, operation for operation,
 * as rotorbearing/bearing/interval_outputs.py: vibration levels, peak contact pressure, friction, film, the
 * lives, from the interval's statistics (contact.h's RB_ST_*) and the run of bearing_run.h. */
#ifndef ROTORBEARING_INTERVAL_OUTPUTS_H
#define ROTORBEARING_INTERVAL_OUTPUTS_H

#include "bearing_run.h"

struct Instance;

/* interval.initial_outputs: before any step, at the start displacement (x, y), the largest ball load, the
 * radial load [N] and the speed [rad/s] */
void rb_initial_outputs(struct Instance *inst, const RbBearingRefs *r, RbBearingRun *run, double x, double y,
                        double load, double radial_load, double omega);

/* interval.write_interval, then interval.write_envelope: the step whose statistics are in run->stats, x and y
 * about (x_ref, y_ref), over duration at the speed omega + alpha*t, into the run's totals and merged into its
 * interval (run->interval; a new one unless it continues the one before: the accumulate_interval input); that
 * interval's outputs.  Nothing when the step had no solver step. */
void rb_interval_outputs(struct Instance *inst, const RbBearingRefs *r, RbBearingRun *run, double x_ref, double y_ref,
                         double omega, double alpha, double duration, int continues);

/* interval.minimum_load_warning, once per run: logged with the prefix before the message */
void rb_warn_minimum_load(struct Instance *inst, const RbBearingRefs *r, RbBearingRun *run, const char *prefix);

/* interval.axial_load_warning_due and axial_load_warning, once per run: the balls' axial force [N] at the
 * interval's end beyond RB_AXIAL_LIMIT C_0 */
void rb_warn_axial_load(struct Instance *inst, RbBearingRun *run, double axial_force);

/* run.BearingRun.fit_warning, once per run: the outer ring's fit in the housing lost at the last step's operating
 * point; logged with the prefix before the message */
void rb_warn_fit_lost(struct Instance *inst, const RbBearingRefs *r, RbBearingRun *run, const char *prefix);

#endif
