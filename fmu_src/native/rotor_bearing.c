/* RotorBearing: a rigid rotor on a deep-groove ball bearing, stepped by the
 * native kernel; the same adapter as fmu_src/RotorBearing.py over
 * rotorbearing/model.py (RotorBearingModel). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "instance.h"
#include "model.h"

#define V(name) VALUE(inst, VR_##name)
/* parameters.SMALLEST_CURVE_VISCOSITY [m^2/s] */
#define RB_SMALLEST_CURVE_VISCOSITY 2e-6

/* parameters._check_envelope: the viscosity curve's two points, the geometry the rating tables cover */
static int check_envelope(Instance *inst, char *msg, size_t size) {
    double nu40 = V(viscosity_40), nu100 = V(viscosity_100);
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
    double gamma = V(ball_diameter) / (2.0 * (0.5 * (V(inner_race_radius) + V(outer_race_radius))));
    const char *ratings[2] = {"dynamic_load_rating", "static_load_rating"};
    double given[2] = {V(dynamic_load_rating), V(static_load_rating)};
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

/* the relations between parameters (parameters.validate) */
static int check_geometry(Instance *inst, char *msg, size_t size) {
    double inner = V(inner_race_radius), outer = V(outer_race_radius), ball = V(ball_diameter);
    int n = (int)V(n_balls);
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
    if ((int)V(defect_location) != 0 && V(defect_width) >= ball) {
        format_value(a, sizeof a, V(defect_width));
        format_value(b, sizeof b, ball);
        snprintf(msg, size, "defect_width = %s is not allowed: must be smaller than ball_diameter = %s [m] (a wider "
                 "defect is no longer a localized one)", a, b);
        return 1;
    }
    const char *names[2] = {"x_start", "y_start"};
    double starts[2] = {V(x_start), V(y_start)};
    for (int i = 0; i < 2; i++) {
        if (fabs(starts[i]) >= V(displacement_limit)) {
            format_value(a, sizeof a, starts[i]);
            format_value(b, sizeof b, V(displacement_limit));
            snprintf(msg, size, "%s = %s is not allowed: must be smaller in magnitude than displacement_limit = %s [m]",
                     names[i], a, b);
            return 1;
        }
    }
    return check_envelope(inst, msg, size);
}

static void set_up_bearing(Instance *inst) {
    RbBearing *b = &inst->d.model.bearing;
    b->mass = V(rotor_mass);
    b->damping = V(damping);
    b->clearance = V(radial_clearance);
    b->stiffness = V(contact_stiffness);
    b->unbalance = V(unbalance);
    b->limit = V(displacement_limit);
    b->cage_ratio = rb_cage_ratio(V(inner_race_radius), V(outer_race_radius));
    b->n_balls = (int)V(n_balls);
    rb_ball_tables(b->n_balls, b->ball_cos, b->ball_sin);
    rb_set_up_fault(b, (int)V(defect_location), V(defect_width), V(defect_depth), V(defect_angle),
                    (int)V(outer_waviness_order), V(outer_waviness_amplitude), (int)V(inner_waviness_order),
                    V(inner_waviness_amplitude), V(inner_race_radius), V(outer_race_radius), V(ball_diameter));
    ModelData *m = &inst->d.model;
    m->pitch_diameter = V(inner_race_radius) + V(outer_race_radius);
    m->pressure = rb_pressure_coefficient(V(ball_diameter), m->pitch_diameter, V(groove_conformity),
                                          RB_STEEL_MODULUS, RB_STEEL_POISSON);
    /* ratings.ratings_used: a given rating where positive, else from the geometry */
    double dm = m->pitch_diameter;
    m->dynamic_rating = V(dynamic_load_rating) > 0.0 ? V(dynamic_load_rating)
                                                     : rb_dynamic_load_rating(b->n_balls, V(ball_diameter), dm);
    m->static_rating = V(static_load_rating) > 0.0 ? V(static_load_rating)
                                                   : rb_static_load_rating(b->n_balls, V(ball_diameter), dm);
    m->fatigue_limit = V(fatigue_load_limit) > 0.0 ? V(fatigue_load_limit)
                                                   : rb_fatigue_load_limit(m->static_rating, dm);
    V(dynamic_load_rating_used) = m->dynamic_rating;
    V(static_load_rating_used) = m->static_rating;
    V(fatigue_load_limit_used) = m->fatigue_limit;
    m->load_friction = rb_load_torque_coefficient(m->pitch_diameter, m->static_rating);
    m->damage_capacity = rb_damage_capacity(m->dynamic_rating);
    /* what was kept derives from parameters that may have been restored */
    m->base_viscosity.valid = m->friction.valid = m->at_mean_speed.valid = 0;
    rb_film_constants(&m->film, V(ball_diameter), dm, V(groove_conformity), V(pressure_viscosity_coefficient),
                      V(lubricant_density));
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

/* the operating clearance and viscosity from the inputs, held over the next step (RotorBearing._set_conditions) */
static void set_conditions(Instance *inst) {
    ModelData *m = &inst->d.model;
    m->bearing.clearance = rb_operating_clearance(V(radial_clearance), V(reference_temperature), V(thermal_expansion),
                                                  V(inner_race_radius), V(ball_diameter), V(inner_ring_temperature),
                                                  V(outer_ring_temperature));
    double base = V(lubricant_viscosity);
    if (V(viscosity_40) > 0.0 && V(viscosity_100) > 0.0) {
        double key[3] = {V(oil_temperature), V(viscosity_40), V(viscosity_100)};
        if (!kept(&m->base_viscosity, key, 3))
            m->base_viscosity.value[0] = rb_walther_viscosity(key[0], key[1], key[2]);
        base = m->base_viscosity.value[0];
    }
    m->viscosity = base * V(viscosity_factor);
    V(operating_clearance) = m->bearing.clearance;
    V(operating_viscosity) = m->viscosity;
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

/* of the speed omega + alpha*t over a step of duration and the viscosity: the viscous friction's
 * torque and power by Simpson's rule (interval.interval_outputs' m0, p0), the film's speed factor at
 * the step's slowest speed (interval.envelope_outputs) */
static const double *speed_terms(Instance *inst, double omega, double alpha, double duration) {
    ModelData *m = &inst->d.model;
    double key[4] = {omega, alpha, duration, m->viscosity};
    double *out = m->friction.value;
    if (kept(&m->friction, key, 4)) return out;
    double speeds[3] = {omega, omega + 0.5 * alpha * duration, omega + alpha * duration}, viscous[3];
    for (int i = 0; i < 3; i++)
        viscous[i] = rb_viscous_torque(speeds[i], m->viscosity, m->pitch_diameter, V(viscous_friction_factor));
    out[0] = (viscous[0] + 4.0 * viscous[1] + viscous[2]) / 6.0;
    out[1] = (viscous[0] * fabs(speeds[0]) + 4.0 * viscous[1] * fabs(speeds[1]) + viscous[2] * fabs(speeds[2])) / 6.0;
    double end = speeds[2];
    double slowest = omega * end <= 0.0 ? 0.0 : (fabs(end) < fabs(omega) ? fabs(end) : fabs(omega));
    out[2] = rb_film_speed_factor(slowest, m->viscosity, &m->film);
    return out;
}

/* of the interval's mean speed and the viscosity: kappa, a_ISO's lubrication term, F_rm */
static const double *mean_speed_terms(ModelData *m, double mean_speed) {
    double key[2] = {mean_speed, m->viscosity};
    double *out = m->at_mean_speed.value;
    if (kept(&m->at_mean_speed, key, 2)) return out;
    out[0] = kappa(m->viscosity, mean_speed, m->pitch_diameter);
    out[1] = rb_life_film_term(out[0]);
    out[2] = minimum_load(mean_speed, m->viscosity, m->pitch_diameter);
    return out;
}

/* interval.envelope_outputs, operation for operation */
static void envelope_outputs(Instance *inst, double omega, double alpha, double duration) {
    ModelData *m = &inst->d.model;
    const double *st = m->stats;
    double w = st[RB_ST_WEIGHT];
    if (w == 0.0) return;    /* no solver step in the interval: the outputs keep their last values */
    double film = rb_film_thickness_at(st[RB_ST_LOAD_PEAK], speed_terms(inst, omega, alpha, duration)[2], &m->film);
    double mean_speed = st[RB_ST_SPEED] / w;
    const double *at_mean = mean_speed_terms(m, mean_speed);
    double equivalent = st[RB_ST_SPEED] > 0.0 ? pow(st[RB_ST_FR3_SPEED] / st[RB_ST_SPEED], 1.0 / 3.0) : 0.0;
    double a_iso = rb_life_modification_factor_at(at_mean[1], V(contamination_factor), m->fatigue_limit, equivalent);
    m->modified_damage += st[RB_ST_FR3_SPEED] / a_iso;
    V(film_thickness) = film;
    V(lambda_ratio) = film / V(surface_roughness);
    V(viscosity_ratio) = at_mean[0];
    V(life_modification_factor) = a_iso;
    V(l10m_life) = rb_modified_life_from_history(m->damage_capacity, m->modified_damage, m->duration);
    V(minimum_load_ratio) = minimum_load_ratio(st[RB_ST_FR] / w, at_mean[2]);
}

/* interval.minimum_load_warning, once per run */
static void warn_minimum_load(Instance *inst) {
    ModelData *m = &inst->d.model;
    double ratio = V(minimum_load_ratio);
    if (!(ratio < 1.0) || m->warned_minimum_load != 0.0) return;
    m->warned_minimum_load = 1.0;
    if (!inst->log || !inst->logging_on) return;
    char message[MESSAGE_SIZE];
    snprintf(message, sizeof message, "minimum_load_ratio = %.3g: the radial load is below the bearing's minimum load "
             "F_rm (SKF: 0.025 (nu n/1000)^(2/3) (d_m/100)^2 kN); the balls risk skidding, where the no-slip "
             "kinematics and the rating lives lose their meaning (this warning is given once per run)", ratio);
    inst->log(inst, STATUS_WARNING, "logStatusWarning", message);
}

static double positive(double value) { return value > 0.0 ? value : 0.0; }

/* rotorbearing/interval.py's interval_outputs, operation for operation */
static void interval_outputs(Instance *inst, double x_ref, double y_ref, double omega, double alpha, double duration) {
    ModelData *m = &inst->d.model;
    const double *st = m->stats;
    double w = st[RB_ST_WEIGHT];
    if (w == 0.0) return;    /* no solver step in the interval: the outputs keep their last values */
    double mx = st[RB_ST_X] / w, my = st[RB_ST_Y] / w;
    double var = positive(st[RB_ST_XX] / w - mx * mx) + positive(st[RB_ST_YY] / w - my * my);
    double mean_ax = st[RB_ST_AX] / w, mean_ay = st[RB_ST_AY] / w;
    double var_a = positive(st[RB_ST_AXX] / w - mean_ax * mean_ax) + positive(st[RB_ST_AYY] / w - mean_ay * mean_ay);
    const double *terms = speed_terms(inst, omega, alpha, duration);
    double m0 = terms[0], p0 = terms[1];
    double torque = m0 + m->load_friction * st[RB_ST_FR15] / w;
    double power = p0 + m->load_friction * st[RB_ST_FR15_SPEED] / w;
    m->energy += power * duration;
    m->cube_load_revolutions += st[RB_ST_FR3_SPEED];
    m->revolutions += st[RB_ST_SPEED];
    m->duration += w;
    double peak = st[RB_ST_LOAD_PEAK];
    V(x_mean) = x_ref + mx;
    V(y_mean) = y_ref + my;
    V(x_p2p) = st[RB_ST_X_MAX] - st[RB_ST_X_MIN];
    V(y_p2p) = st[RB_ST_Y_MAX] - st[RB_ST_Y_MIN];
    V(displacement_rms) = sqrt(var);
    V(acceleration_rms) = sqrt(var_a);
    V(max_ball_load_peak) = peak;
    V(max_contact_pressure) = m->pressure * pow(peak, 1.0 / 3.0);
    V(friction_torque) = torque;
    V(power_loss) = power;
    V(energy_loss) = m->energy;
    V(l10_life) = rb_life_from_history(m->dynamic_rating, m->cube_load_revolutions, m->revolutions, m->duration);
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
    set_conditions(inst);
    double rot_a, rot_b;
    rotor_force(inst, &rot_a, &rot_b);
    update_outputs(inst, rot_a, rot_b);
    /* interval.initial_outputs: the state itself, nothing spread yet */
    V(x_mean) = V(x_start);
    V(y_mean) = V(y_start);
    V(x_p2p) = V(y_p2p) = V(displacement_rms) = V(acceleration_rms) = 0.0;
    V(max_ball_load_peak) = V(max_ball_load);
    V(max_contact_pressure) = m->pressure * pow(V(max_ball_load), 1.0 / 3.0);
    V(friction_torque) = V(power_loss) = V(energy_loss) = 0.0;
    V(l10_life) = RB_UNLOADED_LIFE_H;
    /* interval.initial_envelope_outputs */
    double load = V(max_ball_load), radial = sqrt(pow(V(bearing_force_x), 2.0) + pow(V(bearing_force_y), 2.0)), speed = fabs(V(omega));
    double film = rb_film_thickness(load, V(omega), m->viscosity, &m->film);
    double k = kappa(m->viscosity, speed, m->pitch_diameter);
    V(film_thickness) = film;
    V(lambda_ratio) = film / V(surface_roughness);
    V(viscosity_ratio) = k;
    V(life_modification_factor) = rb_life_modification_factor(k, V(contamination_factor), m->fatigue_limit, radial);
    V(l10m_life) = RB_UNLOADED_LIFE_H;
    V(minimum_load_ratio) = minimum_load_ratio(radial, minimum_load(speed, m->viscosity, m->pitch_diameter));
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
    set_conditions(inst);
    rb_reset_stats(m->stats);
    int status = rb_advance(m->state, n_steps, solver_step, h_last, V(omega), V(alpha), &m->bearing,
                            V(radial_load) + V(F_ext_x), V(F_ext_y), rot_a, rot_b, m->stats, &done);
    if (status != RB_OK) {
        int64_t whole = done < n_steps ? done : n_steps;
        double t_fail = (double)m->solver_steps * solver_step + m->extra_time + (double)whole * solver_step;
        m->solver_steps += whole;
        char why[128];
        if (status == RB_NOT_FINITE) snprintf(why, sizeof why, "the state became non-finite");
        else snprintf(why, sizeof why, "the displacement exceeded displacement_limit = %.6g m", m->bearing.limit);
        snprintf(msg, size, "the run diverged %.9g s after the start: %s (last good state x = %.6g m, y = %.6g m; "
                 "operating clearance = %.6g m). A larger solver_step than the dynamics allow, or an excessive load or "
                 "unbalance, causes this.", t_fail, why, m->state[0], m->state[1], m->bearing.clearance);
        return 1;
    }
    m->solver_steps += n_steps;      /* at most 2^31 a step (model_check_step) onto at most 2^53 */
    m->extra_time += h_last;
    m->speed = V(omega) + V(alpha) * h;
    interval_outputs(inst, x_ref, y_ref, V(omega), V(alpha), h);
    envelope_outputs(inst, V(omega), V(alpha), h);
    update_outputs(inst, rot_a, rot_b);
    warn_minimum_load(inst);
    return 0;
}

int model_inputs_changed(Instance *inst, char *msg, size_t size) {
    (void)inst; (void)msg; (void)size;
    return 0;    /* no feedthrough: the outputs describe the last communication point */
}

/* the checks of RotorBearing.py's _restore_model_state, in its order (the parameters' ranges are checked before) */
int model_restored(Instance *inst, char *msg, size_t size) {
    ModelData *m = &inst->d.model;
    if (!m->initialized) {
        memset(m, 0, sizeof *m);       /* nothing of it is used before initialization */
        return 0;
    }
    if (check_geometry(inst, msg, size) != 0) return 1;
    double clearance = m->bearing.clearance;   /* the operating clearance of the last step */
    set_up_bearing(inst);              /* from the restored parameters, never from the bytes */
    rb_reset_stats(m->stats);
    int finite = 1;
    for (int i = 0; i < RB_STATE_SIZE; i++) finite = finite && isfinite(m->state[i]);
    if (!(finite && fabs(m->state[0]) < m->bearing.limit && fabs(m->state[1]) < m->bearing.limit)) {
        snprintf(msg, size, "the state vector is not valid");   /* the kernel never keeps a state beyond the limit */
        return 1;
    }
    if (m->solver_steps < 0 || m->solver_steps > 9007199254740992LL) {
        snprintf(msg, size, "the state's step count is not valid");
        return 1;
    }
    double totals[] = {m->extra_time, m->energy, m->cube_load_revolutions, m->revolutions, m->duration,
                       m->modified_damage, m->warned_minimum_load};
    int valid = isfinite(m->speed);
    for (size_t i = 0; i < sizeof totals / sizeof totals[0]; i++) valid = valid && totals[i] >= 0.0 && isfinite(totals[i]);
    if (!valid) {
        snprintf(msg, size, "the state's totals are not valid");
        return 1;
    }
    /* the operating conditions of the last step, kept (set_up_bearing put radial_clearance back) */
    const VariableInfo *t_in = &VARIABLES[VR_inner_ring_temperature], *t_out = &VARIABLES[VR_outer_ring_temperature];
    double inner_range[2] = {t_in->lo, t_in->hi}, outer_range[2] = {t_out->lo, t_out->hi};
    if (!isfinite(clearance) || !isfinite(m->viscosity) || !(m->viscosity > 0.0)
        || !rb_clearance_holds(clearance, V(radial_clearance), V(reference_temperature), V(thermal_expansion),
                               V(inner_race_radius), V(ball_diameter), inner_range, outer_range)) {
        snprintf(msg, size, "the state's operating clearance or viscosity is not valid");
        return 1;
    }
    m->bearing.clearance = clearance;
    return 0;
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
