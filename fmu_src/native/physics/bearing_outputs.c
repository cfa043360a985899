/* See bearing_outputs.h. */
#include "bearing_outputs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "instance.h"

#define P(name) VALUE(inst, r->name)
/* parameters.SMALLEST_CURVE_VISCOSITY [m^2/s] */
#define RB_SMALLEST_CURVE_VISCOSITY 2e-6

int rb_check_bearing_envelope(Instance *inst, const RbBearingRefs *r, char *msg, size_t size) {
    double nu40 = P(viscosity_40), nu100 = P(viscosity_100);
    char a[64], b[64];
    if ((nu40 > 0.0) != (nu100 > 0.0)) {
        int first = nu40 > 0.0;          /* the one given is named first */
        format_value(a, sizeof a, first ? nu40 : nu100);
        format_value(b, sizeof b, first ? nu100 : nu40);
        snprintf(msg, size, "%s = %s is not allowed with %s = %s: a viscosity curve needs both (or neither, and "
                 "lubricant_viscosity holds) [m2/s]", first ? "viscosity_40" : "viscosity_100", a,
                 first ? "viscosity_100" : "viscosity_40", b);
        return 1;
    }
    if (nu40 > 0.0) {
        const char *names[2] = {"viscosity_40", "viscosity_100"};
        double values[2] = {nu40, nu100};
        for (int i = 0; i < 2; i++) {
            if (values[i] < RB_SMALLEST_CURVE_VISCOSITY) {
                format_value(a, sizeof a, values[i]);
                snprintf(msg, size, "%s = %s is not allowed: a viscosity curve's points must be at least %g [m2/s] "
                         "(ASTM D341's range)", names[i], a, RB_SMALLEST_CURVE_VISCOSITY);
                return 1;
            }
        }
        if (nu100 >= nu40) {
            format_value(a, sizeof a, nu100);
            format_value(b, sizeof b, nu40);
            snprintf(msg, size, "viscosity_100 = %s is not allowed: must be smaller than viscosity_40 = %s [m2/s] (an "
                     "oil thins as it warms)", a, b);
            return 1;
        }
    }
    double gamma = P(ball_diameter) / (2.0 * (0.5 * (P(inner_race_radius) + P(outer_race_radius))));
    const char *ratings[2] = {"dynamic_load_rating", "static_load_rating"};
    double given[2] = {P(dynamic_load_rating), P(static_load_rating)};
    for (int i = 0; i < 2; i++) {
        if (given[i] == 0.0 && !(RB_GAMMA_MIN <= gamma && gamma <= RB_GAMMA_MAX)) {
            snprintf(msg, size, "%s = 0.0 is not allowed with ball_diameter / pitch diameter = %.6g: the ratings' "
                     "tables (ISO 281, ISO 76) cover %g to %g; give the rating [N]", ratings[i], gamma, RB_GAMMA_MIN,
                     RB_GAMMA_MAX);
            return 1;
        }
    }
    return 0;
}

int rb_check_bearing_geometry(Instance *inst, const RbBearingRefs *r, char *msg, size_t size) {
    double inner = P(inner_race_radius), outer = P(outer_race_radius), ball = P(ball_diameter);
    int n = (int)P(n_balls);
    char a[64], b[64];
    if (outer <= inner) {
        format_value(a, sizeof a, outer);
        format_value(b, sizeof b, inner);
        snprintf(msg, size, "outer_race_radius = %s is not allowed: must be greater than inner_race_radius = %s [m]",
                 a, b);
        return 1;
    }
    double pitch_radius = 0.5 * (inner + outer);
    double spacing = n > 1 ? 2.0 * pitch_radius * sin(RB_PI / n) : INFINITY;
    if (ball > spacing) {
        int max_n = 1;
        for (int k = 2; k <= RB_MAX_BALLS; k++)
            if (2.0 * pitch_radius * sin(RB_PI / k) >= ball) max_n = k;
        format_value(a, sizeof a, ball);
        format_value(b, sizeof b, pitch_radius);
        snprintf(msg, size, "n_balls = %d is not allowed with ball_diameter = %s m on a pitch radius of %s m: the "
                 "balls would overlap (at most %d fit)", n, a, b, max_n);
        return 1;
    }
    if ((int)P(defect_location) != 0 && P(defect_width) >= ball) {
        format_value(a, sizeof a, P(defect_width));
        format_value(b, sizeof b, ball);
        snprintf(msg, size, "defect_width = %s is not allowed: must be smaller than ball_diameter = %s [m] (a wider "
                 "defect is no longer a localized one)", a, b);
        return 1;
    }
    return 0;
}

void rb_set_up_bearing(Instance *inst, const RbBearingRefs *r, RbBearing *b, RbBearingRun *run) {
    b->damping = P(damping);
    b->clearance = P(radial_clearance);
    b->stiffness = P(contact_stiffness);
    b->cage_ratio = rb_cage_ratio(P(inner_race_radius), P(outer_race_radius));
    b->n_balls = (int)P(n_balls);
    rb_ball_tables(b->n_balls, b->ball_cos, b->ball_sin);
    rb_set_up_fault(b, (int)P(defect_location), P(defect_width), P(defect_depth), P(defect_angle),
                    (int)P(outer_waviness_order), P(outer_waviness_amplitude), (int)P(inner_waviness_order),
                    P(inner_waviness_amplitude), P(inner_race_radius), P(outer_race_radius), P(ball_diameter));
    run->pitch_diameter = P(inner_race_radius) + P(outer_race_radius);
    run->pressure = rb_pressure_coefficient(P(ball_diameter), run->pitch_diameter, P(groove_conformity),
                                            RB_STEEL_MODULUS, RB_STEEL_POISSON);
    /* ratings.ratings_used: a given rating where positive, else from the geometry */
    double dm = run->pitch_diameter;
    run->dynamic_rating = P(dynamic_load_rating) > 0.0 ? P(dynamic_load_rating)
                                                       : rb_dynamic_load_rating(b->n_balls, P(ball_diameter), dm);
    run->static_rating = P(static_load_rating) > 0.0 ? P(static_load_rating)
                                                     : rb_static_load_rating(b->n_balls, P(ball_diameter), dm);
    run->fatigue_limit = P(fatigue_load_limit) > 0.0 ? P(fatigue_load_limit)
                                                     : rb_fatigue_load_limit(run->static_rating, dm);
    P(dynamic_load_rating_used) = run->dynamic_rating;
    P(static_load_rating_used) = run->static_rating;
    P(fatigue_load_limit_used) = run->fatigue_limit;
    run->load_friction = rb_load_torque_coefficient(run->pitch_diameter, run->static_rating);
    run->damage_capacity = rb_damage_capacity(run->dynamic_rating);
    /* what was kept derives from parameters that may have been restored */
    run->base_viscosity.valid = run->friction.valid = run->at_mean_speed.valid = 0;
    rb_film_constants(&run->film, P(ball_diameter), dm, P(groove_conformity), P(pressure_viscosity_coefficient),
                      P(lubricant_density));
}

/* Whether k holds the values of these n arguments, compared bit for bit (-0.0 and NaN too); if
 * not, it takes them and the caller computes k->value from them.  The outputs' functions of the
 * operating point are pure: computed when it moves, they are what every step would compute. */
static int kept(RbKept *k, const double *key, int n) {
    size_t size = (size_t)n * sizeof(double);
    if (k->valid && memcmp(k->key, key, size) == 0) return 1;
    memcpy(k->key, key, size);
    k->valid = 1;
    return 0;
}

void rb_set_conditions(Instance *inst, const RbBearingRefs *r, RbBearing *b, RbBearingRun *run) {
    b->clearance = rb_operating_clearance(P(radial_clearance), P(reference_temperature), P(thermal_expansion),
                                          P(inner_race_radius), P(ball_diameter), P(inner_ring_temperature),
                                          P(outer_ring_temperature));
    double base = P(lubricant_viscosity);
    if (P(viscosity_40) > 0.0 && P(viscosity_100) > 0.0) {
        double key[3] = {P(oil_temperature), P(viscosity_40), P(viscosity_100)};
        if (!kept(&run->base_viscosity, key, 3))
            run->base_viscosity.value[0] = rb_walther_viscosity(key[0], key[1], key[2]);
        base = run->base_viscosity.value[0];
    }
    run->viscosity = base * P(viscosity_factor);
    P(operating_clearance) = b->clearance;
    P(operating_viscosity) = run->viscosity;
}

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
}

/* of the speed omega + alpha*t over a step of duration and the viscosity: the viscous friction's
 * torque and power by Simpson's rule (interval.interval_outputs' m0, p0), the film's speed factor at
 * the step's slowest speed (interval.envelope_outputs) */
static const double *speed_terms(Instance *inst, const RbBearingRefs *r, RbBearingRun *run, double omega,
                                 double alpha, double duration) {
    double key[4] = {omega, alpha, duration, run->viscosity};
    double *out = run->friction.value;
    if (kept(&run->friction, key, 4)) return out;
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
    if (kept(&run->at_mean_speed, key, 2)) return out;
    out[0] = kappa(run->viscosity, mean_speed, run->pitch_diameter);
    out[1] = rb_life_film_term(out[0]);
    out[2] = minimum_load(mean_speed, run->viscosity, run->pitch_diameter);
    return out;
}

static double positive(double value) { return value > 0.0 ? value : 0.0; }

void rb_interval_outputs(Instance *inst, const RbBearingRefs *r, RbBearingRun *run, double x_ref, double y_ref,
                         double omega, double alpha, double duration) {
    const double *st = run->stats;
    double w = st[RB_ST_WEIGHT];
    if (w == 0.0) return;    /* no solver step in the interval: the outputs keep their last values */
    /* interval.write_interval, operation for operation */
    double mx = st[RB_ST_X] / w, my = st[RB_ST_Y] / w;
    double var = positive(st[RB_ST_XX] / w - mx * mx) + positive(st[RB_ST_YY] / w - my * my);
    double mean_ax = st[RB_ST_AX] / w, mean_ay = st[RB_ST_AY] / w;
    double var_a = positive(st[RB_ST_AXX] / w - mean_ax * mean_ax) + positive(st[RB_ST_AYY] / w - mean_ay * mean_ay);
    const double *terms = speed_terms(inst, r, run, omega, alpha, duration);
    double m0 = terms[0], p0 = terms[1];
    double torque = m0 + run->load_friction * st[RB_ST_FR15] / w;
    double power = p0 + run->load_friction * st[RB_ST_FR15_SPEED] / w;
    run->energy += power * duration;
    run->cube_load_revolutions += st[RB_ST_FR3_SPEED];
    run->revolutions += st[RB_ST_SPEED];
    run->duration += w;
    double peak = st[RB_ST_LOAD_PEAK];
    OUT(RB_OUT_X_MEAN) = x_ref + mx;
    OUT(RB_OUT_Y_MEAN) = y_ref + my;
    OUT(RB_OUT_X_P2P) = st[RB_ST_X_MAX] - st[RB_ST_X_MIN];
    OUT(RB_OUT_Y_P2P) = st[RB_ST_Y_MAX] - st[RB_ST_Y_MIN];
    OUT(RB_OUT_DISPLACEMENT_RMS) = sqrt(var);
    OUT(RB_OUT_ACCELERATION_RMS) = sqrt(var_a);
    OUT(RB_OUT_MAX_BALL_LOAD_PEAK) = peak;
    OUT(RB_OUT_MAX_CONTACT_PRESSURE) = run->pressure * pow(peak, 1.0 / 3.0);
    OUT(RB_OUT_FRICTION_TORQUE) = torque;
    OUT(RB_OUT_POWER_LOSS) = power;
    OUT(RB_OUT_ENERGY_LOSS) = run->energy;
    OUT(RB_OUT_L10_LIFE) = rb_life_from_history(run->dynamic_rating, run->cube_load_revolutions, run->revolutions,
                                                run->duration);
    /* interval.write_envelope, operation for operation */
    double film = rb_film_thickness_at(st[RB_ST_LOAD_PEAK], terms[2], &run->film);
    double mean_speed = st[RB_ST_SPEED] / w;
    const double *at_mean = mean_speed_terms(run, mean_speed);
    double equivalent = st[RB_ST_SPEED] > 0.0 ? pow(st[RB_ST_FR3_SPEED] / st[RB_ST_SPEED], 1.0 / 3.0) : 0.0;
    double a_iso = rb_life_modification_factor_at(at_mean[1], P(contamination_factor), run->fatigue_limit, equivalent);
    run->modified_damage += st[RB_ST_FR3_SPEED] / a_iso;
    OUT(RB_OUT_FILM_THICKNESS) = film;
    OUT(RB_OUT_LAMBDA_RATIO) = film / P(surface_roughness);
    OUT(RB_OUT_VISCOSITY_RATIO) = at_mean[0];
    OUT(RB_OUT_LIFE_MODIFICATION_FACTOR) = a_iso;
    OUT(RB_OUT_L10M_LIFE) = rb_modified_life_from_history(run->damage_capacity, run->modified_damage, run->duration);
    OUT(RB_OUT_MINIMUM_LOAD_RATIO) = minimum_load_ratio(st[RB_ST_FR] / w, at_mean[2]);
}

void rb_warn_minimum_load(Instance *inst, const RbBearingRefs *r, RbBearingRun *run, const char *prefix) {
    double ratio = OUT(RB_OUT_MINIMUM_LOAD_RATIO);
    if (!(ratio < 1.0) || run->warned_minimum_load != 0.0) return;
    run->warned_minimum_load = 1.0;
    if (!inst->log || !inst->logging_on) return;
    char message[MESSAGE_SIZE];
    snprintf(message, sizeof message, "%sminimum_load_ratio = %.3g: the radial load is below the bearing's minimum "
             "load F_rm (SKF: 0.025 (nu n/1000)^(2/3) (d_m/100)^2 kN); the balls risk skidding, where the no-slip "
             "kinematics and the rating lives lose their meaning (this warning is given once per run)", prefix, ratio);
    inst->log(inst, STATUS_WARNING, "logStatusWarning", message);
}

int rb_restored_progress(const double *state, int n, double limit, int64_t solver_steps, double speed,
                         double extra_time, char *msg, size_t size) {
    int finite = 1;
    for (int i = 0; i < n; i++) finite = finite && isfinite(state[i]);
    if (!(finite && fabs(state[0]) < limit && fabs(state[1]) < limit)) {
        snprintf(msg, size, "the state vector is not valid");
        return 1;
    }
    if (solver_steps < 0 || solver_steps > 9007199254740992LL) {
        snprintf(msg, size, "the state's step count is not valid");
        return 1;
    }
    if (!(isfinite(speed) && extra_time >= 0.0 && isfinite(extra_time))) {
        snprintf(msg, size, "the state's totals are not valid");
        return 1;
    }
    return 0;
}

int rb_restored_totals(const RbBearingRun *run, char *msg, size_t size) {
    double totals[] = {run->energy, run->cube_load_revolutions, run->revolutions, run->duration, run->modified_damage,
                       run->warned_minimum_load};
    for (size_t i = 0; i < sizeof totals / sizeof totals[0]; i++) {
        if (!(totals[i] >= 0.0 && isfinite(totals[i]))) {
            snprintf(msg, size, "the state's totals are not valid");
            return 1;
        }
    }
    return 0;
}

int rb_restored_conditions(Instance *inst, const RbBearingRefs *r, RbBearing *b, const RbBearingRun *run,
                           double clearance, char *msg, size_t size) {
    const VariableInfo *t_in = &VARIABLES[r->inner_ring_temperature], *t_out = &VARIABLES[r->outer_ring_temperature];
    double inner_range[2] = {t_in->lo, t_in->hi}, outer_range[2] = {t_out->lo, t_out->hi};
    if (!isfinite(clearance) || !isfinite(run->viscosity) || !(run->viscosity > 0.0)
        || !rb_clearance_holds(clearance, P(radial_clearance), P(reference_temperature), P(thermal_expansion),
                               P(inner_race_radius), P(ball_diameter), inner_range, outer_range)) {
        snprintf(msg, size, "the state's operating clearance or viscosity is not valid");
        return 1;
    }
    b->clearance = clearance;
    return 0;
}
