/* MotorLoad: the e-compressor drive (inertia, PI speed loop, load torque);
 * the same adapter as fmu_src/MotorLoad.py over rotorbearing/drive/motor.py. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "instance.h"
#include "model.h"

#define V(name) VALUE(inst, VR_##name)
/* rotorbearing/drive/motor.py's DIVERGED_SPEED: beyond it [rad/s] the run stops as diverged */
#define DIVERGED_SPEED 1e6
/* motor.py's MIN_INTEGRAL_GAIN [N.m]: the integral starts at the load torque over the gain */
#define MIN_INTEGRAL_GAIN 1e-6

static int check_parameters(Instance *inst, char *msg, size_t size) {
    if (V(speed_integral_gain) > 0.0 && V(speed_integral_gain) < MIN_INTEGRAL_GAIN) {
        char ki[64];
        format_value(ki, sizeof ki, V(speed_integral_gain));
        snprintf(msg, size, "speed_integral_gain = %s is not allowed: must be 0 or at least %g [N.m] (the integral "
                 "starts at the load torque over it)", ki, MIN_INTEGRAL_GAIN);
        return 1;
    }
    /* the speed loop's fastest pole, Kp/J, must be resolved by the fixed RK4 step */
    double fast = V(speed_gain) / V(inertia) * V(solver_step);
    if (fast > 2.0) {
        char kp[64], j[64], h[64];
        format_value(kp, sizeof kp, V(speed_gain));
        format_value(j, sizeof j, V(inertia));
        format_value(h, sizeof h, V(solver_step));
        snprintf(msg, size, "speed_gain = %s is not allowed with inertia = %s and solver_step = %s: "
                 "speed_gain/inertia*solver_step = %.3g must stay below 2 (the speed loop would be unstable in RK4)",
                 kp, j, h, fast);
        return 1;
    }
    return 0;
}

static void set_up(Instance *inst) {
    ModelData *m = &inst->d.model;
    double *mp = m->mp;
    mp[MP_J] = V(inertia);
    mp[MP_T0] = V(load_torque_constant);
    mp[MP_K_LOAD] = V(load_torque_coefficient);
    mp[MP_T_MAX] = V(torque_limit);
    mp[MP_KP] = V(speed_gain);
    mp[MP_KI] = V(speed_integral_gain);
    mp[MP_SPEED] = V(speed_rpm) * RB_RPM;
    mp[MP_SPEED_START] = V(speed_start_rpm) * RB_RPM;
    mp[MP_SPEED_END] = V(speed_end_rpm) * RB_RPM;
    mp[MP_RAMP_START] = V(ramp_start);
    mp[MP_RAMP_TIME] = V(ramp_time);
    m->use_command = V(use_speed_command) != 0.0;
}

static void update_outputs(Instance *inst, double t) {
    ModelData *m = &inst->d.model;
    double alpha, d_integral, torque;
    motor_drive(t, m->state[0], m->state[2], m->mp, m->use_command, V(speed_command), V(bearing_torque), &alpha,
                &d_integral, &torque);
    V(omega) = m->state[0];
    V(rotor_angle) = m->state[1];
    V(alpha) = alpha;
    V(torque) = torque;
    V(load_torque) = motor_load_torque(m->state[0], m->mp);
    V(speed_rpm_out) = m->state[0] / RB_RPM;
}

int model_initialize(Instance *inst, char *msg, size_t size) {
    ModelData *m = &inst->d.model;
    if (check_parameters(inst, msg, size) != 0) return 1;
    memset(m, 0, sizeof *m);
    set_up(inst);
    double t = instance_time(inst);
    double omega0 = m->use_command ? V(speed_command) : motor_speed_reference(t, m->mp);
    /* start in equilibrium: the integral already supplies the load torque */
    double ki = V(speed_integral_gain);
    m->state[0] = omega0;
    m->state[1] = 0.0;
    m->state[2] = ki > 0.0 ? motor_load_torque(omega0, m->mp) / ki : 0.0;
    m->initialized = 1;
    update_outputs(inst, t);
    return 0;
}

int model_check_step(Instance *inst, double h, char *msg, size_t size) {
    return step_count_problem(h, V(solver_step), V(max_solver_steps_per_step), msg, size);
}

int model_step(Instance *inst, double h, char *msg, size_t size) {
    ModelData *m = &inst->d.model;
    double t0 = instance_time(inst), rest;
    int64_t n_steps;
    rb_split_duration(h, V(solver_step), &n_steps, &rest);
    motor_advance(m->state, t0, n_steps, V(solver_step), rest, m->mp, m->use_command, V(speed_command),
                  V(bearing_torque));
    double omega = m->state[0];
    if (!(isfinite(omega) && isfinite(m->state[1]) && isfinite(m->state[2])) || fabs(omega) > DIVERGED_SPEED) {
        char text[64], step[64];
        format_value(text, sizeof text, omega);
        format_value(step, sizeof step, V(solver_step));
        snprintf(msg, size, "the drive diverged (speed %s rad/s): the speed loop or the load is too stiff for "
                 "solver_step = %s s (see speed_gain, speed_integral_gain, inertia, load_torque_coefficient)",
                 text, step);
        return 1;
    }
    update_outputs(inst, t0 + h);
    return 0;
}

int model_inputs_changed(Instance *inst, char *msg, size_t size) {
    (void)inst; (void)msg; (void)size;
    return 0;
}

/* the checks of MotorLoad.py's _restore_model_state (the parameters' ranges are checked before) */
int model_restored(Instance *inst, char *msg, size_t size) {
    ModelData *m = &inst->d.model;
    if (!m->initialized) {
        memset(m, 0, sizeof *m);       /* nothing of it is used before initialization */
        return 0;
    }
    if (check_parameters(inst, msg, size) != 0) return 1;
    set_up(inst);
    int valid = fabs(m->state[0]) <= DIVERGED_SPEED;
    for (int i = 0; i < 3; i++) valid = valid && isfinite(m->state[i]);
    if (!valid) { snprintf(msg, size, "the drive's state is not valid"); return 1; }
    return 0;
}

long model_array(Instance *inst, unsigned int vr, double *values) {
    (void)inst; (void)vr; (void)values;
    return -1;
}
