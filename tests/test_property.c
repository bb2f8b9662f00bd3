/* SPDX-License-Identifier: MIT */
/*
 * Property test: from random states and under random inputs, kerb never
 * produces NaN, infinity, absurd speeds or absurd yaw rates.
 *
 * Episodes: a car def (the C5 preset, variations of it, and the bundled car
 * files when kerb_io is built), a random state (speed in any direction up to
 * 90 m/s, any heading, yaw rate up to 6 rad/s, wheel spins up to 400 rad/s,
 * engine speed, gear, steering, load-transfer state), then a run of steps
 * with random inputs held for random spells: throttle, brake, steer and
 * handbrake including out-of-range values, gear requests from INT_MIN to
 * INT_MAX and the automatic box, mostly at 60 Hz with some other time steps.
 * After every step the whole state must be finite, speed <= 150 m/s and
 * |yaw rate| <= 30 rad/s; each step must succeed (inputs outside their
 * ranges are clamped, not refused).
 *
 * 1,000,000 steps in all, fewer under AddressSanitizer (100,000); the
 * environment variable KERB_PROPERTY_STEPS overrides the count.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kerb_test.h"
#include "kerb/kerb.h"
#ifdef KERB_PROPERTY_WITH_IO
#include "kerb/kerb_io.h"
#endif

#if defined(__SANITIZE_ADDRESS__)
#define PROPERTY_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PROPERTY_SANITIZED 1
#endif
#endif
#ifndef PROPERTY_SANITIZED
#define PROPERTY_SANITIZED 0
#endif

#define MAX_SPEED 150.0   /* m/s */
#define MAX_YAW_RATE 30.0 /* rad/s */
#define MAX_DEFS 24

static kerb_car_def defs[MAX_DEFS];
static const char *def_names[MAX_DEFS];
static int def_count;

/* xorshift64*: fixed seed, so a failure reproduces. */

static void add_def(const kerb_car_def *d, const char *name) {
    if (def_count >= MAX_DEFS) return;
    if (kerb_car_def_validate(d, NULL) != KERB_OK) {
        print_message("skipping invalid variation %s\n", name);
        return;
    }
    defs[def_count] = *d;
    def_names[def_count] = name;
    ++def_count;
}

static void build_defs(void) {
    const kerb_car_def c5 = kerb_corvette_c5_def();
    kerb_car_def d;
    add_def(&c5, "c5");
    d = c5;
    d.front_tyre.model = d.rear_tyre.model = KERB_TYRE_PACEJKA;
    add_def(&d, "c5 pacejka");
    d = c5;
    d.driveline.layout = KERB_DRIVE_FRONT;
    d.driveline.differential = KERB_DIFF_LOCKED;
    add_def(&d, "c5 front locked");
    d = c5;
    d.driveline.layout = KERB_DRIVE_ALL;
    d.driveline.differential = KERB_DIFF_LIMITED_SLIP;
    add_def(&d, "c5 awd lsd");
    d = c5;
    d.assists.abs = d.assists.traction_control = d.assists.stability = 1.0;
    add_def(&d, "c5 all assists");
    d = c5;
    d.assists.grip_multiplier = 0.1;
    add_def(&d, "c5 ice grip");
    d = c5;
    d.assists.grip_multiplier = 3.0;
    d.front_tyre.friction = d.rear_tyre.friction = 1.6;
    add_def(&d, "c5 sticky");
    d = c5;
    d.max_substep = 1.0 / 60.0;
    add_def(&d, "c5 one substep");
    d = c5;
    d.gearbox.shift_time = 0.0;
    d.body.load_transfer_time = 0.01;
    d.body.cg_height = 0.9;
    add_def(&d, "c5 tall fast transfer");
    d = c5;
    d.body.mass = 600.0;
    d.body.yaw_inertia = 400.0;
    add_def(&d, "c5 light");
    d = kerb_default_car_def();
    add_def(&d, "default");
#ifdef KERB_PROPERTY_WITH_IO
    static const char *const files[] = {"corvette_c5.ini", "golf_gti_mk4.ini", "kart_kz2.ini"};
    static char paths[3][512];
    for (int i = 0; i < 3; ++i) {
        snprintf(paths[i], sizeof paths[i], "%s/%s", KERB_PROPERTY_CARS, files[i]);
        kerb_io_error err;
        if (kerb_io_car_load(paths[i], &d, NULL, &err) == KERB_IO_OK) {
            add_def(&d, files[i]);
            d.max_substep = 1.0 / 60.0;
            add_def(&d, files[i]); /* and at one sub-step per 60 Hz step */
        } else {
            print_message("cannot load %s: %s\n", paths[i], err.message);
        }
    }
#endif
}

static double random_control(double lo, double hi) {
    switch (kt_rng_int(10)) {
    case 0:
        return lo;
    case 1:
        return hi;
    case 2:
        return kt_rng_range(-3.0, 3.0); /* out of range, clamped */
    case 3:
        return kt_rng_int(2) ? 1e300 : -1e300;
    default:
        return kt_rng_range(lo, hi);
    }
}

static int random_gear(int gear_count) {
    switch (kt_rng_int(12)) {
    case 0:
        return INT_MIN;
    case 1:
        return INT_MAX;
    case 2:
        return kt_rng_int(200) - 100;
    case 3:
        return KERB_GEAR_REVERSE;
    case 4:
        return KERB_GEAR_NEUTRAL;
    case 5:
    case 6:
        return 1 + kt_rng_int(gear_count);
    default:
        return KERB_GEAR_AUTOMATIC;
    }
}

static void randomise_state(kerb_car *car, int gear_count) {
    const double speed = kt_rng_int(8) == 0 ? 0.0 : kt_rng_range(0.0, 90.0);
    const double dir = kt_rng_range(-3.14159265, 3.14159265);
    car->body.heading = kt_rng_range(-3.14159265, 3.14159265);
    car->body.velocity.x = speed * cos(dir);
    car->body.velocity.y = speed * sin(dir);
    car->body.yaw_rate = kt_rng_int(4) == 0 ? 0.0 : kt_rng_range(-6.0, 6.0);
    for (int w = 0; w < KERB_WHEEL_COUNT; ++w)
        car->wheels[w].spin = kt_rng_int(3) == 0 ? speed / 0.33 : kt_rng_range(-400.0, 400.0);
    const kerb_car_def *d = &car->model->def;
    car->engine_rpm = kt_rng_range(d->engine.idle_rpm, d->engine.limiter_rpm);
    car->gear = kt_rng_int(gear_count + 2) - 1;
    car->target_gear = car->gear;
    car->steer_angle = kt_rng_range(-d->steering.max_angle, d->steering.max_angle);
    car->internal.acceleration_local.x = kt_rng_range(-15.0, 15.0);
    car->internal.acceleration_local.y = kt_rng_range(-15.0, 15.0);
}

static int state_ok(const kerb_car *car, char *why, size_t size) {
    const kerb_body_state *b = &car->body;
    const double v[] = {b->position.x,
                        b->position.y,
                        b->heading,
                        b->velocity.x,
                        b->velocity.y,
                        b->yaw_rate,
                        car->engine_rpm,
                        car->engine_torque,
                        car->clutch_slip,
                        car->shift_timer,
                        car->steer_angle,
                        car->internal.acceleration_local.x,
                        car->internal.acceleration_local.y,
                        car->time};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i)
        if (!isfinite(v[i])) {
            snprintf(why, size, "state value %zu is %g", i, v[i]);
            return 0;
        }
    for (int w = 0; w < KERB_WHEEL_COUNT; ++w) {
        const kerb_wheel_state *ws = &car->wheels[w];
        const double wv[] = {ws->spin,       ws->rotation,   ws->steer_angle, ws->load,         ws->slip_ratio,
                             ws->slip_angle, ws->force_long, ws->force_lat,   ws->drive_torque, ws->brake_torque};
        for (size_t i = 0; i < sizeof wv / sizeof wv[0]; ++i)
            if (!isfinite(wv[i])) {
                snprintf(why, size, "wheel %d value %zu is %g", w, i, wv[i]);
                return 0;
            }
    }
    const double speed = hypot(b->velocity.x, b->velocity.y);
    if (speed > MAX_SPEED) {
        snprintf(why, size, "speed %g m/s", speed);
        return 0;
    }
    if (fabs(b->yaw_rate) > MAX_YAW_RATE) {
        snprintf(why, size, "yaw rate %g rad/s", b->yaw_rate);
        return 0;
    }
    return 1;
}

static long steps_wanted(void) {
    const char *env = getenv("KERB_PROPERTY_STEPS");
    if (env && *env) {
        const long n = strtol(env, NULL, 10);
        if (n > 0) return n;
    }
    return PROPERTY_SANITIZED ? 100000L : 1000000L;
}

static void test_random_states_and_inputs(void **unused) {
    (void)unused;
    build_defs();
    assert_true(def_count >= 8);
    kerb_car_model *models = calloc((size_t)def_count, sizeof *models);
    assert_non_null(models);
    for (int i = 0; i < def_count; ++i) assert_int_equal(kerb_car_model_init(&models[i], &defs[i], NULL), KERB_OK);

    const long total = steps_wanted();
    long steps = 0, episodes = 0;
    double top_speed = 0.0, top_yaw = 0.0;
    while (steps < total) {
        const int which = kt_rng_int(def_count);
        kerb_car car;
        const kerb_vec2 pos = {kt_rng_range(-1e4, 1e4), kt_rng_range(-1e4, 1e4)};
        assert_int_equal(kerb_car_init(&car, &models[which], pos, 0.0), KERB_OK);
        randomise_state(&car, defs[which].gearbox.gear_count);
        char why[160];
        if (!state_ok(&car, why, sizeof why)) fail_msg("bad start state: %s", why);
        /* Mostly 60 Hz; sometimes a game running at another fixed rate. */
        double dt = 1.0 / 60.0;
        const int pick = kt_rng_int(10);
        if (pick == 0)
            dt = kt_rng_range(1e-4, 1.0 / 30.0);
        else if (pick == 1)
            dt = 1.0 / 30.0;
        else if (pick == 2)
            dt = 1.0 / 144.0;
        const long length = 200 + kt_rng_int(400);
        kerb_car_input in = kerb_default_input();
        int hold = 0;
        for (long k = 0; k < length && steps < total; ++k, ++steps) {
            if (hold-- <= 0) {
                hold = kt_rng_int(4) == 0 ? 0 : kt_rng_int(90);
                in.throttle = random_control(0.0, 1.0);
                in.brake = kt_rng_int(3) == 0 ? random_control(0.0, 1.0) : 0.0;
                in.steer = random_control(-1.0, 1.0);
                in.handbrake = kt_rng_int(6) == 0 ? random_control(0.0, 1.0) : 0.0;
                in.gear = random_gear(defs[which].gearbox.gear_count);
            }
            const kerb_result r = kerb_car_step(&car, &in, dt);
            if (r != KERB_OK)
                fail_msg("%s, episode %ld step %ld (dt %g): %s", def_names[which], episodes, k, dt,
                         kerb_result_string(r));
            if (!state_ok(&car, why, sizeof why))
                fail_msg("%s, episode %ld step %ld (dt %g): %s (throttle %g brake %g steer %g "
                         "handbrake %g gear %d)",
                         def_names[which], episodes, k, dt, why, in.throttle, in.brake, in.steer, in.handbrake,
                         in.gear);
            const double v = kerb_car_speed(&car);
            if (v > top_speed) top_speed = v;
            if (fabs(car.body.yaw_rate) > top_yaw) top_yaw = fabs(car.body.yaw_rate);
        }
        ++episodes;
    }
    print_message("%ld steps in %ld episodes over %d car defs; top speed %.2f m/s, top |yaw rate| "
                  "%.3f rad/s\n",
                  steps, episodes, def_count, top_speed, top_yaw);
    free(models);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_states_and_inputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
