/* SPDX-License-Identifier: MIT */
/* The spec sheet: standard road-test manoeuvres on kerb's own integrator. */
#include <string.h>

#include "kerb/kerb_report.h"
#include "kerb_internal.h"

#define REPORT_HZ 120.0
#define MPH 0.44704

static double wrap_angle(double a) {
    while (a > KERB_PI) a -= 2.0 * KERB_PI;
    while (a <= -KERB_PI) a += 2.0 * KERB_PI;
    return a;
}

/* A car already rolling at `speed` in the gear the automatic would pick. */
static void rolling_start(kerb_car *car, const kerb_car_model *m, double speed) {
    kerb_car_init(car, m, kerb_v2(0.0, 0.0), 0.0);
    kerb_car_set_rolling(car, speed);
}

static double stopping_distance(const kerb_car_model *m, double speed) {
    kerb_car car;
    rolling_start(&car, m, speed);
    kerb_car_input in = kerb_default_input();
    in.brake = 1.0;
    for (int i = 0; i < (int)(REPORT_HZ * 30.0); ++i) {
        if (kerb_car_step(&car, &in, 1.0 / REPORT_HZ) != KERB_OK) return -1.0;
        if (kerb_car_local_velocity(&car).x < 0.01) return car.body.position.x;
    }
    return -1.0;
}

double kerb_spec_skidpad_g(const kerb_car_model *model, double radius) {
    if (!model || !kerb_model_ok(model) || !(radius > 0.0)) return -1.0;
    const double L = model->wheelbase, g = model->def.body.gravity;
    kerb_car car;
    rolling_start(&car, model, sqrt(0.4 * g * radius));
    car.body.yaw_rate = car.body.velocity.x / radius;
    const double hz = REPORT_HZ, dt = 1.0 / hz;
    /* A driver circles counter-clockwise around (0, radius): steering holds
     * the line (feed-forward L/R plus radial and course corrections), and
     * the target speed creeps up while the line holds, down when it doesn't. */
    double target = sqrt(0.4 * g * radius), best = 0.0, window_sum = 0.0; /* start at 0.4 g */
    int window_n = 0;
    const int window = (int)(2.0 * hz);
    kerb_car_input in = kerb_default_input();
    for (int i = 0; i < (int)(hz * 120.0); ++i) {
        const kerb_vec2 p = kerb_v2(car.body.position.x, car.body.position.y - radius);
        const double dist = kerb_v2_length(p);
        const double tangent = kerb_atan2(p.y, p.x) + 0.5 * KERB_PI;
        const double speed = kerb_car_speed(&car);
        const double course = speed > 0.5 ? kerb_atan2(car.body.velocity.y, car.body.velocity.x) : car.body.heading;
        const double radial_error = dist - radius; /* > 0: drifting wide */
        const double course_error = wrap_angle(course - tangent);
        const double angle = kerb_atan(L / radius) + 0.08 * radial_error - 0.8 * course_error;
        in.steer = kerb_clamp(angle / model->def.steering.max_angle, -1.0, 1.0);
        if (radial_error < 0.5)
            target += 0.15 * dt;
        else
            target -= 0.3 * dt;
        in.throttle = kerb_clamp(0.4 * (target - speed) + 0.2, 0.0, 1.0);
        in.brake = speed > target + 1.0 ? 0.3 : 0.0;
        if (kerb_car_step(&car, &in, dt) != KERB_OK) return -1.0;
        /* Steady means on the line for a whole 2 s window. */
        if (fabs(radial_error) < 0.5 && i > (int)(10.0 * hz)) {
            window_sum += speed * speed / dist;
            if (++window_n == window) {
                best = kerb_max(best, window_sum / window / g);
                window_sum = 0.0;
                window_n = 0;
            }
        } else {
            window_sum = 0.0;
            window_n = 0;
        }
    }
    return best;
}

kerb_result kerb_spec_sheet_measure(const kerb_car_model *model, kerb_spec_sheet *sheet) {
    if (!model || !sheet) return KERB_ERROR_NULL_ARGUMENT;
    if (!kerb_model_ok(model)) return KERB_ERROR_UNINITIALIZED;
    kerb_spec_sheet s;
    memset(&s, 0, sizeof s);
    s.zero_to_60mph = s.zero_to_100kmh = s.quarter_mile_time = s.quarter_mile_speed = -1.0;

    /* Standing start. A test driver feeds in the throttle to just below
     * wheelspin; full-strength traction control stands in for that foot. */
    kerb_car_model launch = *model;
    launch.def.assists.traction_control = 1.0;
    kerb_car car;
    kerb_car_init(&car, &launch, kerb_v2(0.0, 0.0), 0.0);
    kerb_car_input in = kerb_default_input();
    in.throttle = 1.0;
    const double dt = 1.0 / REPORT_HZ;
    double prev_v = 0.0, prev_x = 0.0, settled_for = 0.0, rollout = -1.0;
    for (int i = 0; i < (int)(REPORT_HZ * 300.0); ++i) {
        if (kerb_car_step(&car, &in, dt) != KERB_OK) return KERB_ERROR_INVALID_STATE;
        const double v = kerb_car_local_velocity(&car).x, x = car.body.position.x, t = car.time;
        /* Crossings are interpolated within the step. Like the magazines'
         * and the drag strip's timing, the clock starts after the first foot
         * (0.3048 m) of roll-out. */
        if (rollout < 0.0 && x >= 0.3048) rollout = t - dt * (x - 0.3048) / (x - prev_x);
        if (s.zero_to_60mph < 0.0 && v >= 60.0 * MPH)
            s.zero_to_60mph = t - dt * (v - 60.0 * MPH) / (v - prev_v) - rollout;
        if (s.zero_to_100kmh < 0.0 && v >= 100.0 / 3.6)
            s.zero_to_100kmh = t - dt * (v - 100.0 / 3.6) / (v - prev_v) - rollout;
        if (s.quarter_mile_time < 0.0 && x >= 402.336 + 0.3048) {
            const double f = (x - 402.336 - 0.3048) / (x - prev_x);
            s.quarter_mile_time = t - dt * f - rollout;
            s.quarter_mile_speed = v - f * (v - prev_v);
        }
        /* Top speed: settled when it gains under 1 mm/s per second. */
        settled_for = fabs(v - prev_v) < 0.001 * dt ? settled_for + dt : 0.0;
        prev_v = v;
        prev_x = x;
        if (settled_for > 3.0 && s.quarter_mile_time > 0.0) break;
    }
    s.top_speed = kerb_car_local_velocity(&car).x;
    s.top_speed_gear = car.gear;

    s.braking_100kmh = stopping_distance(model, 100.0 / 3.6);
    s.braking_60mph = stopping_distance(model, 60.0 * MPH);
    s.skidpad_g = kerb_spec_skidpad_g(model, 45.72); /* the road tests' 300 ft (91.4 m) circle */

    const kerb_engine_def *e = &model->def.engine;
    const kerb_gearbox_def *g = &model->def.gearbox;
    s.gear_count = g->gear_count;
    for (int k = 0; k < KERB_SPEC_RPM_SAMPLES; ++k) {
        const double rpm = e->idle_rpm + (e->limiter_rpm - e->idle_rpm) * k / (KERB_SPEC_RPM_SAMPLES - 1);
        s.rpm[k] = rpm;
        const double engine_nm = kerb_engine_torque(e, rpm, 1.0);
        for (int gear = 1; gear <= g->gear_count; ++gear) {
            s.wheel_torque_nm[gear - 1][k] =
                engine_nm * kerb_gearbox_ratio(g, gear) * g->final_drive_ratio * g->efficiency;
            s.wheel_power_kw[gear - 1][k] = kerb_power_kw(engine_nm, rpm) * g->efficiency;
        }
    }
    *sheet = s;
    return KERB_OK;
}
