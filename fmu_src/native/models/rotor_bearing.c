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

/* parameters.check_contact_model: the axial parameters need the three-dimensional contact, which takes no
 * surface fault and needs the clearance inside the grooves' play */
static int check_contact_model(Instance *inst, char *msg, size_t size) {
    char a[64];
    if ((int)V(contact_model) == 0) {
        const char *names[5] = {"axial_load", "axial_preload", "preload_spring_stiffness", "z_start", "vz_start"};
        double values[5] = {V(axial_load), V(axial_preload), V(preload_spring_stiffness), V(z_start), V(vz_start)};
        for (int i = 0; i < 5; i++) {
            if (values[i] != 0.0) {
                format_value(a, sizeof a, values[i]);
                snprintf(msg, size, "%s = %s is not allowed with contact_model = 0: must be 0 (the paper's radial "
                         "contact has no axial motion; set contact_model = 1)", names[i], a);
                return 1;
            }
        }
        return 0;
    }
    const char *faults[3] = {"defect_location", "outer_waviness_amplitude", "inner_waviness_amplitude"};
    double fault_values[3] = {V(defect_location), V(outer_waviness_amplitude), V(inner_waviness_amplitude)};
    for (int i = 0; i < 3; i++) {
        if (fault_values[i] != 0.0) {
            if (i == 0) snprintf(a, sizeof a, "%d", (int)fault_values[i]);
            else format_value(a, sizeof a, fault_values[i]);
            snprintf(msg, size, "%s = %s is not allowed with contact_model = 1: must be 0 (surface faults act on the "
                     "radial contact, contact_model = 0)", faults[i], a);
            return 1;
        }
    }
    double groove_distance = (rb_conformity(V(inner_groove_conformity), V(groove_conformity))
                              + rb_conformity(V(outer_groove_conformity), V(groove_conformity)) - 1.0) * V(ball_diameter);
    if (V(radial_clearance) >= groove_distance) {
        format_value(a, sizeof a, V(radial_clearance));
        snprintf(msg, size, "radial_clearance = %s is not allowed with contact_model = 1: must be smaller than the "
                 "grooves' curvature centres' distance (f_i + f_o - 1) ball_diameter = %.6g [m] (f_i, f_o the races' "
                 "groove conformities)", a, groove_distance);
        return 1;
    }
    return 0;
}

/* parameters.check_fidelity: the quasi-static equilibrium is the radial contact's, without surface faults */
static int check_fidelity(Instance *inst, char *msg, size_t size) {
    if ((int)V(fidelity) == 0) return 0;
    const char *names[4] = {"contact_model", "defect_location", "outer_waviness_amplitude", "inner_waviness_amplitude"};
    double values[4] = {V(contact_model), V(defect_location), V(outer_waviness_amplitude), V(inner_waviness_amplitude)};
    for (int i = 0; i < 4; i++) {
        if (values[i] != 0.0) {
            char a[64];
            if (i < 2) snprintf(a, sizeof a, "%d", (int)values[i]);
            else format_value(a, sizeof a, values[i]);
            snprintf(msg, size, "%s = %s is not allowed with fidelity = 1: must be 0 (the quasi-static equilibrium is "
                     "that of the radial contact without surface faults; set fidelity = 0)", names[i], a);
            return 1;
        }
    }
    return 0;
}

/* the relations between parameters (parameters.validate): the bearing's, then the rotor's */
static int check_geometry(Instance *inst, char *msg, size_t size) {
    if (rb_check_bearing_geometry(inst, &BEARING, msg, size) != 0
        || rb_check_bearing_envelope(inst, &BEARING, msg, size) != 0 || check_contact_model(inst, msg, size) != 0
        || check_fidelity(inst, msg, size) != 0)
        return 1;
    const char *names[3] = {"x_start", "y_start", "z_start"};
    double starts[3] = {V(x_start), V(y_start), V(z_start)};
    char a[64], b[64];
    for (int i = 0; i < 3; i++) {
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
    inst->d.model.run.settling_time = rb_settling_time(V(damping) / (2.0 * V(rotor_mass)));
    inst->d.model.three_dimensional = (int)V(contact_model) == 1;
    b->groove_distance = 0.0;
    b->lever = 0.0;
    if (inst->d.model.three_dimensional) {
        /* quasi_static.BearingGeometry: A = (f_i + f_o - 1) D; R_i = d_m/2 + (f_i - 1/2) D cos(alpha_0) */
        double f_i = rb_conformity(V(inner_groove_conformity), V(groove_conformity));
        double f_o = rb_conformity(V(outer_groove_conformity), V(groove_conformity));
        double d = V(ball_diameter), gamma = V(radial_clearance);
        b->groove_distance = (f_i + f_o - 1.0) * d;
        double free_angle = gamma > 0.0 ? acos(1.0 - gamma / b->groove_distance) : 0.0;
        b->lever = 0.5 * (V(inner_race_radius) + V(outer_race_radius)) + (f_i - 0.5) * d * cos(free_angle);
    }
}

/* the axial force fixed in space: model.axial_force */
static double axial_force(Instance *inst) {
    return V(axial_load) + V(axial_preload) + V(F_ext_z);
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
    if (m->three_dimensional) {
        double row[RB_RECORD_3D_SIZE], loads[RB_MAX_BALLS], angles[RB_MAX_BALLS];
        rb_record_3d(m->state, m->speed, V(alpha), &m->bearing, V(preload_spring_stiffness), V(radial_load) + V(F_ext_x),
                     V(F_ext_y), axial_force(inst), rot_a, rot_b, loads, angles, row);
        V(bearing_force_x) = row[RB_R3_FX];
        V(bearing_force_y) = row[RB_R3_FY];
        V(n_loaded_balls) = row[RB_R3_LOADED];
        V(max_ball_load) = row[RB_R3_LARGEST];
        V(ax) = row[RB_R3_AX];
        V(ay) = row[RB_R3_AY];
        V(z) = row[RB_R3_Z];
        V(vz) = row[RB_R3_VZ];
        V(az) = row[RB_R3_AZ];
        V(bearing_force_z) = row[RB_R3_FZ];
        V(bearing_moment_x) = row[RB_R3_MX];
        V(bearing_moment_y) = row[RB_R3_MY];
        V(contact_angle_min) = row[RB_R3_ANGLE_MIN];
        V(contact_angle_max) = row[RB_R3_ANGLE_MAX];
        V(f_vc) = rb_varying_compliance_frequency(m->speed, m->bearing.n_balls, V(inner_race_radius),
                                                   V(outer_race_radius));
        return;
    }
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
    if (m->three_dimensional) {
        m->state[6] = V(z_start);
        m->state[7] = V(vz_start);
    }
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
    int status = (int)V(fidelity) == 1
        ? rb_quasi_static_advance(m->state, h, V(omega), V(alpha), &m->bearing, V(radial_load) + V(F_ext_x), V(F_ext_y),
                                  rot_a, rot_b, m->run.stats)
        : m->three_dimensional
        ? rb_advance_3d(m->state, n_steps, solver_step, h_last, V(omega), V(alpha), &m->bearing,
                        V(preload_spring_stiffness), V(radial_load) + V(F_ext_x), V(F_ext_y), axial_force(inst), rot_a,
                        rot_b, m->run.stats, &done)
        : rb_advance(m->state, n_steps, solver_step, h_last, V(omega), V(alpha), &m->bearing,
                     V(radial_load) + V(F_ext_x), V(F_ext_y), rot_a, rot_b, m->run.stats, &done);
    /* the quasi-static step is taken whole or not at all: as many solver steps as its dynamic run would count */
    if ((int)V(fidelity) == 1) done = status == RB_OK ? n_steps + (h_last > 0.0 ? 1 : 0) : 0;
    double t_fail;
    if (rb_count_steps(&m->solver_steps, &m->extra_time, status, done, n_steps, h_last, solver_step, &t_fail)) {
        if (status == RB_NO_EQUILIBRIUM) {
            snprintf(msg, size, "the bearing's quasi-static equilibrium was not found in the step from %.9g s after "
                     "the start (fidelity = 1; last state x = %.6g m, y = %.6g m; operating clearance = %.6g m): set "
                     "fidelity = 0 to run the balls' dynamics", t_fail, m->state[0], m->state[1], m->bearing.clearance);
            return 1;
        }
        char why[128];
        if (status == RB_NOT_FINITE) snprintf(why, sizeof why, "the state became non-finite");
        else snprintf(why, sizeof why, "the displacement exceeded displacement_limit = %.6g m", m->bearing.limit);
        char axial[64] = "";
        if (m->three_dimensional) snprintf(axial, sizeof axial, ", z = %.6g m", m->state[6]);
        snprintf(msg, size, "the run diverged %.9g s after the start: %s (last good state x = %.6g m, y = %.6g m%s; "
                 "operating clearance = %.6g m). A larger solver_step than the dynamics allow, or an excessive load or "
                 "unbalance, causes this.", t_fail, why, m->state[0], m->state[1], axial, m->bearing.clearance);
        return 1;
    }
    m->speed = V(omega) + V(alpha) * h;
    rb_interval_outputs(inst, &BEARING, &m->run, x_ref, y_ref, V(omega), V(alpha), h, V(accumulate_interval) != 0.0);
    update_outputs(inst, rot_a, rot_b);
    rb_warn_minimum_load(inst, &BEARING, &m->run, "");
    if (m->three_dimensional) rb_warn_axial_load(inst, &m->run, V(bearing_force_z));
    rb_warn_fit_lost(inst, &BEARING, &m->run, "");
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
    if (m->three_dimensional && !(fabs(m->state[6]) < m->bearing.limit)) {
        snprintf(msg, size, "the state vector is not valid");
        return 1;
    }
    if (rb_restored_progress(m->state, m->three_dimensional ? RB_STATE_SIZE_3D : RB_STATE_SIZE, m->bearing.limit,
                             m->solver_steps, m->speed, m->extra_time, msg, size) != 0)
        return 1;
    if (rb_restored_totals(&m->run, msg, size) != 0) return 1;
    /* the operating conditions of the last step, kept (set_up_bearing put radial_clearance back) */
    if (rb_restored_conditions(inst, &BEARING, &m->bearing, &m->run, clearance, msg, size) != 0) return 1;
    return rb_restored_interval(&m->run, msg, size);
}

long model_array(Instance *inst, unsigned int vr, double *values) {
#ifdef VR_ball_loads
    if (vr == VR_ball_loads || vr == VR_contact_angles) {
        ModelData *m = &inst->d.model;
        long n = (long)V(n_balls);
        if (values) {
            if (!m->initialized) {
                for (long j = 0; j < n; j++) values[j] = 0.0;
            } else if (m->three_dimensional) {
                double loads[RB_MAX_BALLS], angles[RB_MAX_BALLS];
                rb_ball_loads_3d(m->state[0], m->state[1], m->state[6], cos(m->state[5]), sin(m->state[5]),
                                 &m->bearing, loads, angles);
                for (long j = 0; j < n; j++) values[j] = vr == VR_ball_loads ? loads[j] : angles[j];
            } else if (vr == VR_ball_loads) {
                rb_state_ball_loads(m->state, &m->bearing, values);
            } else {
                for (long j = 0; j < n; j++) values[j] = 0.0;
            }
        }
        return n;
    }
#endif
    (void)inst; (void)vr; (void)values;
    return -1;
}
