/* See bearing_run.h. */
#include "bearing_run.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "faults.h"
#include "instance.h"
#include "kinematics.h"

#define P(name) VALUE(inst, r->name)
/* parameters.SMALLEST_CURVE_VISCOSITY [m^2/s] */
#define RB_SMALLEST_CURVE_VISCOSITY 2e-6

/* limits.check_fits: the fits' diameters, where a fit is given */
static int check_fits(Instance *inst, const RbBearingRefs *r, char *msg, size_t size) {
    double d_i = 2.0 * P(inner_race_radius);
    double d_o = d_i + 2.0 * P(ball_diameter);
    char a[64], b[64];
    if (P(shaft_fit_interference) > 0.0) {
        if (P(shaft_bore_diameter) >= P(bore_diameter)) {
            format_value(a, sizeof a, P(shaft_bore_diameter));
            format_value(b, sizeof b, P(bore_diameter));
            snprintf(msg, size, "shaft_bore_diameter = %s is not allowed: must be smaller than bore_diameter = %s [m] "
                     "(0: a solid shaft)", a, b);
            return 1;
        }
        if (P(bore_diameter) >= d_i) {
            format_value(a, sizeof a, P(bore_diameter));
            snprintf(msg, size, "bore_diameter = %s is not allowed with shaft_fit_interference > 0: must be smaller "
                     "than the inner raceway's diameter 2 inner_race_radius = %.6g [m]", a, d_i);
            return 1;
        }
    }
    if (P(housing_fit_interference) > 0.0) {
        if (P(outside_diameter) <= d_o) {
            format_value(a, sizeof a, P(outside_diameter));
            snprintf(msg, size, "outside_diameter = %s is not allowed with housing_fit_interference > 0: must be "
                     "greater than the outer raceway's diameter 2 inner_race_radius + 2 ball_diameter = %.6g [m]", a, d_o);
            return 1;
        }
        if (P(housing_outer_diameter) <= P(outside_diameter)) {
            format_value(a, sizeof a, P(housing_outer_diameter));
            format_value(b, sizeof b, P(outside_diameter));
            snprintf(msg, size, "housing_outer_diameter = %s is not allowed: must be greater than outside_diameter = %s "
                     "[m]", a, b);
            return 1;
        }
    }
    return 0;
}

/* what the operating clearance takes from the parameters */
static RbClearanceParameters clearance_parameters(Instance *inst, const RbBearingRefs *r) {
    RbClearanceParameters p = {
        P(radial_clearance), P(reference_temperature), P(thermal_expansion), P(inner_race_radius), P(ball_diameter),
        P(bore_diameter), P(outside_diameter), P(shaft_fit_interference), P(shaft_bore_diameter), P(shaft_modulus),
        P(shaft_poisson), P(shaft_thermal_expansion), P(housing_fit_interference), P(housing_outer_diameter),
        P(housing_modulus), P(housing_poisson), P(housing_thermal_expansion), P(ring_modulus), P(ring_poisson)};
    return p;
}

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
    if (check_fits(inst, r, msg, size) != 0) return 1;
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
    const char *races[2] = {"inner_groove_conformity", "outer_groove_conformity"};
    double own[2] = {P(inner_groove_conformity), P(outer_groove_conformity)};
    for (int i = 0; i < 2; i++) {
        if (own[i] > 0.0 && own[i] <= 0.5) {
            format_value(a, sizeof a, own[i]);
            snprintf(msg, size, "%s = %s is not allowed: must be 0 (groove_conformity holds) or in (0.5, 1): a groove "
                     "of radius at most the ball's is no groove", races[i], a);
            return 1;
        }
    }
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

double rb_settling_time(double decay_rate) {
    return decay_rate > 0.0 ? RB_SETTLING_TIME_CONSTANTS / decay_rate : INFINITY;
}

/* reference_life._capacity_shape: Q_c / (c_0 (D/d_m)^0.3 D^1.8 Z^(-1/3)) at g, sign 1 (inner) or -1 (outer), of
 * the race's groove conformity */
static double capacity_shape(double conformity, double gamma, double sign) {
    return pow(2.0 * conformity / (2.0 * conformity - 1.0), 0.41) * pow(1.0 - sign * gamma, 1.39) /
           pow(1.0 + sign * gamma, 1.0 / 3.0);
}

/* the series' length is contact_3d's (bearing_config.h, written from it) */
typedef char rb_weight_terms_match[(RB_WEIGHT_SERIES_DEGREE + 1 == RB_LIFE_WEIGHT_TERMS) ? 1 : -1];

/* contact_3d._binomial: the coefficients of (1 + scale e)^power up to e^(RB_LIFE_WEIGHT_TERMS - 1) */
static void binomial(double power, double scale, double *terms) {
    terms[0] = 1.0;
    for (int k = 1; k < RB_LIFE_WEIGHT_TERMS; k++) terms[k] = terms[k - 1] * ((power - (k - 1)) / k) * scale;
}

/* contact_3d.life_weights, operation for operation */
static void life_weights(double g0, double *w) {
    double a = g0 / (1.0 - g0), b = g0 / (1.0 + g0);
    double inner[RB_LIFE_WEIGHT_TERMS], shrink[RB_LIFE_WEIGHT_TERMS], grow[RB_LIFE_WEIGHT_TERMS];
    binomial(-RB_INNER_EXPONENT, a, inner);
    binomial(-RB_OUTER_EXPONENT, -b, shrink);
    binomial(RB_OUTER_ROOT_EXPONENT, a, grow);
    w[0] = g0;
    w[1] = RB_WEIGHT_SERIES_REACH / a;
    w[2] = inner[0];
    for (int k = 1; k < RB_LIFE_WEIGHT_TERMS; k++) w[2 + k] = inner[k] - b * inner[k - 1];
    for (int k = 0; k < RB_LIFE_WEIGHT_TERMS; k++) {
        double total = 0.0;
        for (int m = 0; m <= k; m++) total += shrink[m] * grow[k - m];
        w[2 + RB_LIFE_WEIGHT_TERMS + k] = total;
    }
}

/* reference_life.free_capacities: (Q_ci, Q_ce) [N] at the contact angle 0, scaled to the rating C [N]; the
 * rating's load distribution's integrals RB_*_INTEGRAL from bearing_config.h */
static void free_capacities(double dynamic_rating, int n_balls, double ball_diameter, double pitch_diameter,
                            double inner_conformity, double outer_conformity, double *inner, double *outer) {
    double g0 = ball_diameter / pitch_diameter;
    double inner_shape = capacity_shape(inner_conformity, g0, 1.0);
    double outer_shape = capacity_shape(outer_conformity, g0, -1.0);
    double stationary = 10.0 / 3.0;
    double laminae_inner = n_balls * RB_RADIAL_INTEGRAL / RB_ROTATING_INTEGRAL * inner_shape;
    double laminae_outer = n_balls * RB_RADIAL_INTEGRAL / RB_STATIONARY_INTEGRAL * outer_shape;
    double unit_rating = pow(pow(laminae_inner, -stationary) + pow(laminae_outer, -stationary), -1.0 / stationary);
    double scale = dynamic_rating / unit_rating;
    *inner = scale * inner_shape;
    *outer = scale * outer_shape;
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
    double f_inner = rb_conformity(P(inner_groove_conformity), P(groove_conformity));
    double f_outer = rb_conformity(P(outer_groove_conformity), P(groove_conformity));
    double e_prime = rb_effective_modulus(P(ball_modulus), P(ball_poisson), P(ring_modulus), P(ring_poisson));
    run->pressure = rb_pressure_coefficient(P(ball_diameter), run->pitch_diameter, f_inner, f_outer, e_prime);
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
    life_weights(P(ball_diameter) / dm, b->life_weights);
    /* reference_life.static_factor's f_0 = C_0 / (Z D^2), D in mm, over C_0 */
    double d_mm = P(ball_diameter) * 1e3;
    b->axial_factor = run->static_rating / (b->n_balls * d_mm * d_mm) / run->static_rating;
    double q_ci, q_ce;
    free_capacities(run->dynamic_rating, b->n_balls, P(ball_diameter), dm, f_inner, f_outer, &q_ci, &q_ce);
    run->inner_capacity = b->n_balls * pow(q_ci, 3.0);
    run->outer_capacity = b->n_balls * pow(q_ce, 10.0 / 3.0);
    /* what was kept derives from parameters that may have been restored */
    run->base_viscosity.valid = run->friction.valid = run->at_mean_speed.valid = run->outer_a_iso.valid = 0;
    rb_film_constants(&run->film, P(ball_diameter), dm, f_inner, e_prime, P(pressure_viscosity_coefficient),
                      P(lubricant_density));
}

/* Whether k holds the values of these n arguments, compared bit for bit (-0.0 and NaN too); if
 * not, it takes them and the caller computes k->value from them.  The outputs' functions of the
 * operating point are pure: computed when it moves, they are what every step would compute. */
int rb_kept(RbKept *k, const double *key, int n) {
    size_t size = (size_t)n * sizeof(double);
    if (k->valid && memcmp(k->key, key, size) == 0) return 1;
    memcpy(k->key, key, size);
    k->valid = 1;
    return 0;
}

void rb_set_conditions(Instance *inst, const RbBearingRefs *r, RbBearing *b, RbBearingRun *run) {
    RbClearanceParameters cp = clearance_parameters(inst, r);
    b->clearance = rb_operating_clearance(&cp, P(inner_ring_temperature), P(outer_ring_temperature), &run->fits);
    run->outer_ring_temperature = P(outer_ring_temperature);
    double base = P(lubricant_viscosity);
    if (P(viscosity_40) > 0.0 && P(viscosity_100) > 0.0) {
        double key[3] = {P(oil_temperature), P(viscosity_40), P(viscosity_100)};
        if (!rb_kept(&run->base_viscosity, key, 3))
            run->base_viscosity.value[0] = rb_walther_viscosity(key[0], key[1], key[2]);
        base = run->base_viscosity.value[0];
    }
    run->viscosity = base * P(viscosity_factor);
    P(operating_clearance) = b->clearance;
    P(operating_viscosity) = run->viscosity;
    P(fit_clearance_reduction) = run->fits.clearance_reduction;
    P(shaft_fit_pressure) = run->fits.shaft_pressure;
    P(housing_fit_pressure) = run->fits.housing_pressure;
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
                       run->warned_minimum_load, run->inner_damage, run->outer_damage, run->modified_inner_damage,
                       run->modified_outer_damage, run->warned_axial_load, run->warned_fit_lost};
    for (size_t i = 0; i < sizeof totals / sizeof totals[0]; i++) {
        if (!(totals[i] >= 0.0 && isfinite(totals[i]))) {
            snprintf(msg, size, "the state's totals are not valid");
            return 1;
        }
    }
    return 0;
}

int rb_restored_interval(const RbBearingRun *run, char *msg, size_t size) {
    int valid = 1;
    for (int i = 0; i < RB_INTERVAL_SIZE; i++) valid = valid && isfinite(run->interval[i]);
    double steps = run->interval[RB_I_STEPS];
    if (!valid || !(steps >= 0.0 && steps == floor(steps))) {
        snprintf(msg, size, "the state's interval statistics are not valid");
        return 1;
    }
    return 0;
}

int rb_restored_conditions(Instance *inst, const RbBearingRefs *r, RbBearing *b, const RbBearingRun *run,
                           double clearance, char *msg, size_t size) {
    const VariableInfo *t_in = &VARIABLES[r->inner_ring_temperature], *t_out = &VARIABLES[r->outer_ring_temperature];
    double inner_range[2] = {t_in->lo, t_in->hi}, outer_range[2] = {t_out->lo, t_out->hi};
    RbClearanceParameters cp = clearance_parameters(inst, r);
    if (!isfinite(clearance) || !isfinite(run->viscosity) || !(run->viscosity > 0.0)
        || !rb_clearance_holds(clearance, &cp, inner_range, outer_range)) {
        snprintf(msg, size, "the state's operating clearance or viscosity is not valid");
        return 1;
    }
    b->clearance = clearance;
    return 0;
}
