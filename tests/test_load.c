/* SPDX-License-Identifier: MIT */
/* Load: static axle loads and weight transfer (seed 1.9). */
#include "kerb_test.h"

static void seed_static_load(void **state) {
    (void)state;
    /* Seed: 1,500 kg, CG 1.25 m from each axle, g = 9.8: rear axle 7,350 N. */
    double front, rear;
    kerb_load_static_axles(1500.0, 9.8, 1.25, 1.25, &front, &rear);
    assert_near(rear, 7350.0, 1e-9);
    assert_near(front, 7350.0, 1e-9);
}

static void static_load_follows_cg(void **state) {
    (void)state;
    /* The axle nearer the CG carries more; the sum is the weight. */
    double front, rear;
    kerb_load_static_axles(1000.0, 10.0, 1.0, 2.0, &front, &rear);
    assert_near(front + rear, 10000.0, 1e-9);
    assert_near(front, 10000.0 * 2.0 / 3.0, 1e-9);
    /* The C5 preset carries 51 % on the front axle. */
    const kerb_car_model m = kt_c5();
    const double w = m.def.body.mass * m.def.body.gravity;
    assert_near(m.static_axle_load_front / w, 0.51, 1e-9);
}

static void seed_transfer(void **state) {
    (void)state;
    /* Seed: at 4.9 m/s^2 with h = 1.0 m and L = 2.5 m: 2,940 N moves rearward. */
    assert_near(kerb_load_longitudinal_transfer(1500.0, 4.9, 1.0, 2.5), 2940.0, 1e-9);
    assert_near(kerb_load_longitudinal_transfer(1500.0, -4.9, 1.0, 2.5), -2940.0, 1e-9);
}

static void car_loads_shift_under_acceleration_and_conserve(void **state) {
    (void)state;
    const kerb_car_model m = kt_c5();
    kerb_car c = kt_car(&m);
    const double w = m.def.body.mass * m.def.body.gravity;
    kerb_car_input in = kt_input(1.0, 0.0, 0.0);
    kt_run(&c, &in, 120.0, 3.0);
    /* A step's loads come from the (filtered) acceleration it starts with. */
    const double accel = c.internal.acceleration_local.x;
    assert_int_equal(kerb_car_step(&c, &in, 1.0 / 120.0), KERB_OK);
    double sum = 0.0;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) sum += c.wheels[i].load;
    assert_near(sum, w, 1e-6 * w);
    /* Accelerating: the rear carries more than its static share, by m a h / L. */
    const double rear = c.wheels[2].load + c.wheels[3].load;
    const double expected = m.static_axle_load_rear +
                            kerb_load_longitudinal_transfer(m.def.body.mass, accel, m.def.body.cg_height, m.wheelbase);
    assert_true(rear > m.static_axle_load_rear + 500.0);
    assert_near(rear, expected, 1e-6 * w);
}

static void cornering_loads_outside_wheels(void **state) {
    (void)state;
    const kerb_car_model m = kt_c5();
    kerb_car c = kt_car(&m);
    kerb_car_input in = kt_input(0.3, 0.0, 0.0);
    kt_run(&c, &in, 120.0, 4.0);
    in.steer = 0.3; /* turning left: the right-hand wheels are outside */
    kt_run(&c, &in, 120.0, 2.0);
    assert_true(c.internal.acceleration_local.y > 2.0);
    assert_true(c.wheels[KERB_WHEEL_FRONT_RIGHT].load > c.wheels[KERB_WHEEL_FRONT_LEFT].load + 500.0);
    assert_true(c.wheels[KERB_WHEEL_REAR_RIGHT].load > c.wheels[KERB_WHEEL_REAR_LEFT].load + 300.0);
}

static void lifted_wheel_hands_its_load_on(void **state) {
    (void)state;
    /* A tall car cornering hard lifts its inside wheels: loads stay >= 0 and
     * still add up to the weight. */
    kerb_car_def d = kerb_corvette_c5_def();
    d.body.cg_height = 1.2;
    const kerb_car_model m = kt_model(d);
    kerb_car c = kt_car(&m);
    kerb_car_set_rolling(&c, 25.0);
    kerb_car_input in = kt_input(0.3, 0.0, 1.0);
    const double w = d.body.mass * d.body.gravity;
    int lifted = 0;
    for (int i = 0; i < 120 * 3; ++i) {
        assert_int_equal(kerb_car_step(&c, &in, 1.0 / 120.0), KERB_OK);
        double sum = 0.0;
        for (int k = 0; k < KERB_WHEEL_COUNT; ++k) {
            assert_true(c.wheels[k].load >= 0.0);
            lifted |= c.wheels[k].load == 0.0;
            sum += c.wheels[k].load;
        }
        assert_near(sum, w, 1e-6 * w);
    }
    assert_true(lifted);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(seed_static_load),
        cmocka_unit_test(static_load_follows_cg),
        cmocka_unit_test(seed_transfer),
        cmocka_unit_test(car_loads_shift_under_acceleration_and_conserve),
        cmocka_unit_test(cornering_loads_outside_wheels),
        cmocka_unit_test(lifted_wheel_hands_its_load_on),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
