/* The e-compressor's drive and the rotor's unbalance, the same arithmetic as rotorbearing/drive/motor.py
 * and unbalance.py; the native MotorLoad and Unbalance models step them, TwoBearingRotor's kernel
 * takes the unbalance's force. */
#ifndef ROTORBEARING_DRIVE_H
#define ROTORBEARING_DRIVE_H

#include <stdint.h>

/* -- the drive (rotorbearing/drive/motor.py) ------------------------------------ */
enum { MP_J, MP_T0, MP_K_LOAD, MP_T_MAX, MP_KP, MP_KI, MP_SPEED, MP_SPEED_START, MP_SPEED_END,
       MP_RAMP_START, MP_RAMP_TIME, MP_SIZE };

double motor_speed_reference(double t, const double *mp);
double motor_load_torque(double omega, const double *mp);
void motor_drive(double t, double omega, double integral, const double *mp, int use_command, double command,
                 double bearing_torque, double *d_omega, double *d_integral, double *torque);
void motor_advance(double *s, double t0, int64_t n_steps, double h, double h_last, const double *mp,
                   int use_command, double command, double bearing_torque);

/* -- the unbalance (rotorbearing/drive/unbalance.py) ------------------------------ */
void unbalance_rotor_frame_force(double unbalance, double phase, double omega, double alpha,
                                 double *amplitude, double *direction);
void unbalance_to_fixed_frame(double amplitude, double direction, double rotor_angle, double *fx, double *fy);

#endif
