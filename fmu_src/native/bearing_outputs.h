/* One ball bearing in a native model: its parameters' relations, the kernel's bearing from them, its operating
 * clearance and viscosity from its envelope inputs, and its outputs of each communication interval, the
 * same arithmetic, operation for operation, as rotorbearing/bearing/interval_outputs.py.  Shared by the models with a
 * bearing (rotor_bearing.c: one; two_bearing.c: two, their variables prefixed), which name the bearing's
 * variables by an RbBearingRefs. */
#ifndef ROTORBEARING_BEARING_OUTPUTS_H
#define ROTORBEARING_BEARING_OUTPUTS_H

#include <stddef.h>
#include <stdint.h>

#include "envelope.h"
#include "kernel.h"

struct Instance;

/* interval.OUTPUTS, then interval.ENVELOPE_OUTPUTS */
enum { RB_OUT_X_MEAN, RB_OUT_Y_MEAN, RB_OUT_X_P2P, RB_OUT_Y_P2P, RB_OUT_DISPLACEMENT_RMS, RB_OUT_ACCELERATION_RMS,
       RB_OUT_MAX_BALL_LOAD_PEAK, RB_OUT_MAX_CONTACT_PRESSURE, RB_OUT_FRICTION_TORQUE, RB_OUT_POWER_LOSS,
       RB_OUT_ENERGY_LOSS, RB_OUT_L10_LIFE, RB_OUT_FILM_THICKNESS, RB_OUT_LAMBDA_RATIO, RB_OUT_VISCOSITY_RATIO,
       RB_OUT_LIFE_MODIFICATION_FACTOR, RB_OUT_L10M_LIFE, RB_OUT_MINIMUM_LOAD_RATIO, RB_INTERVAL_OUTPUTS };

/* the value references of one bearing's variables in the model's table */
typedef struct {
    /* parameters */
    unsigned int damping, contact_stiffness, n_balls, inner_race_radius, outer_race_radius, ball_diameter,
        radial_clearance, lubricant_viscosity, viscous_friction_factor, dynamic_load_rating, static_load_rating,
        groove_conformity, defect_location, defect_width, defect_depth, defect_angle, outer_waviness_order,
        outer_waviness_amplitude, inner_waviness_order, inner_waviness_amplitude, reference_temperature,
        thermal_expansion, viscosity_40, viscosity_100, surface_roughness, pressure_viscosity_coefficient,
        lubricant_density, contamination_factor, fatigue_load_limit;
    /* the envelope's inputs */
    unsigned int inner_ring_temperature, outer_ring_temperature, oil_temperature, viscosity_factor;
    /* outputs and calculated parameters */
    unsigned int interval[RB_INTERVAL_OUTPUTS];
    unsigned int operating_clearance, operating_viscosity, dynamic_load_rating_used, static_load_rating_used,
        fatigue_load_limit_used;
} RbBearingRefs;

/* the RbBearingRefs of the variables named PREFIX<name> (VR_PREFIX<name> in model_config.h); PREFIX may be empty */
#define RB_BEARING_REFS(P)                                                                                           \
    {VR_##P##damping, VR_##P##contact_stiffness, VR_##P##n_balls, VR_##P##inner_race_radius,                          \
     VR_##P##outer_race_radius, VR_##P##ball_diameter, VR_##P##radial_clearance, VR_##P##lubricant_viscosity,         \
     VR_##P##viscous_friction_factor, VR_##P##dynamic_load_rating, VR_##P##static_load_rating,                        \
     VR_##P##groove_conformity, VR_##P##defect_location, VR_##P##defect_width, VR_##P##defect_depth,                  \
     VR_##P##defect_angle, VR_##P##outer_waviness_order, VR_##P##outer_waviness_amplitude,                            \
     VR_##P##inner_waviness_order, VR_##P##inner_waviness_amplitude, VR_##P##reference_temperature,                   \
     VR_##P##thermal_expansion, VR_##P##viscosity_40, VR_##P##viscosity_100, VR_##P##surface_roughness,               \
     VR_##P##pressure_viscosity_coefficient, VR_##P##lubricant_density, VR_##P##contamination_factor,                 \
     VR_##P##fatigue_load_limit, VR_##P##inner_ring_temperature, VR_##P##outer_ring_temperature,                      \
     VR_##P##oil_temperature, VR_##P##viscosity_factor,                                                              \
     {VR_##P##x_mean, VR_##P##y_mean, VR_##P##x_p2p, VR_##P##y_p2p, VR_##P##displacement_rms,                         \
      VR_##P##acceleration_rms, VR_##P##max_ball_load_peak, VR_##P##max_contact_pressure, VR_##P##friction_torque,    \
      VR_##P##power_loss, VR_##P##energy_loss, VR_##P##l10_life, VR_##P##film_thickness, VR_##P##lambda_ratio,        \
      VR_##P##viscosity_ratio, VR_##P##life_modification_factor, VR_##P##l10m_life, VR_##P##minimum_load_ratio},      \
     VR_##P##operating_clearance, VR_##P##operating_viscosity, VR_##P##dynamic_load_rating_used,                      \
     VR_##P##static_load_rating_used, VR_##P##fatigue_load_limit_used}

#define RB_KEPT_SIZE 4

/* values of a few arguments, kept with those arguments (see bearing_outputs.c's kept) */
typedef struct {
    double key[RB_KEPT_SIZE], value[RB_KEPT_SIZE];
    int valid;
} RbKept;

/* what a bearing's outputs take from its parameters, its interval statistics and its run's totals */
typedef struct {
    double stats[RB_STATS_SIZE];    /* the last interval's statistics */
    /* the interval outputs' constants, derived from the parameters */
    double pitch_diameter, pressure, load_friction;
    double dynamic_rating, static_rating, fatigue_limit;   /* N, the ones used */
    RbFilm film;
    /* the run's totals: friction energy [J], load history of the lives, the minimum-load warning given */
    double energy, cube_load_revolutions, revolutions, duration, modified_damage, warned_minimum_load;
    double viscosity;               /* m^2/s, the operating viscosity of the last step */
    double damage_capacity;         /* rb_damage_capacity of the dynamic rating used */
    /* what the outputs take from the operating point alone, kept with the arguments it came
     * from: a steady run's steps skip it (the same functions of the same arguments) */
    RbKept base_viscosity;          /* of oil_temperature, viscosity_40, viscosity_100: the curve's */
    RbKept friction;                /* of omega, alpha, step, viscosity: m0, p0, the film's speed factor */
    RbKept at_mean_speed;           /* of the mean speed, viscosity: kappa, a_ISO's film term, F_rm */
} RbBearingRun;

/* The relations between the bearing's parameters (parameters.validate, in its order): the races and the balls'
 * fit, the defect's width; then those of the operating envelope (parameters._check_envelope).  0, or 1 with
 * the message in msg. */
int rb_check_bearing_geometry(struct Instance *inst, const RbBearingRefs *r, char *msg, size_t size);
int rb_check_bearing_envelope(struct Instance *inst, const RbBearingRefs *r, char *msg, size_t size);

/* The kernel's bearing b (all but mass, unbalance and limit) and the outputs' constants in run from the
 * parameters; the ratings used into their calculated parameters. */
void rb_set_up_bearing(struct Instance *inst, const RbBearingRefs *r, RbBearing *b, RbBearingRun *run);

/* The operating clearance (into b) and viscosity (into run) from the envelope inputs, held over the next step,
 * and into their outputs. */
void rb_set_conditions(struct Instance *inst, const RbBearingRefs *r, RbBearing *b, RbBearingRun *run);

/* interval.initial_outputs: before any step, at the start displacement (x, y), the largest ball load, the
 * radial load [N] and the speed [rad/s] */
void rb_initial_outputs(struct Instance *inst, const RbBearingRefs *r, RbBearingRun *run, double x, double y,
                        double load, double radial_load, double omega);

/* interval.write_interval, then interval.write_envelope: the outputs of the interval whose statistics are in
 * run->stats, x and y about (x_ref, y_ref), over a step of duration at the speed omega + alpha*t; the
 * run's totals updated.  Nothing when the interval had no solver step. */
void rb_interval_outputs(struct Instance *inst, const RbBearingRefs *r, RbBearingRun *run, double x_ref, double y_ref,
                         double omega, double alpha, double duration);

/* interval.minimum_load_warning, once per run: logged with the prefix before the message */
void rb_warn_minimum_load(struct Instance *inst, const RbBearingRefs *r, RbBearingRun *run, const char *prefix);

/* A restored state's bearing (the checks of the pythonfmu FMUs' _restore_model_state): its totals, then its
 * kept operating clearance (put into b, whose other fields rb_set_up_bearing rebuilt) and viscosity.  0, or 1
 * with the message in msg. */
int rb_restored_totals(const RbBearingRun *run, char *msg, size_t size);
/* A restored state's progress: the state vector (n values, finite, the centre's x and y, its first two, within
 * the displacement limit, as the kernel keeps them), the step count, the speed and the time beyond whole steps. */
int rb_restored_progress(const double *state, int n, double limit, int64_t solver_steps, double speed,
                         double extra_time, char *msg, size_t size);
int rb_restored_conditions(struct Instance *inst, const RbBearingRefs *r, RbBearing *b, const RbBearingRun *run,
                           double clearance, char *msg, size_t size);

#endif
