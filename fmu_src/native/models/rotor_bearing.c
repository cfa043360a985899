/* RotorBearing: a rigid rotor on a deep-groove ball bearing, stepped by the
 * native kernel; what the pythonfmu FMU's run does (rotorbearing/one_bearing/fmu_run.py over
 * model.py and fmu_step.py), in C. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "instance.h"
#include "model.h"

#define V(name) VALUE(inst, VR_##name)

static const RbBearingRefs BEARING = RB_BEARING_REFS();

/* the relations between parameters (parameters.validate): the bearing's, then the rotor's */
static int check_geometry(Instance *inst, char *msg, size_t size) {
    if (rb_check_bearing_geometry(inst, &BEARING, msg, size) != 0
        || rb_check_bearing_envelope(inst, &BEARING, msg, size) != 0)
        return 1;
    const char *names[2] = {"x_start", "y_start"};
    double starts[2] = {V(x_start), V(y_start)};
    char a[64], b[64];
    for (int i = 0; i < 2; i++) {
        if (fabs(starts[i]) >= V(displacement_limit)) {
            format_value(a, sizeof a, starts[i]);
            format_value(b, sizeof b, V(displacement_limit));
            snprintf(msg, size, "%s = %s is not allowed: must be smaller in magnitude than displacement_limit = %s [m]",
                     names[i], a, b);
            return 1;
        }
    }
    return 0;
}

static void set_up_bearing(Instance *inst) {
    RbBearing *b = &inst->d.model.bearing;
    b->mass = V(rotor_mass);
    b->unbalance = V(unbalance);
    b->limit = V(displacement_limit);
    rb_set_up_bearing(inst, &BEARING, b, &inst->d.model.run);
}

/* the force fixed in the rotor, in rotor axes */
static void rotor_force(Instance *inst, double *rot_a, double *rot_b) {
    *rot_a = V(F_rot) * cos(V(F_rot_phase));
    *rot_b = V(F_rot) * sin(V(F_rot_phase));
}

static void update_outputs(Instance *inst, double rot_a, double rot_b) {
    ModelData *m = &inst->d.model;
    double fx, fy, max_load, ax, ay;
    int n_loaded;
    V(x) = m->state[0];
    V(y) = m->state[1];
    V(vx) = m->state[2];
    V(vy) = m->state[3];
    V(rotor_angle) = m->state[4];
    V(cage_angle) = m->state[5];
    rb_state_outputs(m->state, m->speed, V(alpha), &m->bearing, V(radial_load) + V(F_ext_x), V(F_ext_y),
                     rot_a, rot_b, &fx, &fy, &n_loaded, &max_load, &ax, &ay);
    V(ax) = ax;
    V(ay) = ay;
    V(bearing_force_x) = fx;
    V(bearing_force_y) = fy;
    V(n_loaded_balls) = n_loaded;
    V(max_ball_load) = max_load;
    V(f_vc) = rb_varying_compliance_frequency(m->speed, m->bearing.n_balls, V(inner_race_radius),
                                               V(outer_race_radius));
}

int model_initialize(Instance *inst, char *msg, size_t size) {
    ModelData *m = &inst->d.model;
    if (check_geometry(inst, msg, size) != 0) return 1;
    memset(m, 0, sizeof *m);
    set_up_bearing(inst);
    m->state[0] = V(x_start);
    m->state[1] = V(y_start);
    m->state[2] = V(vx_start);
    m->state[3] = V(vy_start);
    m->speed = V(omega);
    m->initialized = 1;
    rb_set_conditions(inst, &BEARING, &m->bearing, &m->run);
    double rot_a, rot_b;
    rotor_force(inst, &rot_a, &rot_b);
    update_outputs(inst, rot_a, rot_b);
    rb_initial_outputs(inst, &BEARING, &m->run, V(x_start), V(y_start), V(max_ball_load),
                       sqrt(pow(V(bearing_force_x), 2.0) + pow(V(bearing_force_y), 2.0)), V(omega));
    return 0;
}

int model_check_step(Instance *inst, double h, char *msg, size_t size) {
    return step_count_problem(h, V(solver_step), V(max_solver_steps_per_step), msg, size);
}

int model_step(Instance *inst, double h, char *msg, size_t size) {
    ModelData *m = &inst->d.model;
    double solver_step = V(solver_step);
    int64_t n_steps, done;
    double h_last;
    rb_split_duration(h, solver_step, &n_steps, &h_last);
    double rot_a, rot_b;
    rotor_force(inst, &rot_a, &rot_b);
    double x_ref = m->state[0], y_ref = m->state[1];
    rb_set_conditions(inst, &BEARING, &m->bearing, &m->run);
    rb_reset_stats(m->run.stats);
    int status = rb_advance(m->state, n_steps, solver_step, h_last, V(omega), V(alpha), &m->bearing,
                            V(radial_load) + V(F_ext_x), V(F_ext_y), rot_a, rot_b, m->run.stats, &done);
    double t_fail;
    if (rb_count_steps(&m->solver_steps, &m->extra_time, status, done, n_steps, h_last, solver_step, &t_fail)) {
        char why[128];
        if (status == RB_NOT_FINITE) snprintf(why, sizeof why, "the state became non-finite");
        else snprintf(why, sizeof why, "the displacement exceeded displacement_limit = %.6g m", m->bearing.limit);
        snprintf(msg, size, "the run diverged %.9g s after the start: %s (last good state x = %.6g m, y = %.6g m; "
                 "operating clearance = %.6g m). A larger solver_step than the dynamics allow, or an excessive load or "
                 "unbalance, causes this.", t_fail, why, m->state[0], m->state[1], m->bearing.clearance);
        return 1;
    }
    m->speed = V(omega) + V(alpha) * h;
    rb_interval_outputs(inst, &BEARING, &m->run, x_ref, y_ref, V(omega), V(alpha), h);
    update_outputs(inst, rot_a, rot_b);
    rb_warn_minimum_load(inst, &BEARING, &m->run, "");
    return 0;
}

int model_inputs_changed(Instance *inst, char *msg, size_t size) {
    (void)inst; (void)msg; (void)size;
    return 0;    /* no feedthrough: the outputs describe the last communication point */
}

/* the checks of rotorbearing/one_bearing/fmu_run.py's restore, in its order (the parameters' ranges are checked before) */
int model_restored(Instance *inst, char *msg, size_t size) {
    ModelData *m = &inst->d.model;
    if (!m->initialized) {
        memset(m, 0, sizeof *m);       /* nothing of it is used before initialization */
        return 0;
    }
    if (check_geometry(inst, msg, size) != 0) return 1;
    double clearance = m->bearing.clearance;   /* the operating clearance of the last step */
    set_up_bearing(inst);              /* from the restored parameters, never from the bytes */
    rb_reset_stats(m->run.stats);
    /* the kernel never keeps a state beyond the limit */
    if (rb_restored_progress(m->state, RB_STATE_SIZE, m->bearing.limit, m->solver_steps, m->speed, m->extra_time, msg,
                             size) != 0)
        return 1;
    if (rb_restored_totals(&m->run, msg, size) != 0) return 1;
    /* the operating conditions of the last step, kept (set_up_bearing put radial_clearance back) */
    return rb_restored_conditions(inst, &BEARING, &m->bearing, &m->run, clearance, msg, size);
}

long model_array(Instance *inst, unsigned int vr, double *values) {
#ifdef VR_ball_loads
    if (vr == VR_ball_loads) {
        ModelData *m = &inst->d.model;
        long n = (long)V(n_balls);
        if (values) {
            if (m->initialized)
                rb_state_ball_loads(m->state, &m->bearing, values);
            else
                for (long j = 0; j < n; j++) values[j] = 0.0;
        }
        return n;
    }
#endif
    (void)inst; (void)vr; (void)values;
    return -1;
}
