/* See drive.h.  Written to evaluate exactly as rotorbearing/drive/ does (the same expressions in the
 * same order, IEEE double without fused multiply-adds, the C library's tanh, hypot and atan2). */
#include "drive.h"

#include <math.h>

/* -- the drive --------------------------------------------------------------- */
#define OMEGA_SMOOTH 1.0

double motor_speed_reference(double t, const double *mp) {
    if (mp[MP_RAMP_TIME] <= 0.0) return mp[MP_SPEED];
    if (t <= mp[MP_RAMP_START]) return mp[MP_SPEED_START];
    if (t >= mp[MP_RAMP_START] + mp[MP_RAMP_TIME]) return mp[MP_SPEED_END];
    return mp[MP_SPEED_START] + (mp[MP_SPEED_END] - mp[MP_SPEED_START]) * (t - mp[MP_RAMP_START]) / mp[MP_RAMP_TIME];
}

double motor_load_torque(double omega, const double *mp) {
    return mp[MP_T0] * tanh(omega / OMEGA_SMOOTH) + mp[MP_K_LOAD] * omega * fabs(omega);
}

void motor_drive(double t, double omega, double integral, const double *mp, int use_command, double command,
                 double bearing_torque, double *d_omega, double *d_integral, double *torque) {
    double reference = use_command ? command : motor_speed_reference(t, mp);
    double error = reference - omega;
    double demand = mp[MP_KP] * error + mp[MP_KI] * integral;
    /* min(max(demand, -T_max), T_max) as Python evaluates it (the first
     * argument wins a tie) */
    double lower = -mp[MP_T_MAX] > demand ? -mp[MP_T_MAX] : demand;
    double applied = mp[MP_T_MAX] < lower ? mp[MP_T_MAX] : lower;
    int saturated = (demand > mp[MP_T_MAX] && error > 0.0) || (demand < -mp[MP_T_MAX] && error < 0.0);
    *d_integral = saturated ? 0.0 : error;
    double resisting = motor_load_torque(omega, mp) + bearing_torque * tanh(omega / OMEGA_SMOOTH);
    *d_omega = (applied - resisting) / mp[MP_J];
    *torque = applied;
}

void motor_advance(double *s, double t0, int64_t n_steps, double h, double h_last, const double *mp,
                   int use_command, double command, double bearing_torque) {
    double omega = s[0], phi = s[1], integral = s[2];
    int64_t n_total = n_steps + (h_last > 0.0 ? 1 : 0);
    for (int64_t k = 0; k < n_total; k++) {
        double step = k < n_steps ? h : h_last;
        double t = t0 + (double)k * h;
        double hh = 0.5 * step;
        double a1, i1, a2, i2, a3, i3, a4, i4, torque;
        motor_drive(t, omega, integral, mp, use_command, command, bearing_torque, &a1, &i1, &torque);
        double w2 = omega + hh * a1;
        motor_drive(t + hh, w2, integral + hh * i1, mp, use_command, command, bearing_torque, &a2, &i2, &torque);
        double w3 = omega + hh * a2;
        motor_drive(t + hh, w3, integral + hh * i2, mp, use_command, command, bearing_torque, &a3, &i3, &torque);
        double w4 = omega + step * a3;
        motor_drive(t + step, w4, integral + step * i3, mp, use_command, command, bearing_torque, &a4, &i4,
                    &torque);
        double sixth = step / 6.0;
        phi += sixth * (omega + 2.0 * (w2 + w3) + w4);
        integral += sixth * (i1 + 2.0 * (i2 + i3) + i4);
        omega += sixth * (a1 + 2.0 * (a2 + a3) + a4);
    }
    s[0] = omega; s[1] = phi; s[2] = integral;
}

/* -- the unbalance ------------------------------------------------------------- */
void unbalance_rotor_frame_force(double unbalance, double phase, double omega, double alpha,
                                 double *amplitude, double *direction) {
    double along = unbalance * omega * omega, ahead = -unbalance * alpha;
    *amplitude = hypot(along, ahead);
    *direction = phase + atan2(ahead, along);
}

void unbalance_to_fixed_frame(double amplitude, double direction, double rotor_angle, double *fx, double *fy) {
    *fx = amplitude * cos(rotor_angle + direction);
    *fy = amplitude * sin(rotor_angle + direction);
}
