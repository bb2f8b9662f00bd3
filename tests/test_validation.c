/* SPDX-License-Identifier: MIT */
/* Validation of car defs and of API misuse: errors name the field, and a
 * failed call leaves the car untouched. */
#include "kerb_test.h"

static void expect_field(kerb_car_def d, const char *field) {
    kerb_error e;
    memset(&e, 0, sizeof e);
    assert_int_equal(kerb_car_def_validate(&d, &e), KERB_ERROR_INVALID_DEF);
    assert_string_equal(e.field, field);
    assert_true(strlen(e.message) > 0);
    /* The model is not built from it, and the output is untouched. */
    kerb_car_model m;
    memset(&m, 0xab, sizeof m);
    assert_int_equal(kerb_car_model_init(&m, &d, NULL), KERB_ERROR_INVALID_DEF);
    const unsigned char *p = (const unsigned char *)&m;
    for (size_t i = 0; i < sizeof m; ++i) assert_int_equal(p[i], 0xab);
}

static void presets_are_valid(void **state) {
    (void)state;
    kerb_car_def d = kerb_default_car_def();
    kerb_error e;
    assert_int_equal(kerb_car_def_validate(&d, &e), KERB_OK);
    d = kerb_corvette_c5_def();
    assert_int_equal(kerb_car_def_validate(&d, &e), KERB_OK);
}

static void bad_fields_are_named(void **state) {
    (void)state;
    kerb_car_def d = kerb_default_car_def();
    d.body.mass = 0.0;
    expect_field(d, "body.mass");
    d = kerb_default_car_def();
    d.body.mass = -1500.0;
    expect_field(d, "body.mass");
    d = kerb_default_car_def();
    d.engine.torque_point_count = 0;
    expect_field(d, "engine.torque_point_count");
    d = kerb_default_car_def();
    d.engine.torque_curve_rpm[3] = d.engine.torque_curve_rpm[1];
    expect_field(d, "engine.torque_curve_rpm[3]");
    d = kerb_default_car_def();
    d.gearbox.gear_ratios[2] = 0.0;
    expect_field(d, "gearbox.gear_ratios[2]");
    d = kerb_default_car_def();
    d.resistance.drag_coefficient = NAN;
    expect_field(d, "resistance.drag_coefficient");
    d = kerb_default_car_def();
    d.rear_tyre.friction = INFINITY;
    expect_field(d, "rear_tyre.friction");
    d = kerb_default_car_def();
    d.engine.torque_curve_nm[5] = NAN;
    expect_field(d, "engine.torque_curve_nm[5]");
    d = kerb_default_car_def();
    d.brakes.front_bias = 1.5;
    expect_field(d, "brakes.front_bias");
    d = kerb_default_car_def();
    d.driveline.layout = (kerb_drive_layout)7;
    expect_field(d, "driveline.layout");
}

static void null_and_uninitialised(void **state) {
    (void)state;
    kerb_error e;
    assert_int_equal(kerb_car_def_validate(NULL, &e), KERB_ERROR_NULL_ARGUMENT);
    kerb_car_def d = kerb_default_car_def();
    assert_int_equal(kerb_car_model_init(NULL, &d, &e), KERB_ERROR_NULL_ARGUMENT);
    kerb_car_model m;
    memset(&m, 0, sizeof m);
    kerb_car c;
    const kerb_vec2 o = {0.0, 0.0};
    assert_int_equal(kerb_car_init(&c, &m, o, 0.0), KERB_ERROR_UNINITIALIZED);
    assert_int_equal(kerb_car_init(NULL, &m, o, 0.0), KERB_ERROR_NULL_ARGUMENT);
    kerb_car zero;
    memset(&zero, 0, sizeof zero);
    const kerb_car_input in = kerb_default_input();
    assert_int_equal(kerb_car_step(&zero, &in, 0.01), KERB_ERROR_UNINITIALIZED);
    assert_int_equal(kerb_car_step(NULL, &in, 0.01), KERB_ERROR_NULL_ARGUMENT);
    assert_string_equal(kerb_result_string(KERB_ERROR_INVALID_DT), "invalid time step");
    /* Accessors answer zero instead of crashing. */
    assert_near(kerb_car_speed(NULL), 0.0, 0.0);
    assert_near(kerb_car_sideslip(NULL), 0.0, 0.0);
    assert_near(kerb_car_local_velocity(NULL).x, 0.0, 0.0);
    assert_near(kerb_car_wheel_position(NULL, 0).x, 0.0, 0.0);
    assert_near(kerb_car_wheel_position(&zero, 2).y, 0.0, 0.0);
    assert_near(kerb_model_wheel_offset(NULL, 1).x, 0.0, 0.0);
    assert_int_equal(kerb_car_sequential_gear(NULL, 1), KERB_GEAR_NEUTRAL);
    /* max_substep has a floor, so one step's work is bounded. */
    d.max_substep = 1e-9;
    assert_int_equal(kerb_car_def_validate(&d, &e), KERB_ERROR_INVALID_DEF);
    assert_string_equal(e.field, "max_substep");
}

static void bad_steps_leave_car_untouched(void **state) {
    (void)state;
    const kerb_car_model m = kt_model(kerb_default_car_def());
    kerb_car c = kt_car(&m);
    kerb_car_input in = kt_input(1.0, 0.0, 0.2);
    kt_run(&c, &in, 60.0, 2.0);
    const kerb_car before = c;
    const double bad_dt[] = {0.0, -0.01, NAN, INFINITY, 10.0};
    for (size_t i = 0; i < sizeof bad_dt / sizeof bad_dt[0]; ++i) {
        assert_int_equal(kerb_car_step(&c, &in, bad_dt[i]), KERB_ERROR_INVALID_DT);
        assert_memory_equal(&c, &before, sizeof c);
    }
    kerb_car_input bad = in;
    bad.throttle = NAN;
    assert_int_equal(kerb_car_step(&c, &bad, 0.01), KERB_ERROR_INVALID_INPUT);
    bad = in;
    bad.steer = -INFINITY;
    assert_int_equal(kerb_car_step(&c, &bad, 0.01), KERB_ERROR_INVALID_INPUT);
    assert_int_equal(kerb_car_step(&c, NULL, 0.01), KERB_ERROR_NULL_ARGUMENT);
    assert_memory_equal(&c, &before, sizeof c);
    /* A NaN body state handed in by an external engine is refused too. */
    kerb_body_state b = c.body;
    b.velocity.x = NAN;
    kerb_car_forces f;
    assert_int_equal(kerb_car_compute_forces(&c, &b, &in, NULL, 0.01, &f), KERB_ERROR_INVALID_STATE);
    assert_memory_equal(&c, &before, sizeof c);
    /* Finite but absurd: the forces would overflow; refused, nothing stored. */
    b = c.body;
    b.velocity.x = 1e160;
    assert_int_equal(kerb_car_compute_forces(&c, &b, &in, NULL, 0.01, &f), KERB_ERROR_INVALID_STATE);
    assert_memory_equal(&c, &before, sizeof c);
    /* Out-of-range controls are clamped, not errors. */
    kerb_car_input wild = kt_input(5.0, -3.0, 9.0);
    wild.gear = 99;
    assert_int_equal(kerb_car_step(&c, &wild, 0.01), KERB_OK);
    assert_true(kt_body_finite(&c.body));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(presets_are_valid),
        cmocka_unit_test(bad_fields_are_named),
        cmocka_unit_test(null_and_uninitialised),
        cmocka_unit_test(bad_steps_leave_car_untouched),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
