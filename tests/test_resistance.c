/* SPDX-License-Identifier: MIT */
/* Resistance: drag and rolling resistance (seed 1.2, 1.3). */
#include "kerb_test.h"

static void seed_drag_constant(void **state) {
    (void)state;
    /* Seed: 0.5 * 0.30 * 2.2 * 1.29 = 0.4257; C_rr ~ 30 * C_drag = 12.8. */
    const double c = kerb_drag_constant(0.30, 2.2, 1.29);
    assert_near(c, 0.4257, 1e-12);
    assert_near(30.0 * c, 12.8, 0.03);
}

static void drag_is_quadratic_and_opposes_motion(void **state) {
    (void)state;
    const double c = 0.4257;
    const kerb_vec2 v = {30.0, -40.0}; /* |v| = 50 */
    const kerb_vec2 f = kerb_drag_force(c, v);
    assert_near(f.x, -c * 50.0 * 30.0, 1e-9);
    assert_near(f.y, -c * 50.0 * -40.0, 1e-9);
    const kerb_vec2 v2 = {60.0, -80.0};
    const kerb_vec2 f2 = kerb_drag_force(c, v2);
    assert_near(f2.x / f.x, 4.0, 1e-12); /* double speed, four times the drag */
    const kerb_vec2 zero = {0.0, 0.0};
    assert_near(kerb_drag_force(c, zero).x, 0.0, 0.0);
}

static void rolling_is_linear(void **state) {
    (void)state;
    const kerb_vec2 v = {10.0, 5.0};
    const kerb_vec2 f = kerb_rolling_resistance_force(12.8, v);
    assert_near(f.x, -128.0, 1e-12);
    assert_near(f.y, -64.0, 1e-12);
}

static void constant_rolling_opposes_motion_and_holds_nothing_at_rest(void **state) {
    (void)state;
    const kerb_vec2 v = {3.0, 4.0};
    const kerb_vec2 f = kerb_rolling_constant_force(0.012, 15000.0, v);
    assert_near(sqrt(f.x * f.x + f.y * f.y), 180.0, 1e-9);
    assert_near(f.x / f.y, 0.75, 1e-12);
    assert_true(f.x < 0.0 && f.y < 0.0);
    const kerb_vec2 slow = {1e-6, 0.0};
    assert_near(kerb_rolling_constant_force(0.012, 15000.0, slow).x, -180.0, 1e-9);
    const kerb_vec2 zero = {0.0, 0.0};
    assert_near(kerb_rolling_constant_force(0.012, 15000.0, zero).x, 0.0, 0.0);
}

static void coasting_car_loses_speed_to_resistance(void **state) {
    (void)state;
    /* In neutral only resistance acts: the deceleration matches
     * (C_drag v^2 + C_rr v) / m (rotating wheels add a little inertia). */
    kerb_car_def d = kerb_corvette_c5_def();
    const kerb_car_model m = kt_model(d);
    kerb_car c = kt_car(&m);
    const double v0 = 40.0;
    c.body.velocity.x = v0;
    c.wheels[0].spin = c.wheels[1].spin = v0 / d.front_tyre.radius;
    c.wheels[2].spin = c.wheels[3].spin = v0 / d.rear_tyre.radius;
    kerb_car_input in = kt_input(0.0, 0.0, 0.0);
    in.gear = KERB_GEAR_NEUTRAL;
    const double dt = 1.0 / 120.0;
    kt_run(&c, &in, 120.0, 1.0); /* let the shift to neutral finish */
    const double v1 = c.body.velocity.x;
    assert_int_equal(kerb_car_step(&c, &in, dt), KERB_OK);
    const double a = (c.body.velocity.x - v1) / dt;
    const double rot = 2.0 * (d.front_tyre.wheel_inertia / (d.front_tyre.radius * d.front_tyre.radius) +
                              d.rear_tyre.wheel_inertia / (d.rear_tyre.radius * d.rear_tyre.radius));
    const double expected = -(m.drag_constant * v1 * v1 + d.resistance.rolling_resistance * v1 +
                              d.resistance.rolling_coefficient * d.body.mass * d.body.gravity) /
                            (d.body.mass + rot);
    assert_rel(a, expected, 0.03);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(seed_drag_constant),
        cmocka_unit_test(drag_is_quadratic_and_opposes_motion),
        cmocka_unit_test(rolling_is_linear),
        cmocka_unit_test(constant_rolling_opposes_motion_and_holds_nothing_at_rest),
        cmocka_unit_test(coasting_car_loses_speed_to_resistance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
