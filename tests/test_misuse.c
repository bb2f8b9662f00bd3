/* SPDX-License-Identifier: MIT */
/*
 * API misuse: NULL pointers, never-initialised (garbage) defs, models and
 * cars, bad time steps, NaN and infinite inputs and states. Each call must
 * return the documented error, never crash, and leave its outputs and the
 * car exactly as they were (compared byte for byte).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "kerb/kerb.h"
#include "kerb/kerb_loop.h"
#include "kerb/kerb_track.h"
#ifdef KERB_MISUSE_WITH_IO
#include "kerb/kerb_io.h"
#endif
#ifdef KERB_MISUSE_WITH_BOX2D
#include "kerb/kerb_box2d.h"
#endif

static kerb_car_model model;

static int setup(void **state) {
    (void)state;
    const kerb_car_def def = kerb_corvette_c5_def();
    return kerb_car_model_init(&model, &def, NULL) == KERB_OK ? 0 : -1;
}

/* A car in motion, so that an unwanted change would show. */
static kerb_car moving_car(void) {
    kerb_car car;
    const kerb_vec2 pos = {3.0, -2.0};
    assert_int_equal(kerb_car_init(&car, &model, pos, 0.4), KERB_OK);
    assert_int_equal(kerb_car_set_rolling(&car, 20.0), KERB_OK);
    kerb_car_input in = kerb_default_input();
    in.throttle = 0.7;
    in.steer = 0.3;
    for (int i = 0; i < 30; ++i) assert_int_equal(kerb_car_step(&car, &in, 1.0 / 60.0), KERB_OK);
    return car;
}

/* Fills memory with a byte pattern: what an uninitialised struct may hold. */
static void garbage(void *p, size_t n, unsigned char seed) {
    unsigned char *b = p;
    for (size_t i = 0; i < n; ++i) b[i] = (unsigned char)(seed + 37u * (unsigned)i);
}

static const double bad_dts[] = {0.0, -0.0, -1.0 / 60.0, 10.0, KERB_MAX_DT * 1.000001, 1e300};

static void test_step_bad_dt(void **unused) {
    (void)unused;
    kerb_car car = moving_car();
    const kerb_car before = car;
    const kerb_car_input in = kerb_default_input();
    for (size_t i = 0; i < sizeof bad_dts / sizeof bad_dts[0]; ++i) {
        assert_int_equal(kerb_car_step(&car, &in, bad_dts[i]), KERB_ERROR_INVALID_DT);
        assert_int_equal(kerb_car_step_on(&car, &in, NULL, bad_dts[i]), KERB_ERROR_INVALID_DT);
    }
    assert_int_equal(kerb_car_step(&car, &in, NAN), KERB_ERROR_INVALID_DT);
    assert_int_equal(kerb_car_step(&car, &in, INFINITY), KERB_ERROR_INVALID_DT);
    assert_int_equal(kerb_car_step(&car, &in, -INFINITY), KERB_ERROR_INVALID_DT);
    assert_memory_equal(&car, &before, sizeof car);
    /* The largest accepted step works. */
    assert_int_equal(kerb_car_step(&car, &in, KERB_MAX_DT), KERB_OK);
}

static void test_step_bad_input(void **unused) {
    (void)unused;
    kerb_car car = moving_car();
    const kerb_car before = car;
    const double bad[] = {NAN, INFINITY, -INFINITY};
    for (size_t i = 0; i < 3; ++i) {
        for (int field = 0; field < 4; ++field) {
            kerb_car_input in = kerb_default_input();
            double *f[4] = {&in.throttle, &in.brake, &in.steer, &in.handbrake};
            *f[field] = bad[i];
            assert_int_equal(kerb_car_step(&car, &in, 1.0 / 60.0), KERB_ERROR_INVALID_INPUT);
            kerb_car_forces out;
            memset(&out, 0x3c, sizeof out);
            const kerb_car_forces out_before = out;
            assert_int_equal(kerb_car_compute_forces(&car, &car.body, &in, NULL, 1.0 / 60.0, &out),
                             KERB_ERROR_INVALID_INPUT);
            assert_memory_equal(&out, &out_before, sizeof out);
        }
    }
    assert_memory_equal(&car, &before, sizeof car);
    /* Out-of-range but finite values are clamped, not refused. */
    kerb_car_input wild = kerb_default_input();
    wild.throttle = 1e300;
    wild.brake = -5.0;
    wild.steer = -1e300;
    wild.handbrake = 7.0;
    wild.gear = -1000;
    assert_int_equal(kerb_car_step(&car, &wild, 1.0 / 60.0), KERB_OK);
    wild.gear = 1000;
    assert_int_equal(kerb_car_step(&car, &wild, 1.0 / 60.0), KERB_OK);
}

static void test_step_bad_surfaces(void **unused) {
    (void)unused;
    kerb_car car = moving_car();
    const kerb_car before = car;
    const kerb_car_input in = kerb_default_input();
    const double bad[] = {NAN, INFINITY, -0.5};
    for (size_t i = 0; i < 3; ++i) {
        kerb_surface_contact s;
        for (int w = 0; w < KERB_WHEEL_COUNT; ++w) s.grip[w] = s.rolling[w] = 1.0;
        s.grip[i % 4] = bad[i];
        assert_int_equal(kerb_car_step_on(&car, &in, &s, 1.0 / 60.0), KERB_ERROR_INVALID_INPUT);
        for (int w = 0; w < KERB_WHEEL_COUNT; ++w) s.grip[w] = 1.0;
        s.rolling[(i + 1) % 4] = bad[i];
        assert_int_equal(kerb_car_step_on(&car, &in, &s, 1.0 / 60.0), KERB_ERROR_INVALID_INPUT);
        kerb_car_forces out;
        assert_int_equal(kerb_car_compute_forces(&car, &car.body, &in, &s, 1.0 / 60.0, &out), KERB_ERROR_INVALID_INPUT);
    }
    assert_memory_equal(&car, &before, sizeof car);
}

static void test_null_arguments(void **unused) {
    (void)unused;
    kerb_car car = moving_car();
    const kerb_car before = car;
    const kerb_car_input in = kerb_default_input();
    const kerb_vec2 origin = {0.0, 0.0};
    kerb_car_forces out;
    assert_int_equal(kerb_car_step(NULL, &in, 1.0 / 60.0), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_step(&car, NULL, 1.0 / 60.0), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_step_on(NULL, &in, NULL, 1.0 / 60.0), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_step_on(&car, NULL, NULL, 1.0 / 60.0), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_compute_forces(NULL, &car.body, &in, NULL, 1.0 / 60.0, &out), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_compute_forces(&car, NULL, &in, NULL, 1.0 / 60.0, &out), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_compute_forces(&car, &car.body, NULL, NULL, 1.0 / 60.0, &out), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_compute_forces(&car, &car.body, &in, NULL, 1.0 / 60.0, NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_memory_equal(&car, &before, sizeof car);
    assert_int_equal(kerb_car_init(NULL, &model, origin, 0.0), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_init(&car, NULL, origin, 0.0), KERB_ERROR_NULL_ARGUMENT);
    assert_memory_equal(&car, &before, sizeof car);
    assert_int_equal(kerb_car_set_rolling(NULL, 1.0), KERB_ERROR_NULL_ARGUMENT);

    kerb_car_model m;
    garbage(&m, sizeof m, 9);
    const kerb_car_model m_before = m;
    const kerb_car_def def = kerb_corvette_c5_def();
    kerb_error err;
    assert_int_not_equal(kerb_car_model_init(NULL, &def, &err), KERB_OK);
    assert_int_not_equal(kerb_car_model_init(&m, NULL, &err), KERB_OK);
    assert_int_not_equal(kerb_car_model_init(&m, NULL, NULL), KERB_OK);
    assert_memory_equal(&m, &m_before, sizeof m);
    assert_int_not_equal(kerb_car_def_validate(NULL, NULL), KERB_OK);
    assert_non_null(kerb_result_string((kerb_result)-7));
    assert_non_null(kerb_result_string((kerb_result)9999));
    (void)kerb_car_checksum(NULL);
}

/* A negative car count is an invalid input, and its message does not blame
 * a NaN alone. */
static void test_negative_count_message(void **unused) {
    (void)unused;
    const kerb_result r = kerb_cars_step(NULL, NULL, NULL, -1, 1.0 / 60.0, NULL);
    assert_int_equal(r, KERB_ERROR_INVALID_INPUT);
    assert_non_null(strstr(kerb_result_string(r), "count"));
    kerb_car_forces out[1];
    assert_int_equal(kerb_cars_compute_forces(NULL, NULL, NULL, NULL, -1, 1.0 / 60.0, out, NULL),
                     KERB_ERROR_INVALID_INPUT);
}

static void test_garbage_def(void **unused) {
    (void)unused;
    for (unsigned char seed = 0; seed < 64; ++seed) {
        kerb_car_def def;
        garbage(&def, sizeof def, seed);
        kerb_car_model m;
        garbage(&m, sizeof m, (unsigned char)(seed + 1u));
        const kerb_car_model m_before = m;
        kerb_error err;
        assert_int_equal(kerb_car_model_init(&m, &def, &err), KERB_ERROR_INVALID_DEF);
        assert_int_equal(err.result, KERB_ERROR_INVALID_DEF);
        assert_non_null(memchr(err.field, '\0', sizeof err.field));
        assert_non_null(memchr(err.message, '\0', sizeof err.message));
        assert_memory_equal(&m, &m_before, sizeof m);
        assert_int_equal(kerb_car_def_validate(&def, NULL), KERB_ERROR_INVALID_DEF);
    }
    /* All-ones bytes (NaN doubles, count -1) and all zeros. */
    kerb_car_def def;
    memset(&def, 0xff, sizeof def);
    assert_int_equal(kerb_car_def_validate(&def, NULL), KERB_ERROR_INVALID_DEF);
    memset(&def, 0, sizeof def);
    assert_int_equal(kerb_car_def_validate(&def, NULL), KERB_ERROR_INVALID_DEF);
}

static void test_garbage_model_and_car(void **unused) {
    (void)unused;
    kerb_car_model m;
    garbage(&m, sizeof m, 3);
    kerb_car car;
    garbage(&car, sizeof car, 5);
    const kerb_car car_before = car;
    const kerb_vec2 origin = {0.0, 0.0};
    /* A model that never went through kerb_car_model_init(). */
    assert_int_equal(kerb_car_init(&car, &m, origin, 0.0), KERB_ERROR_UNINITIALIZED);
    assert_memory_equal(&car, &car_before, sizeof car);
    /* A car that never went through kerb_car_init(). */
    const kerb_car_input in = kerb_default_input();
    kerb_car_forces out;
    const kerb_body_state body = {{0.0, 0.0}, 0.0, {0.0, 0.0}, 0.0};
    for (unsigned char seed = 0; seed < 32; ++seed) {
        garbage(&car, sizeof car, seed);
        const kerb_car before = car;
        assert_int_equal(kerb_car_step(&car, &in, 1.0 / 60.0), KERB_ERROR_UNINITIALIZED);
        assert_int_equal(kerb_car_step_on(&car, &in, NULL, 1.0 / 60.0), KERB_ERROR_UNINITIALIZED);
        assert_int_equal(kerb_car_compute_forces(&car, &body, &in, NULL, 1.0 / 60.0, &out), KERB_ERROR_UNINITIALIZED);
        assert_int_equal(kerb_car_set_rolling(&car, 5.0), KERB_ERROR_UNINITIALIZED);
        kerb_car_pose pose;
        assert_int_equal(kerb_car_pose_get(&car, &pose), KERB_ERROR_UNINITIALIZED);
        assert_memory_equal(&car, &before, sizeof car);
    }
    /* A car whose model was initialised but is garbage now (freed/reused). */
    kerb_car_model m2;
    const kerb_car_def def = kerb_corvette_c5_def();
    assert_int_equal(kerb_car_model_init(&m2, &def, NULL), KERB_OK);
    assert_int_equal(kerb_car_init(&car, &m2, origin, 0.0), KERB_OK);
    garbage(&m2, sizeof m2, 77);
    const kerb_car before = car;
    assert_int_equal(kerb_car_step(&car, &in, 1.0 / 60.0), KERB_ERROR_UNINITIALIZED);
    assert_memory_equal(&car, &before, sizeof car);
}

static void test_bad_states(void **unused) {
    (void)unused;
    kerb_car car = moving_car();
    const kerb_car_input in = kerb_default_input();
    const kerb_vec2 nan_pos = {NAN, 0.0};
    assert_int_equal(kerb_car_init(&car, &model, nan_pos, 0.0), KERB_ERROR_INVALID_STATE);
    car = moving_car();
    assert_int_equal(kerb_car_set_rolling(&car, NAN), KERB_ERROR_INVALID_STATE);
    assert_int_equal(kerb_car_set_rolling(&car, INFINITY), KERB_ERROR_INVALID_STATE);
    /* A body state from a physics engine that went wrong. */
    for (int field = 0; field < 6; ++field) {
        kerb_body_state b = car.body;
        double *f[6] = {&b.position.x, &b.position.y, &b.heading, &b.velocity.x, &b.velocity.y, &b.yaw_rate};
        *f[field] = field % 2 ? INFINITY : NAN;
        const kerb_car before = car;
        kerb_car_forces out;
        memset(&out, 0x11, sizeof out);
        const kerb_car_forces out_before = out;
        assert_int_equal(kerb_car_compute_forces(&car, &b, &in, NULL, 1.0 / 60.0, &out), KERB_ERROR_INVALID_STATE);
        assert_memory_equal(&car, &before, sizeof car);
        assert_memory_equal(&out, &out_before, sizeof out);
    }
    /* A caller wrote NaN into the car: the step refuses and changes nothing. */
    car.body.velocity.x = NAN;
    const kerb_car before = car;
    const kerb_result r = kerb_car_step(&car, &in, 1.0 / 60.0);
    assert_int_not_equal(r, KERB_OK);
    assert_memory_equal(&car, &before, sizeof car);
}

static void test_loop_misuse(void **unused) {
    (void)unused;
    kerb_stepper s;
    kerb_stepper_frame f;
    assert_int_equal(kerb_stepper_init(NULL, 1.0 / 60.0, 8), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_stepper_init_hz(NULL, 60, 8), KERB_ERROR_NULL_ARGUMENT);
    garbage(&s, sizeof s, 1);
    const kerb_stepper s_before = s;
    const double bad[] = {0.0, -1.0, NAN, INFINITY, 1e30};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i)
        assert_int_equal(kerb_stepper_init(&s, bad[i], 8), KERB_ERROR_INVALID_DT);
    assert_int_equal(kerb_stepper_init(&s, 1.0 / 60.0, 0), KERB_ERROR_INVALID_DT);
    assert_int_equal(kerb_stepper_init_hz(&s, 0, 8), KERB_ERROR_INVALID_DT);
    assert_int_equal(kerb_stepper_init_hz(&s, -60, 8), KERB_ERROR_INVALID_DT);
    assert_int_equal(kerb_stepper_init_hz(&s, KERB_STEPPER_MAX_HZ + 1, 8), KERB_ERROR_INVALID_DT);
    assert_memory_equal(&s, &s_before, sizeof s);
    assert_int_equal(kerb_stepper_init_hz(&s, 60, 8), KERB_OK);
    assert_int_equal(kerb_stepper_advance(NULL, 0.016, &f), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_stepper_advance(&s, 0.016, NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_stepper_advance_ns(NULL, 16000000, &f), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_stepper_advance(&s, NAN, &f), KERB_ERROR_INVALID_DT);
    assert_int_equal(f.steps, 0);
    assert_int_equal(kerb_stepper_advance(&s, -1.0, &f), KERB_ERROR_INVALID_DT);
    assert_int_equal(kerb_stepper_advance_ns(&s, -5, &f), KERB_ERROR_INVALID_DT);
    assert_int_equal(kerb_stepper_advance(&s, INFINITY, &f), KERB_ERROR_INVALID_DT);
    assert_int_equal(kerb_stepper_advance(&s, 1e300, &f), KERB_OK); /* clamped, capped */
    assert_true(f.steps <= s.max_steps);
    kerb_stepper_reset(NULL);
    assert_true(kerb_stepper_alpha(NULL) == 0.0);
    (void)kerb_stepper_time(NULL);
    (void)kerb_stepper_dropped_time(NULL);

    const kerb_body_state z = kerb_body_state_lerp(NULL, NULL, 0.5);
    assert_true(z.position.x == 0.0 && z.heading == 0.0);
    kerb_car car = moving_car();
    kerb_car_pose pose;
    assert_int_equal(kerb_car_pose_get(NULL, &pose), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_pose_get(&car, NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_pose_lerp(NULL, &car, 0.5, &pose), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_pose_lerp(&car, NULL, 0.5, &pose), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_pose_lerp(&car, &car, 0.5, NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_car_pose_lerp(&car, &car, NAN, &pose), KERB_OK); /* alpha clamped */

    kerb_input_recorder rec;
    char buf[256];
    const kerb_car_input in = kerb_default_input();
    assert_int_equal(kerb_input_recorder_init(NULL, 60.0, buf, sizeof buf, NULL, 0), KERB_RECORD_NULL_ARGUMENT);
    assert_int_equal(kerb_input_recorder_init(&rec, 60.0, NULL, 0, NULL, 0), KERB_RECORD_NULL_ARGUMENT);
    assert_int_equal(kerb_input_recorder_init(&rec, NAN, buf, sizeof buf, NULL, 0), KERB_RECORD_INVALID_RATE);
    assert_int_equal(kerb_input_recorder_init(&rec, -60.0, buf, sizeof buf, NULL, 0), KERB_RECORD_INVALID_RATE);
    assert_int_equal(kerb_input_recorder_record(NULL, &in), KERB_RECORD_NULL_ARGUMENT);
    assert_int_equal(kerb_input_recorder_finish(NULL), KERB_RECORD_NULL_ARGUMENT);
    assert_true(kerb_input_recorder_duration(NULL) == 0.0);
    assert_int_equal(kerb_input_recorder_init(&rec, 60.0, buf, sizeof buf, NULL, 0), KERB_RECORD_OK);
    assert_int_equal(kerb_input_recorder_record(&rec, NULL), KERB_RECORD_NULL_ARGUMENT);
    kerb_car_input nan_in = in;
    nan_in.steer = NAN;
    assert_int_equal(kerb_input_recorder_record(&rec, &nan_in), KERB_RECORD_INVALID_INPUT);
    assert_non_null(kerb_record_result_string((kerb_record_result)12345));
}

static void test_track_misuse(void **unused) {
    (void)unused;
    const kerb_vec2 p = {1.0, 2.0};
    assert_int_equal(kerb_track_surface_at(NULL, p), KERB_SURFACE_ASPHALT);
    assert_non_null(kerb_surface_name((kerb_surface_type)99));
    const kerb_surface s = kerb_surface_of((kerb_surface_type)-3);
    assert_true(s.grip == 1.0 && s.rolling == 1.0);
    /* A zone whose span lies outside the points is skipped. */
    static kerb_track t;
    memset(&t, 0, sizeof t);
    t.point_count = 3;
    t.zone_count = 1;
    t.zones[0].span.first = 2;
    t.zones[0].span.count = 50;
    t.zones[0].surface = KERB_SURFACE_ICE;
    t.default_surface = KERB_SURFACE_GRASS;
    assert_int_equal(kerb_track_surface_at(&t, p), KERB_SURFACE_GRASS);
}

#ifdef KERB_MISUSE_WITH_IO
static void test_io_misuse(void **unused) {
    (void)unused;
    static const char text[] = "garbage";
    kerb_car_def def;
    kerb_io_error err;
    kerb_input_script script;
    static kerb_track track;
    assert_int_equal(kerb_io_car_parse(NULL, 10, "x", &def, NULL, &err), KERB_IO_ERROR_ARGUMENT);
    assert_int_equal(kerb_io_car_parse(text, sizeof text - 1, "x", NULL, NULL, &err), KERB_IO_ERROR_ARGUMENT);
    assert_int_equal(kerb_io_car_parse(NULL, 0, NULL, NULL, NULL, NULL), KERB_IO_ERROR_ARGUMENT);
    assert_int_equal(kerb_io_car_load(NULL, &def, NULL, &err), KERB_IO_ERROR_ARGUMENT);
    assert_int_equal(kerb_io_car_load("/nonexistent/kerb/car.ini", &def, NULL, &err), KERB_IO_ERROR_OPEN);
    memset(&script, 0, sizeof script);
    assert_int_equal(kerb_input_script_parse(NULL, 10, "x", &script, &err), KERB_IO_ERROR_ARGUMENT);
    assert_int_equal(kerb_input_script_parse(text, sizeof text - 1, "x", NULL, &err), KERB_IO_ERROR_ARGUMENT);
    assert_int_equal(kerb_input_script_load(NULL, &script, &err), KERB_IO_ERROR_ARGUMENT);
    assert_null(script.rows);
    kerb_input_script_free(NULL);
    kerb_car_input out;
    assert_int_equal(kerb_input_script_sample(NULL, 1.0, &out), -1);
    assert_int_equal(kerb_input_script_sample(&script, 1.0, NULL), -1);
    assert_true(kerb_input_script_end_time(NULL) == 0.0);
    assert_int_equal(kerb_io_track_parse(NULL, 10, "x", &track, &err), KERB_IO_ERROR_ARGUMENT);
    assert_int_equal(kerb_io_track_parse(text, sizeof text - 1, "x", NULL, &err), KERB_IO_ERROR_ARGUMENT);
    assert_int_equal(kerb_io_track_load(NULL, &track, &err), KERB_IO_ERROR_ARGUMENT);
    assert_non_null(kerb_io_result_string((kerb_io_result)77));
    /* Garbage text: refused, outputs untouched. */
    garbage(&def, sizeof def, 4);
    const kerb_car_def def_before = def;
    char junk[300];
    garbage(junk, sizeof junk, 200);
    assert_int_equal(kerb_io_car_parse(junk, sizeof junk, NULL, &def, NULL, NULL), KERB_IO_ERROR_PARSE);
    assert_memory_equal(&def, &def_before, sizeof def);
}
#endif

#ifdef KERB_MISUSE_WITH_BOX2D
static void test_box2d_misuse(void **unused) {
    (void)unused;
    assert_null(kerb_b2_world_create(NULL));
    kerb_b2_world_def bad = kerb_b2_default_world_def();
    bad.velocity_iterations = 0;
    assert_null(kerb_b2_world_create(&bad));
    bad = kerb_b2_default_world_def();
    bad.car_friction = NAN;
    assert_null(kerb_b2_world_create(&bad));
    kerb_b2_world_destroy(NULL);
    const kerb_car_input in = kerb_default_input();
    assert_int_equal(kerb_b2_world_step(NULL, &in, 1.0 / 60.0, 0), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_b2_world_set_track(NULL, NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_null(kerb_b2_car_add(NULL, NULL));
    assert_int_equal(kerb_b2_car_remove(NULL, NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_null(kerb_b2_world_car(NULL, 0));
    assert_null(kerb_b2_car_kerb(NULL));
    assert_null(kerb_b2_world_track(NULL));
    assert_null(kerb_b2_world_b2world(NULL));
    assert_null(kerb_b2_car_b2body(NULL));
    assert_int_equal(kerb_b2_car_set_state(NULL, NULL), KERB_ERROR_NULL_ARGUMENT);
    (void)kerb_b2_car_state(NULL);
    (void)kerb_b2_car_last_forces(NULL);
    kerb_surface_type types[KERB_WHEEL_COUNT];
    kerb_b2_car_surfaces(NULL, types);
    const kerb_b2_hit h = kerb_b2_world_hit(NULL, 0);
    assert_int_equal(h.car, -1);

    const kerb_b2_world_def wd = kerb_b2_default_world_def();
    kerb_b2_world *world = kerb_b2_world_create(&wd);
    assert_non_null(world);
    assert_null(kerb_b2_car_add(world, NULL));
    kerb_car garbage_car;
    garbage(&garbage_car, sizeof garbage_car, 42);
    assert_null(kerb_b2_car_add(world, &garbage_car));
    /* At rest, so that the speed cap never raises the sub-step count. */
    kerb_car car;
    const kerb_vec2 origin = {0.0, 0.0};
    assert_int_equal(kerb_car_init(&car, &model, origin, 0.0), KERB_OK);
    kerb_b2_car *body = kerb_b2_car_add(world, &car);
    assert_non_null(body);
    assert_null(kerb_b2_car_add(world, &car)); /* already in the world */
    assert_null(kerb_b2_world_car(world, -1));
    assert_null(kerb_b2_world_car(world, 1));
    assert_int_equal(kerb_b2_world_step(world, NULL, 1.0 / 60.0, 0), KERB_ERROR_NULL_ARGUMENT);
    const kerb_body_state before = kerb_b2_car_state(body);
    /* With one sub-step every bad dt is refused; with the world's rule a
     * long dt (10 s) is split into up to KERB_B2_MAX_SUBSTEPS and accepted
     * while dt / substeps <= KERB_MAX_DT, so only the others are errors. */
    for (size_t i = 0; i < sizeof bad_dts / sizeof bad_dts[0]; ++i)
        assert_int_equal(kerb_b2_world_step(world, &in, bad_dts[i], 1), KERB_ERROR_INVALID_DT);
    const double bad_any[] = {0.0, -1.0, NAN, INFINITY, -INFINITY, 1e300, KERB_MAX_DT * KERB_B2_MAX_SUBSTEPS * 1.01};
    for (size_t i = 0; i < sizeof bad_any / sizeof bad_any[0]; ++i)
        assert_int_equal(kerb_b2_world_step(world, &in, bad_any[i], 0), KERB_ERROR_INVALID_DT);
    kerb_car_input nan_in = in;
    nan_in.throttle = NAN;
    assert_int_equal(kerb_b2_world_step(world, &nan_in, 1.0 / 60.0, 0), KERB_ERROR_INVALID_INPUT);
    assert_int_equal(kerb_b2_world_step(world, &in, 1.0 / 60.0, -1), KERB_ERROR_INVALID_INPUT);
    assert_int_equal(kerb_b2_world_step(world, &in, 1.0 / 60.0, KERB_B2_MAX_SUBSTEPS + 1), KERB_ERROR_INVALID_INPUT);
    const kerb_body_state after = kerb_b2_car_state(body);
    assert_memory_equal(&before, &after, sizeof before);
    kerb_body_state nan_state = after;
    nan_state.heading = NAN;
    assert_int_equal(kerb_b2_car_set_state(body, &nan_state), KERB_ERROR_INVALID_STATE);
    assert_int_equal(kerb_b2_car_set_state(body, NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_b2_world_step(world, &in, 1.0 / 60.0, 0), KERB_OK);
    kerb_b2_world_destroy(world);
}
#endif

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_step_bad_dt),       cmocka_unit_test(test_step_bad_input),
        cmocka_unit_test(test_step_bad_surfaces), cmocka_unit_test(test_null_arguments),
        cmocka_unit_test(test_garbage_def),       cmocka_unit_test(test_garbage_model_and_car),
        cmocka_unit_test(test_bad_states),        cmocka_unit_test(test_loop_misuse),
        cmocka_unit_test(test_track_misuse),      cmocka_unit_test(test_negative_count_message),
#ifdef KERB_MISUSE_WITH_IO
        cmocka_unit_test(test_io_misuse),
#endif
#ifdef KERB_MISUSE_WITH_BOX2D
        cmocka_unit_test(test_box2d_misuse),
#endif
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
