/* TwoBearingRotor: a rigid rotor (4 degrees of freedom) on two deep-groove ball bearings, stepped by the
 * native kernel (two_bearing_kernel.c); what the pythonfmu FMU's run does (rotorbearing/two_bearing/fmu_run.py
 * over fmu_step.py and model.py), in C.  Each bearing's parameters, envelope
 * inputs and outputs carry its prefix, bearing_a. or bearing_b. (VR_bearing_a_... in model_config.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "instance.h"
#include "model.h"

#define V(name) VALUE(inst, VR_##name)

static const RbBearingRefs BEARINGS[MODEL_BEARINGS] = MODEL_BEARING_REFS;
static const char *const NAMES[MODEL_BEARINGS] = MODEL_BEARING_NAMES;

/* the outputs of a record row (two_bearing.RECORD_COLUMNS): the rotor's, then each bearing's, and its f_vc */
static const unsigned int ROTOR_OUTPUTS[TB_ROTOR_COLUMNS] = {
    VR_x, VR_y, VR_vx, VR_vy, VR_tilt_x, VR_tilt_y, VR_tilt_rate_x, VR_tilt_rate_y, VR_rotor_angle, VR_ax, VR_ay};
#define STATION_OUTPUTS(P)                                                                                           \
    {VR_##P##x, VR_##P##y, VR_##P##bearing_force_x, VR_##P##bearing_force_y, VR_##P##n_loaded_balls,                  \
     VR_##P##max_ball_load, VR_##P##cage_angle, VR_##P##ax, VR_##P##ay}
static const unsigned int STATIONS[2][TB_BEARING_COLUMNS] = {STATION_OUTPUTS(bearing_a_), STATION_OUTPUTS(bearing_b_)};
static const unsigned int F_VC[2] = {VR_bearing_a_f_vc, VR_bearing_b_f_vc};
static const unsigned int BALL_LOADS[2] = {VR_bearing_a_ball_loads, VR_bearing_b_ball_loads};

/* two_bearing_parameters.MIN_SPACING [m] */
#define TB_MIN_SPACING 1e-3

/* two_bearing_parameters.validate's relations, after each bearing's own (RotorBearingParameters.validate,
 * named with its prefix as TwoBearingRotorParameters.replace names them) */
static int check_parameters(Instance *inst, char *msg, size_t size) {
    char text[MESSAGE_SIZE], a[64], b[64];
    for (int i = 0; i < 2; i++) {
        if (rb_check_bearing_geometry(inst, &BEARINGS[i], text, sizeof text) != 0
            || rb_check_bearing_envelope(inst, &BEARINGS[i], text, sizeof text) != 0) {
            snprintf(msg, size, "%s.%s", NAMES[i], text);
            return 1;
        }
    }
    if (V(polar_inertia) > 2.0 * V(transverse_inertia)) {
        format_value(a, sizeof a, V(polar_inertia));
        format_value(b, sizeof b, 2.0 * V(transverse_inertia));
        snprintf(msg, size, "polar_inertia = %s is not allowed: a rigid body's polar moment of inertia is at most "
                 "twice its transverse one, 2*transverse_inertia = %s [kg.m2]", a, b);
        return 1;
    }
    if (!(V(bearing_b_position) - V(bearing_a_position) >= TB_MIN_SPACING)) {
        format_value(a, sizeof a, V(bearing_b_position));
        format_value(b, sizeof b, V(bearing_a_position));
        snprintf(msg, size, "bearing_b_position = %s is not allowed: must be at least %g m beyond bearing_a_position "
                 "= %s [m]", a, TB_MIN_SPACING, b);
        return 1;
    }
    const char *names[2] = {"x_start", "y_start"};
    double starts[2] = {V(x_start), V(y_start)}, limit = V(displacement_limit);
    for (int i = 0; i < 2; i++) {
        if (fabs(starts[i]) >= limit) {
            format_value(a, sizeof a, starts[i]);
            format_value(b, sizeof b, limit);
            snprintf(msg, size, "%s = %s is not allowed: must be smaller in magnitude than displacement_limit = %s [m]",
                     names[i], a, b);
            return 1;
        }
    }
    double positions[2] = {V(bearing_a_position), V(bearing_b_position)};
    for (int i = 0; i < 2; i++) {
        double xs = V(x_start) + positions[i] * V(tilt_y_start), ys = V(y_start) - positions[i] * V(tilt_x_start);
        if (!(fabs(xs) < limit && fabs(ys) < limit)) {
            char c[64];
            format_value(a, sizeof a, V(tilt_x_start));
            format_value(b, sizeof b, V(tilt_y_start));
            format_value(c, sizeof c, limit);
            snprintf(msg, size, "tilt_x_start = %s, tilt_y_start = %s are not allowed with these positions: %s's "
                     "station would start at (%.6g, %.6g) m, beyond displacement_limit = %s [m]", a, b, NAMES[i], xs,
                     ys, c);
            return 1;
        }
    }
    return 0;
}

/* two_bearing_model.rotor_array and bearing_array: the kernel's rotor from the parameters */
static void set_up_rotor(Instance *inst) {
    ModelData *m = &inst->d.model;
    TbRotor *r = &m->rotor;
    r->mass = V(rotor_mass);
    r->transverse_inertia = V(transverse_inertia);
    r->polar_inertia = V(polar_inertia);
    r->load_position = V(load_position);
    r->unbalance_position = V(unbalance_position);
    r->static_unbalance = V(static_unbalance);
    r->couple_unbalance = V(couple_unbalance);
    r->couple_cos = cos(V(couple_unbalance_phase));
    r->couple_sin = sin(V(couple_unbalance_phase));
    r->limit = V(displacement_limit);
    r->position[0] = V(bearing_a_position);
    r->position[1] = V(bearing_b_position);
    for (int i = 0; i < 2; i++) {
        RbBearing *b = &r->bearing[i];
        b->mass = b->unbalance = b->limit = 0.0;      /* the rotor's, not the bearing's */
        rb_set_up_bearing(inst, &BEARINGS[i], b, &m->run[i]);
    }
    /* fmu_run.start_decay_rate: the slower of the rotor's translation and tilt on the bearings' damping */
    double ca = r->bearing[0].damping, cb = r->bearing[1].damping, za = r->position[0], zb = r->position[1];
    double translation = (ca + cb) / (2.0 * V(rotor_mass));
    double tilt = (ca * za * za + cb * zb * zb) / (2.0 * V(transverse_inertia));
    double settling = rb_settling_time(tilt < translation ? tilt : translation);
    m->run[0].settling_time = m->run[1].settling_time = settling;
}

/* two_bearing_model.external_loads: the kernel's loads of the inputs */
static void external_loads(Instance *inst, double *loads) {
    loads[TB_FIX_X] = V(radial_load) + V(F_ext_x);
    loads[TB_FIX_Y] = V(F_ext_y);
    loads[TB_ROT_A] = V(F_rot) * cos(V(F_rot_phase));
    loads[TB_ROT_B] = V(F_rot) * sin(V(F_rot_phase));
    loads[TB_MOM_A] = V(M_rot) * cos(V(M_rot_phase));
    loads[TB_MOM_B] = V(M_rot) * sin(V(M_rot_phase));
}

/* two_bearing_communication.write_state_outputs: the outputs at the communication point */
static void update_outputs(Instance *inst, const double *loads) {
    ModelData *m = &inst->d.model;
    double row[TB_RECORD_SIZE];
    tb_write_record(m->state, m->speed, V(alpha), &m->rotor, loads, row);
    for (int j = 0; j < TB_ROTOR_COLUMNS; j++) VALUE(inst, ROTOR_OUTPUTS[j]) = row[j];
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < TB_BEARING_COLUMNS; j++)
            VALUE(inst, STATIONS[i][j]) = row[TB_ROTOR_COLUMNS + i * TB_BEARING_COLUMNS + j];
        VALUE(inst, F_VC[i]) = rb_varying_compliance_frequency(m->speed, m->rotor.bearing[i].n_balls,
                                                               VALUE(inst, BEARINGS[i].inner_race_radius),
                                                               VALUE(inst, BEARINGS[i].outer_race_radius));
    }
}

/* the rotor's friction torque, power and energy: the two bearings' sums */
static void rotor_friction(Instance *inst) {
    const unsigned int *a = BEARINGS[0].interval, *b = BEARINGS[1].interval;
    V(friction_torque) = VALUE(inst, a[RB_OUT_FRICTION_TORQUE]) + VALUE(inst, b[RB_OUT_FRICTION_TORQUE]);
    V(power_loss) = VALUE(inst, a[RB_OUT_POWER_LOSS]) + VALUE(inst, b[RB_OUT_POWER_LOSS]);
    V(energy_loss) = VALUE(inst, a[RB_OUT_ENERGY_LOSS]) + VALUE(inst, b[RB_OUT_ENERGY_LOSS]);
    V(friction_torque_step) = VALUE(inst, a[RB_OUT_FRICTION_TORQUE_STEP]) + VALUE(inst, b[RB_OUT_FRICTION_TORQUE_STEP]);
}

int model_initialize(Instance *inst, char *msg, size_t size) {
    ModelData *m = &inst->d.model;
    if (check_parameters(inst, msg, size) != 0) return 1;
    memset(m, 0, sizeof *m);
    set_up_rotor(inst);
    const double starts[8] = {V(x_start), V(y_start), V(vx_start), V(vy_start), V(tilt_x_start), V(tilt_y_start),
                              V(tilt_rate_x_start), V(tilt_rate_y_start)};
    memcpy(m->state, starts, sizeof starts);
    m->speed = V(omega);
    m->initialized = 1;
    for (int i = 0; i < 2; i++) rb_set_conditions(inst, &BEARINGS[i], &m->rotor.bearing[i], &m->run[i]);
    double loads[TB_LOADS];
    external_loads(inst, loads);
    update_outputs(inst, loads);
    for (int i = 0; i < 2; i++) {
        const unsigned int *station = STATIONS[i];
        double fx = VALUE(inst, station[TB_B_FORCE_X]), fy = VALUE(inst, station[TB_B_FORCE_Y]);
        rb_initial_outputs(inst, &BEARINGS[i], &m->run[i], VALUE(inst, station[TB_B_X]), VALUE(inst, station[TB_B_Y]),
                           VALUE(inst, station[TB_B_MAX_LOAD]), sqrt(pow(fx, 2.0) + pow(fy, 2.0)), V(omega));
    }
    V(friction_torque) = V(power_loss) = V(energy_loss) = V(friction_torque_step) = 0.0;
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
    double loads[TB_LOADS];
    external_loads(inst, loads);
    double *s = m->state, refs[2][2];
    for (int i = 0; i < 2; i++) {
        double z = m->rotor.position[i];
        refs[i][0] = s[0] + z * s[5];
        refs[i][1] = s[1] - z * s[4];
        rb_set_conditions(inst, &BEARINGS[i], &m->rotor.bearing[i], &m->run[i]);
        rb_reset_stats(m->run[i].stats);
    }
    int status = tb_advance(s, n_steps, solver_step, h_last, V(omega), V(alpha), &m->rotor, loads, m->run[0].stats,
                            m->run[1].stats, &done);
    double t_fail;
    if (rb_count_steps(&m->solver_steps, &m->extra_time, status, done, n_steps, h_last, solver_step, &t_fail)) {
        char why[160];
        if (status == RB_NOT_FINITE) snprintf(why, sizeof why, "the state became non-finite");
        else snprintf(why, sizeof why, "a displacement (of the centre or a bearing station) exceeded "
                      "displacement_limit = %.6g m", m->rotor.limit);
        snprintf(msg, size, "the run diverged %.9g s after the start: %s (last good state x = %.6g m, y = %.6g m, "
                 "tilt_x = %.6g rad, tilt_y = %.6g rad; operating clearances %.6g m and %.6g m). A larger solver_step "
                 "than the dynamics allow, or an excessive load or unbalance, causes this.", t_fail, why, s[0], s[1],
                 s[4], s[5], m->rotor.bearing[0].clearance, m->rotor.bearing[1].clearance);
        return 1;
    }
    m->speed = V(omega) + V(alpha) * h;
    for (int i = 0; i < 2; i++)
        rb_interval_outputs(inst, &BEARINGS[i], &m->run[i], refs[i][0], refs[i][1], V(omega), V(alpha), h,
                            V(accumulate_interval) != 0.0);
    rotor_friction(inst);
    update_outputs(inst, loads);
    rb_warn_minimum_load(inst, &BEARINGS[0], &m->run[0], "bearing_a: ");
    rb_warn_minimum_load(inst, &BEARINGS[1], &m->run[1], "bearing_b: ");
    rb_warn_fit_lost(inst, &BEARINGS[0], &m->run[0], "bearing_a: ");
    rb_warn_fit_lost(inst, &BEARINGS[1], &m->run[1], "bearing_b: ");
    return 0;
}

int model_inputs_changed(Instance *inst, char *msg, size_t size) {
    (void)inst; (void)msg; (void)size;
    return 0;    /* no feedthrough: the outputs describe the last communication point */
}

/* the checks of rotorbearing/two_bearing/fmu_run.py's restore, in its order (the parameters' ranges are checked
 * before) */
int model_restored(Instance *inst, char *msg, size_t size) {
    ModelData *m = &inst->d.model;
    if (!m->initialized) {
        memset(m, 0, sizeof *m);       /* nothing of it is used before initialization */
        return 0;
    }
    if (check_parameters(inst, msg, size) != 0) return 1;
    /* the operating clearances of the last step */
    double clearances[2] = {m->rotor.bearing[0].clearance, m->rotor.bearing[1].clearance};
    set_up_rotor(inst);                /* from the restored parameters, never from the bytes */
    if (rb_restored_progress(m->state, TB_STATE_SIZE, m->rotor.limit, m->solver_steps, m->speed, m->extra_time, msg,
                             size) != 0)
        return 1;
    for (int i = 0; i < 2; i++) {      /* nor one whose bearing stations are beyond it */
        double z = m->rotor.position[i], xs = m->state[0] + z * m->state[5], ys = m->state[1] - z * m->state[4];
        if (!(fabs(xs) < m->rotor.limit && fabs(ys) < m->rotor.limit)) {
            snprintf(msg, size, "the state vector is not valid");
            return 1;
        }
    }
    for (int i = 0; i < 2; i++) {
        rb_reset_stats(m->run[i].stats);
        if (rb_restored_totals(&m->run[i], msg, size) != 0) return 1;
    }
    if (!(isfinite(clearances[0]) && isfinite(clearances[1]))) {
        snprintf(msg, size, "the state's operating clearances are not valid");
        return 1;
    }
    if (!(isfinite(m->run[0].viscosity) && isfinite(m->run[1].viscosity))) {
        snprintf(msg, size, "the state's viscosities are not valid");
        return 1;
    }
    for (int i = 0; i < 2; i++)
        if (rb_restored_conditions(inst, &BEARINGS[i], &m->rotor.bearing[i], &m->run[i], clearances[i], msg, size))
            return 1;
    for (int i = 0; i < 2; i++)
        if (rb_restored_interval(&m->run[i], msg, size) != 0) return 1;
    return 0;
}

long model_array(Instance *inst, unsigned int vr, double *values) {
    for (int i = 0; i < 2; i++) {
        if (vr != BALL_LOADS[i]) continue;
        ModelData *m = &inst->d.model;
        long n = (long)VALUE(inst, BEARINGS[i].n_balls);
        if (values) {
            if (m->initialized)
                tb_station_ball_loads(m->state, &m->rotor, i, values);
            else
                for (long j = 0; j < n; j++) values[j] = 0.0;
        }
        return n;
    }
    return -1;
}
