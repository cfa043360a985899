/* See interval_outputs.h. */
#include "interval_outputs.h"

#include <math.h>
#include <stdio.h>

#include "instance.h"

#define P(name) VALUE(inst, r->name)

/* interval._kappa: nu / nu1 at the speed [rad/s], 0 at standstill */
static double kappa(double viscosity, double speed, double pitch_diameter) {
    if (!(speed > 0.0)) return 0.0;
    return viscosity / rb_rated_viscosity(speed * 60.0 / (2.0 * RB_PI), pitch_diameter);
}

/* ratings.minimum_load at the speed [rad/s] */
static double minimum_load(double speed, double viscosity, double pitch_diameter) {
    return rb_minimum_load(viscosity, speed * 60.0 / (2.0 * RB_PI), pitch_diameter);
}

/* interval._minimum_load_ratio, of the minimum load */
static double minimum_load_ratio(double radial_load, double minimum) {
    if (!(minimum > 0.0)) return 1e12;
    double ratio = radial_load / minimum;
    return ratio < 1e12 ? ratio : 1e12;
}

#define OUT(k) VALUE(inst, r->interval[k])

void rb_initial_outputs(Instance *inst, const RbBearingRefs *r, RbBearingRun *run, double x, double y, double load,
                        double radial_load, double omega) {
    /* interval.initial_outputs: the state itself, nothing spread yet */
    OUT(RB_OUT_X_MEAN) = x;
    OUT(RB_OUT_Y_MEAN) = y;
    OUT(RB_OUT_X_P2P) = OUT(RB_OUT_Y_P2P) = OUT(RB_OUT_DISPLACEMENT_RMS) = OUT(RB_OUT_ACCELERATION_RMS) = 0.0;
    OUT(RB_OUT_MAX_BALL_LOAD_PEAK) = load;
    OUT(RB_OUT_MAX_CONTACT_PRESSURE) = run->pressure * pow(load, 1.0 / 3.0);
    OUT(RB_OUT_FRICTION_TORQUE) = OUT(RB_OUT_POWER_LOSS) = OUT(RB_OUT_ENERGY_LOSS) = 0.0;
    OUT(RB_OUT_L10_LIFE) = RB_UNLOADED_LIFE_H;
    OUT(RB_OUT_FRICTION_TORQUE_STEP) = 0.0;
    /* interval.initial_envelope_outputs */
    double speed = fabs(omega);
    double film = rb_film_thickness(load, omega, run->viscosity, &run->film);
    double k = kappa(run->viscosity, speed, run->pitch_diameter);
    OUT(RB_OUT_FILM_THICKNESS) = film;
    OUT(RB_OUT_LAMBDA_RATIO) = film / P(surface_roughness);
    OUT(RB_OUT_VISCOSITY_RATIO) = k;
    OUT(RB_OUT_LIFE_MODIFICATION_FACTOR) = rb_life_modification_factor(k, P(contamination_factor), run->fatigue_limit,
                                                                       radial_load);
    OUT(RB_OUT_L10M_LIFE) = RB_UNLOADED_LIFE_H;
    OUT(RB_OUT_MINIMUM_LOAD_RATIO) = minimum_load_ratio(radial_load,
                                                        minimum_load(speed, run->viscosity, run->pitch_diameter));
    OUT(RB_OUT_L10R_LIFE) = OUT(RB_OUT_L10RM_LIFE) = RB_UNLOADED_LIFE_H;
}

/* of the speed omega + alpha*t over a step of duration and the viscosity: the viscous friction's
 * torque and power by Simpson's rule (interval.interval_outputs' m0, p0), the film's speed factor at
 * the step's slowest speed (interval.envelope_outputs) */
static const double *speed_terms(Instance *inst, const RbBearingRefs *r, RbBearingRun *run, double omega,
                                 double alpha, double duration) {
    double key[4] = {omega, alpha, duration, run->viscosity};
    double *out = run->friction.value;
    if (rb_kept(&run->friction, key, 4)) return out;
    double speeds[3] = {omega, omega + 0.5 * alpha * duration, omega + alpha * duration}, viscous[3];
    for (int i = 0; i < 3; i++)
        viscous[i] = rb_viscous_torque(speeds[i], run->viscosity, run->pitch_diameter, P(viscous_friction_factor));
    out[0] = (viscous[0] + 4.0 * viscous[1] + viscous[2]) / 6.0;
    out[1] = (viscous[0] * fabs(speeds[0]) + 4.0 * viscous[1] * fabs(speeds[1]) + viscous[2] * fabs(speeds[2])) / 6.0;
    double end = speeds[2];
    double slowest = omega * end <= 0.0 ? 0.0 : (fabs(end) < fabs(omega) ? fabs(end) : fabs(omega));
    out[2] = rb_film_speed_factor(slowest, run->viscosity, &run->film);
    return out;
}

/* of the interval's mean speed and the viscosity: kappa, a_ISO's lubrication term, F_rm */
static const double *mean_speed_terms(RbBearingRun *run, double mean_speed) {
    double key[2] = {mean_speed, run->viscosity};
    double *out = run->at_mean_speed.value;
    if (rb_kept(&run->at_mean_speed, key, 2)) return out;
    out[0] = kappa(run->viscosity, mean_speed, run->pitch_diameter);
    out[1] = rb_life_film_term(out[0]);
    out[2] = minimum_load(mean_speed, run->viscosity, run->pitch_diameter);
    return out;
}

/* a_ISO^(10/9), kept with a_ISO: it changes seldom (50, its cap, over most of a light load's run) */
static double outer_life_factor(RbBearingRun *run, double a_iso) {
    double *out = run->outer_a_iso.value;
    if (rb_kept(&run->outer_a_iso, &a_iso, 1)) return out[0];
    out[0] = pow(a_iso, RB_RACES_EXPONENT);
    return out[0];
}

static double positive(double value) { return value > 0.0 ? value : 0.0; }

/* interval._kappa_and_life_factor: kappa and a_ISO of the statistics st, at their mean speed and cube mean load
 * per revolution (at_mean: the mean speed's terms) */
static double life_factor(Instance *inst, const RbBearingRefs *r, RbBearingRun *run, const double *st,
                          const double *at_mean) {
    double equivalent = st[RB_ST_SPEED] > 0.0 ? pow(st[RB_ST_FR3_SPEED] / st[RB_ST_SPEED], 1.0 / 3.0) : 0.0;
    return rb_life_modification_factor_at(at_mean[1], P(contamination_factor), run->fatigue_limit, equivalent);
}

/* interval.merge_interval: one step's statistics st (about (x_ref, y_ref)), its viscous torque m0 and power p0,
 * its slowest speed and duration into the interval accumulator g: copied when the step starts an interval, else
 * merged, the displacements' sums moved to the interval's reference */
static void merge_interval(double *g, const double *st, double x_ref, double y_ref, double m0, double p0,
                           double slowest, double duration, int continues) {
    if (!continues || g[RB_I_STEPS] == 0.0) {
        for (int k = 0; k < RB_STATS_SIZE; k++) g[k] = st[k];
        g[RB_I_X_REF] = x_ref;
        g[RB_I_Y_REF] = y_ref;
        g[RB_I_VISCOUS_TORQUE] = m0;
        g[RB_I_VISCOUS_POWER] = p0;
        g[RB_I_SLOWEST] = slowest;
        g[RB_I_DURATION] = duration;
        g[RB_I_STEPS] = 1.0;
        return;
    }
    static const int added[] = {RB_ST_WEIGHT, RB_ST_AX, RB_ST_AY, RB_ST_AXX, RB_ST_AYY, RB_ST_FR15, RB_ST_FR15_SPEED,
                                RB_ST_FR3_SPEED, RB_ST_SPEED, RB_ST_FR, RB_ST_INNER_DAMAGE, RB_ST_OUTER_DAMAGE};
    double sx = x_ref - g[RB_I_X_REF], sy = y_ref - g[RB_I_Y_REF], w = st[RB_ST_WEIGHT];
    g[RB_ST_XX] += st[RB_ST_XX] + 2.0 * sx * st[RB_ST_X] + w * sx * sx;
    g[RB_ST_YY] += st[RB_ST_YY] + 2.0 * sy * st[RB_ST_Y] + w * sy * sy;
    g[RB_ST_X] += st[RB_ST_X] + w * sx;
    g[RB_ST_Y] += st[RB_ST_Y] + w * sy;
    g[RB_ST_X_MIN] = fmin(g[RB_ST_X_MIN], st[RB_ST_X_MIN] + sx);
    g[RB_ST_X_MAX] = fmax(g[RB_ST_X_MAX], st[RB_ST_X_MAX] + sx);
    g[RB_ST_Y_MIN] = fmin(g[RB_ST_Y_MIN], st[RB_ST_Y_MIN] + sy);
    g[RB_ST_Y_MAX] = fmax(g[RB_ST_Y_MAX], st[RB_ST_Y_MAX] + sy);
    g[RB_ST_LOAD_PEAK] = fmax(g[RB_ST_LOAD_PEAK], st[RB_ST_LOAD_PEAK]);
    for (size_t i = 0; i < sizeof added / sizeof added[0]; i++) g[added[i]] += st[added[i]];
    double before = g[RB_I_DURATION], total = before + duration;
    g[RB_I_VISCOUS_TORQUE] = (g[RB_I_VISCOUS_TORQUE] * before + m0 * duration) / total;
    g[RB_I_VISCOUS_POWER] = (g[RB_I_VISCOUS_POWER] * before + p0 * duration) / total;
    g[RB_I_SLOWEST] = fmin(g[RB_I_SLOWEST], slowest);
    g[RB_I_DURATION] = total;
    g[RB_I_STEPS] += 1.0;
}

void rb_interval_outputs(Instance *inst, const RbBearingRefs *r, RbBearingRun *run, double x_ref, double y_ref,
                         double omega, double alpha, double duration, int continues) {
    const double *st = run->stats;
    double *g = run->interval;
    double w = st[RB_ST_WEIGHT];
    if (w == 0.0) {    /* no solver step in the step: the outputs keep their last values */
        if (!continues) g[RB_I_STEPS] = 0.0;
        return;
    }
    /* interval.write_interval, operation for operation: the run's totals of this step */
    const double *terms = speed_terms(inst, r, run, omega, alpha, duration);
    double m0 = terms[0], p0 = terms[1];
    double torque = m0 + run->load_friction * st[RB_ST_FR15] / w;
    double power = p0 + run->load_friction * st[RB_ST_FR15_SPEED] / w;
    run->energy += power * duration;
    run->cube_load_revolutions += st[RB_ST_FR3_SPEED];
    run->revolutions += st[RB_ST_SPEED];
    run->duration += w;
    run->inner_damage += st[RB_ST_INNER_DAMAGE];
    run->outer_damage += st[RB_ST_OUTER_DAMAGE];
    double end = omega + alpha * duration;
    double slowest = omega * end <= 0.0 ? 0.0 : (fabs(end) < fabs(omega) ? fabs(end) : fabs(omega));
    merge_interval(g, st, x_ref, y_ref, m0, p0, slowest, duration, continues);
    /* and the outputs of the interval gathered in g */
    double wg = g[RB_ST_WEIGHT];
    double mx = g[RB_ST_X] / wg, my = g[RB_ST_Y] / wg;
    double var = positive(g[RB_ST_XX] / wg - mx * mx) + positive(g[RB_ST_YY] / wg - my * my);
    double mean_ax = g[RB_ST_AX] / wg, mean_ay = g[RB_ST_AY] / wg;
    double var_a = positive(g[RB_ST_AXX] / wg - mean_ax * mean_ax) + positive(g[RB_ST_AYY] / wg - mean_ay * mean_ay);
    double peak = g[RB_ST_LOAD_PEAK];
    OUT(RB_OUT_X_MEAN) = g[RB_I_X_REF] + mx;
    OUT(RB_OUT_Y_MEAN) = g[RB_I_Y_REF] + my;
    OUT(RB_OUT_X_P2P) = g[RB_ST_X_MAX] - g[RB_ST_X_MIN];
    OUT(RB_OUT_Y_P2P) = g[RB_ST_Y_MAX] - g[RB_ST_Y_MIN];
    OUT(RB_OUT_DISPLACEMENT_RMS) = sqrt(var);
    OUT(RB_OUT_ACCELERATION_RMS) = sqrt(var_a);
    OUT(RB_OUT_MAX_BALL_LOAD_PEAK) = peak;
    OUT(RB_OUT_MAX_CONTACT_PRESSURE) = run->pressure * pow(peak, 1.0 / 3.0);
    OUT(RB_OUT_FRICTION_TORQUE) = g[RB_I_VISCOUS_TORQUE] + run->load_friction * g[RB_ST_FR15] / wg;
    OUT(RB_OUT_POWER_LOSS) = g[RB_I_VISCOUS_POWER] + run->load_friction * g[RB_ST_FR15_SPEED] / wg;
    OUT(RB_OUT_ENERGY_LOSS) = run->energy;
    OUT(RB_OUT_L10_LIFE) = rb_life_from_history(run->dynamic_rating, run->cube_load_revolutions, run->revolutions,
                                                run->duration);
    OUT(RB_OUT_FRICTION_TORQUE_STEP) = torque;    /* the step's own: what a drive coupled at this step takes */
    /* interval.write_envelope, operation for operation: this step's a_ISO into the modified damage */
    const double *at_mean = mean_speed_terms(run, st[RB_ST_SPEED] / w);
    double kappa = at_mean[0];
    double a_iso = life_factor(inst, r, run, st, at_mean);
    run->modified_damage += st[RB_ST_FR3_SPEED] / a_iso;
    run->modified_inner_damage += st[RB_ST_INNER_DAMAGE] / a_iso;
    run->modified_outer_damage += st[RB_ST_OUTER_DAMAGE] / outer_life_factor(run, a_iso);
    if (g[RB_I_STEPS] > 1.0) {    /* the interval's own, over all its steps */
        at_mean = mean_speed_terms(run, g[RB_ST_SPEED] / wg);
        kappa = at_mean[0];
        a_iso = life_factor(inst, r, run, g, at_mean);
    }
    double factor = g[RB_I_STEPS] > 1.0 ? rb_film_speed_factor(g[RB_I_SLOWEST], run->viscosity, &run->film) : terms[2];
    double film = rb_film_thickness_at(peak, factor, &run->film);
    OUT(RB_OUT_FILM_THICKNESS) = film;
    OUT(RB_OUT_LAMBDA_RATIO) = film / P(surface_roughness);
    OUT(RB_OUT_VISCOSITY_RATIO) = kappa;
    OUT(RB_OUT_LIFE_MODIFICATION_FACTOR) = a_iso;
    OUT(RB_OUT_L10M_LIFE) = rb_modified_life_from_history(run->damage_capacity, run->modified_damage, run->duration);
    OUT(RB_OUT_MINIMUM_LOAD_RATIO) = minimum_load_ratio(g[RB_ST_FR] / wg, at_mean[2]);
    OUT(RB_OUT_L10R_LIFE) = rb_reference_life_from_history(run->inner_damage, run->outer_damage, run->revolutions,
                                                           run->duration, run->inner_capacity, run->outer_capacity);
    OUT(RB_OUT_L10RM_LIFE) = rb_reference_life_from_history(run->modified_inner_damage, run->modified_outer_damage,
                                                            run->revolutions, run->duration, run->inner_capacity,
                                                            run->outer_capacity);
}

void rb_warn_minimum_load(Instance *inst, const RbBearingRefs *r, RbBearingRun *run, const char *prefix) {
    double ratio = OUT(RB_OUT_MINIMUM_LOAD_RATIO);
    /* interval_outputs.minimum_load_warning_due: on an interval that began after the start transient settled */
    double began = run->duration - run->interval[RB_ST_WEIGHT];
    if (!(ratio < 1.0) || run->warned_minimum_load != 0.0 || !(began >= run->settling_time)) return;
    run->warned_minimum_load = 1.0;
    if (!inst->log || !inst->logging_on) return;
    char message[MESSAGE_SIZE];
    snprintf(message, sizeof message, "%sminimum_load_ratio = %.3g: the radial load is below the bearing's minimum "
             "load F_rm (SKF: 0.025 (nu n/1000)^(2/3) (d_m/100)^2 kN); the balls risk skidding, where the no-slip "
             "kinematics and the rating lives lose their meaning (this warning is given once per run)", prefix, ratio);
    inst->log(inst, STATUS_WARNING, "logStatusWarning", message);
}


void rb_warn_axial_load(Instance *inst, RbBearingRun *run, double axial_force) {
    double limit = RB_AXIAL_LIMIT * run->static_rating;
    double began = run->duration - run->interval[RB_ST_WEIGHT];
    if (!(fabs(axial_force) > limit) || run->warned_axial_load != 0.0 || !(began >= run->settling_time)) return;
    run->warned_axial_load = 1.0;
    if (!inst->log || !inst->logging_on) return;
    char message[MESSAGE_SIZE];
    snprintf(message, sizeof message, "bearing_force_z = %.4g N: the axial load is above %g C0 = %.4g N, the limit of "
             "a light-series deep-groove ball bearing such as the 6002; the balls ride up the groove's shoulder, where "
             "the contact and the lives lose their meaning (this warning is given once per run)", axial_force,
             RB_AXIAL_LIMIT, limit);
    inst->log(inst, STATUS_WARNING, "logStatusWarning", message);
}


void rb_warn_fit_lost(Instance *inst, const RbBearingRefs *r, RbBearingRun *run, const char *prefix) {
    if (!(P(housing_fit_interference) > 0.0 && run->fits.housing_interference <= 0.0) || run->warned_fit_lost != 0.0)
        return;
    run->warned_fit_lost = 1.0;
    if (!inst->log || !inst->logging_on) return;
    RbClearanceParameters cp = {0};
    cp.reference_temperature = P(reference_temperature);
    cp.thermal_expansion = P(thermal_expansion);
    cp.outside_diameter = P(outside_diameter);
    cp.housing_fit_interference = P(housing_fit_interference);
    cp.housing_thermal_expansion = P(housing_thermal_expansion);
    char message[MESSAGE_SIZE];
    snprintf(message, sizeof message, "%shousing_fit_pressure = 0: the outer ring's fit in the housing is lost at "
             "outer_ring_temperature = %.5g K (the housing, expanding by housing_thermal_expansion, lets go of "
             "housing_fit_interference = %.4g m at %.5g K); the ring may creep in its seat (this warning is given once "
             "per run)", prefix, run->outer_ring_temperature, P(housing_fit_interference),
             rb_housing_fit_lost_temperature(&cp));
    inst->log(inst, STATUS_WARNING, "logStatusWarning", message);
}
