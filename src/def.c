/* SPDX-License-Identifier: MIT */
/* Validation of a car def and building the shared model from it. */
#include <stdio.h>
#include <string.h>

#include "kerb_internal.h"

static kerb_result fail(kerb_error *error, const char *field, const char *message) {
    if (error) {
        error->result = KERB_ERROR_INVALID_DEF;
        snprintf(error->field, sizeof error->field, "%s", field);
        snprintf(error->message, sizeof error->message, "%s", message);
    }
    return KERB_ERROR_INVALID_DEF;
}

/* Each check names the field exactly as it is spelled in kerb_car_def. */
#define CHECK(cond, field, msg)                                                                                        \
    do {                                                                                                               \
        if (!(cond)) return fail(error, field, msg);                                                                   \
    } while (0)
#define FINITE(x) kerb_is_finite(x)
#define POSITIVE(x, name) CHECK(FINITE(x) && (x) > 0.0, name, "must be a finite number > 0")
#define NON_NEGATIVE(x, name) CHECK(FINITE(x) && (x) >= 0.0, name, "must be a finite number >= 0")
#define UNIT(x, name) CHECK(FINITE(x) && (x) >= 0.0 && (x) <= 1.0, name, "must be between 0 and 1")

static kerb_result validate_tyre(const kerb_tyre_def *t, const char *prefix, kerb_error *error) {
    char name[64];
#define TNAME(f) (snprintf(name, sizeof name, "%s.%s", prefix, f), name)
    CHECK(t->model == KERB_TYRE_SIMPLE || t->model == KERB_TYRE_PACEJKA, TNAME("model"),
          "must be KERB_TYRE_SIMPLE or KERB_TYRE_PACEJKA");
    POSITIVE(t->friction, TNAME("friction"));
    CHECK(FINITE(t->peak_slip_ratio) && t->peak_slip_ratio > 0.0 && t->peak_slip_ratio < 1.0, TNAME("peak_slip_ratio"),
          "must be between 0 and 1 (exclusive)");
    CHECK(FINITE(t->peak_slip_angle) && t->peak_slip_angle > 0.0 && t->peak_slip_angle < 1.0, TNAME("peak_slip_angle"),
          "must be between 0 and 1 rad (exclusive)");
    UNIT(t->slide_friction_ratio, TNAME("slide_friction_ratio"));
    if (t->model == KERB_TYRE_PACEJKA) {
        POSITIVE(t->pacejka_longitudinal.b, TNAME("pacejka_longitudinal.b"));
        CHECK(FINITE(t->pacejka_longitudinal.c) && t->pacejka_longitudinal.c > 0.0 && t->pacejka_longitudinal.c < 2.0,
              TNAME("pacejka_longitudinal.c"), "must be between 0 and 2 (exclusive)");
        CHECK(FINITE(t->pacejka_longitudinal.e) && t->pacejka_longitudinal.e <= 1.0, TNAME("pacejka_longitudinal.e"),
              "must be a finite number <= 1");
        POSITIVE(t->pacejka_lateral.b, TNAME("pacejka_lateral.b"));
        CHECK(FINITE(t->pacejka_lateral.c) && t->pacejka_lateral.c > 0.0 && t->pacejka_lateral.c < 2.0,
              TNAME("pacejka_lateral.c"), "must be between 0 and 2 (exclusive)");
        CHECK(FINITE(t->pacejka_lateral.e) && t->pacejka_lateral.e <= 1.0, TNAME("pacejka_lateral.e"),
              "must be a finite number <= 1");
    }
    CHECK(FINITE(t->load_sensitivity) && t->load_sensitivity >= 0.0 && t->load_sensitivity < 1.0,
          TNAME("load_sensitivity"), "must be between 0 and 1");
    POSITIVE(t->nominal_load, TNAME("nominal_load"));
    POSITIVE(t->radius, TNAME("radius"));
    POSITIVE(t->wheel_inertia, TNAME("wheel_inertia"));
#undef TNAME
    return KERB_OK;
}

kerb_result kerb_car_def_validate(const kerb_car_def *def, kerb_error *error) {
    if (!def) {
        if (error) {
            error->result = KERB_ERROR_NULL_ARGUMENT;
            snprintf(error->field, sizeof error->field, "def");
            snprintf(error->message, sizeof error->message, "is NULL");
        }
        return KERB_ERROR_NULL_ARGUMENT;
    }
    const kerb_body_def *b = &def->body;
    POSITIVE(b->mass, "body.mass");
    POSITIVE(b->yaw_inertia, "body.yaw_inertia");
    POSITIVE(b->cg_to_front_axle, "body.cg_to_front_axle");
    POSITIVE(b->cg_to_rear_axle, "body.cg_to_rear_axle");
    NON_NEGATIVE(b->cg_height, "body.cg_height");
    POSITIVE(b->track_front, "body.track_front");
    POSITIVE(b->track_rear, "body.track_rear");
    UNIT(b->roll_stiffness_front_share, "body.roll_stiffness_front_share");
    POSITIVE(b->length, "body.length");
    POSITIVE(b->width, "body.width");
    POSITIVE(b->load_transfer_time, "body.load_transfer_time");
    POSITIVE(b->gravity, "body.gravity");

    const kerb_resistance_def *r = &def->resistance;
    NON_NEGATIVE(r->drag_coefficient, "resistance.drag_coefficient");
    NON_NEGATIVE(r->frontal_area, "resistance.frontal_area");
    NON_NEGATIVE(r->air_density, "resistance.air_density");
    NON_NEGATIVE(r->rolling_resistance, "resistance.rolling_resistance");
    CHECK(FINITE(r->rolling_coefficient) && r->rolling_coefficient >= 0.0 && r->rolling_coefficient < 1.0,
          "resistance.rolling_coefficient", "must be between 0 and 1");

    const kerb_engine_def *e = &def->engine;
    CHECK(e->torque_point_count >= 1 && e->torque_point_count <= KERB_MAX_TORQUE_POINTS, "engine.torque_point_count",
          "must be between 1 and KERB_MAX_TORQUE_POINTS (the curve is empty)");
    for (int i = 0; i < e->torque_point_count; ++i) {
        char name[64];
        snprintf(name, sizeof name, "engine.torque_curve_rpm[%d]", i);
        CHECK(FINITE(e->torque_curve_rpm[i]) && e->torque_curve_rpm[i] >= 0.0, name, "must be a finite number >= 0");
        if (i > 0)
            CHECK(e->torque_curve_rpm[i] > e->torque_curve_rpm[i - 1], name,
                  "must be greater than the previous point (the curve must be sorted)");
        snprintf(name, sizeof name, "engine.torque_curve_nm[%d]", i);
        NON_NEGATIVE(e->torque_curve_nm[i], name);
    }
    POSITIVE(e->idle_rpm, "engine.idle_rpm");
    CHECK(FINITE(e->limiter_rpm) && e->limiter_rpm > e->idle_rpm, "engine.limiter_rpm",
          "must be greater than engine.idle_rpm");
    CHECK(FINITE(e->limiter_band_rpm) && e->limiter_band_rpm > 0.0 &&
              e->limiter_band_rpm < e->limiter_rpm - e->idle_rpm,
          "engine.limiter_band_rpm", "must be > 0 and narrower than idle..limiter");
    NON_NEGATIVE(e->engine_braking_nm, "engine.engine_braking_nm");
    POSITIVE(e->inertia, "engine.inertia");
    CHECK(FINITE(e->launch_rpm) && e->launch_rpm >= e->idle_rpm && e->launch_rpm < e->limiter_rpm, "engine.launch_rpm",
          "must be between engine.idle_rpm and engine.limiter_rpm");

    const kerb_gearbox_def *g = &def->gearbox;
    CHECK(g->gear_count >= 1 && g->gear_count <= KERB_MAX_GEARS, "gearbox.gear_count",
          "must be between 1 and KERB_MAX_GEARS");
    for (int i = 0; i < g->gear_count; ++i) {
        char name[64];
        snprintf(name, sizeof name, "gearbox.gear_ratios[%d]", i);
        POSITIVE(g->gear_ratios[i], name);
    }
    POSITIVE(g->reverse_ratio, "gearbox.reverse_ratio");
    POSITIVE(g->final_drive_ratio, "gearbox.final_drive_ratio");
    CHECK(FINITE(g->efficiency) && g->efficiency > 0.0 && g->efficiency <= 1.0, "gearbox.efficiency",
          "must be > 0 and <= 1");
    NON_NEGATIVE(g->shift_time, "gearbox.shift_time");
    CHECK(FINITE(g->upshift_rpm) && g->upshift_rpm > e->idle_rpm, "gearbox.upshift_rpm",
          "must be greater than engine.idle_rpm");
    CHECK(FINITE(g->downshift_rpm) && g->downshift_rpm >= 0.0 && g->downshift_rpm < g->upshift_rpm,
          "gearbox.downshift_rpm", "must be >= 0 and below gearbox.upshift_rpm");
    NON_NEGATIVE(g->auto_hysteresis_rpm, "gearbox.auto_hysteresis_rpm");

    const kerb_driveline_def *dl = &def->driveline;
    CHECK(dl->layout == KERB_DRIVE_REAR || dl->layout == KERB_DRIVE_FRONT || dl->layout == KERB_DRIVE_ALL,
          "driveline.layout", "must be KERB_DRIVE_REAR, _FRONT or _ALL");
    CHECK(dl->differential == KERB_DIFF_OPEN || dl->differential == KERB_DIFF_LOCKED ||
              dl->differential == KERB_DIFF_LIMITED_SLIP,
          "driveline.differential", "must be KERB_DIFF_OPEN, _LOCKED or _LIMITED_SLIP");
    NON_NEGATIVE(dl->lsd_max_torque_nm, "driveline.lsd_max_torque_nm");
    NON_NEGATIVE(dl->lsd_preload_nm, "driveline.lsd_preload_nm");
    UNIT(dl->lsd_locking, "driveline.lsd_locking");
    UNIT(dl->awd_front_share, "driveline.awd_front_share");

    kerb_result res = validate_tyre(&def->front_tyre, "front_tyre", error);
    if (res != KERB_OK) return res;
    res = validate_tyre(&def->rear_tyre, "rear_tyre", error);
    if (res != KERB_OK) return res;

    NON_NEGATIVE(def->brakes.max_torque_nm, "brakes.max_torque_nm");
    UNIT(def->brakes.front_bias, "brakes.front_bias");
    NON_NEGATIVE(def->brakes.handbrake_torque_nm, "brakes.handbrake_torque_nm");

    CHECK(FINITE(def->steering.max_angle) && def->steering.max_angle > 0.0 && def->steering.max_angle < 1.5,
          "steering.max_angle", "must be between 0 and 1.5 rad (exclusive)");
    POSITIVE(def->steering.rate, "steering.rate");
    NON_NEGATIVE(def->steering.speed_sensitivity, "steering.speed_sensitivity");
    UNIT(def->steering.ackermann, "steering.ackermann");

    UNIT(def->assists.abs, "assists.abs");
    UNIT(def->assists.traction_control, "assists.traction_control");
    UNIT(def->assists.stability, "assists.stability");
    POSITIVE(def->assists.grip_multiplier, "assists.grip_multiplier");

    /* The floor bounds the work of one step (at most 2,500 sub-steps). */
    CHECK(FINITE(def->max_substep) && def->max_substep >= KERB_MIN_SUBSTEP && def->max_substep <= KERB_MAX_DT,
          "max_substep", "must be between KERB_MIN_SUBSTEP (1e-4 s) and KERB_MAX_DT (0.25 s)");
    if (error) {
        error->result = KERB_OK;
        error->field[0] = '\0';
        error->message[0] = '\0';
    }
    return KERB_OK;
}

kerb_result kerb_car_model_init(kerb_car_model *model, const kerb_car_def *def, kerb_error *error) {
    if (!model) {
        if (error) {
            error->result = KERB_ERROR_NULL_ARGUMENT;
            snprintf(error->field, sizeof error->field, "model");
            snprintf(error->message, sizeof error->message, "is NULL");
        }
        return KERB_ERROR_NULL_ARGUMENT;
    }
    const kerb_result res = kerb_car_def_validate(def, error);
    if (res != KERB_OK) return res;

    kerb_car_model m;
    memset(&m, 0, sizeof m);
    m.def = *def;
    m.drag_constant =
        kerb_drag_constant(def->resistance.drag_coefficient, def->resistance.frontal_area, def->resistance.air_density);
    kerb_load_static_axles(def->body.mass, def->body.gravity, def->body.cg_to_front_axle, def->body.cg_to_rear_axle,
                           &m.static_axle_load_front, &m.static_axle_load_rear);
    m.wheelbase = def->body.cg_to_front_axle + def->body.cg_to_rear_axle;
    const kerb_tyre_def *tyres[2] = {&def->front_tyre, &def->rear_tyre};
    for (int a = 0; a < 2; ++a) kerb_tyre_peaks(tyres[a], &m.peak_slip_ratio[a], &m.peak_slip_angle[a]);
    for (int a = 0; a < 2; ++a) m.internal.tan_peak_slip_angle[a] = kerb_tan(m.peak_slip_angle[a]);
    switch (def->driveline.layout) {
    case KERB_DRIVE_FRONT:
        m.axle_drive_share[0] = 1.0;
        m.axle_drive_share[1] = 0.0;
        break;
    case KERB_DRIVE_ALL:
        m.axle_drive_share[0] = def->driveline.awd_front_share;
        m.axle_drive_share[1] = 1.0 - def->driveline.awd_front_share;
        break;
    case KERB_DRIVE_REAR:
    default:
        m.axle_drive_share[0] = 0.0;
        m.axle_drive_share[1] = 1.0;
        break;
    }
    m.internal.magic = KERB_MODEL_MAGIC;
    m.internal.drive_radius =
        m.axle_drive_share[0] * def->front_tyre.radius + m.axle_drive_share[1] * def->rear_tyre.radius;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) m.wheel_offset[i] = kerb_model_wheel_offset(&m, i);
    for (int a = 0; a < 2; ++a) {
        m.internal.inv_peak_slip_ratio[a] = 1.0 / m.peak_slip_ratio[a];
        m.internal.inv_tan_peak_slip_angle[a] = 1.0 / m.internal.tan_peak_slip_angle[a];
        kerb_tyre_peak_scales(tyres[a], m.peak_slip_ratio[a], m.peak_slip_angle[a], m.internal.tyre_peak_scale[a]);
    }
    *model = m;
    return KERB_OK;
}
