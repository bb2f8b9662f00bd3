/* SPDX-License-Identifier: MIT */
/* The whole car on kerb's own integrator, in a straight line (seed 1.4-1.9,
 * 2.1-2.3): top speed, standstill, braking, coasting, convergence,
 * determinism. */
#include "kerb_test.h"

/* Analytic top speed in a gear: where eff * T(rpm(v)) * ratio / R equals
 * C_drag v^2 + C_rr v (seed 1.7: drive force and resistance cancel). */
static double balance_speed(const kerb_car_model *m, int gear) {
    const kerb_car_def *d = &m->def;
    const double ratio = kerb_gearbox_ratio(&d->gearbox, gear) * d->gearbox.final_drive_ratio;
    const double r = d->rear_tyre.radius;
    double lo = 1.0, hi = 150.0;
    for (int i = 0; i < 200; ++i) {
        const double v = 0.5 * (lo + hi);
        const double rpm = kerb_rpm_from_wheel_spin(v / r, ratio, 1.0);
        const double drive =
            kerb_drive_force(kerb_engine_torque(&d->engine, rpm, 1.0), kerb_gearbox_ratio(&d->gearbox, gear),
                             d->gearbox.final_drive_ratio, d->gearbox.efficiency, r);
        const double resist = m->drag_constant * v * v + d->resistance.rolling_resistance * v +
                              d->resistance.rolling_coefficient * d->body.mass * d->body.gravity;
        if (drive > resist)
            lo = v;
        else
            hi = v;
    }
    return 0.5 * (lo + hi);
}

static void top_speed_matches_force_balance(void **state) {
    (void)state;
    const kerb_car_model m = kt_c5();
    kerb_car c = kt_car(&m);
    kerb_car_input in = kt_input(1.0, 0.0, 0.0);
    kt_run(&c, &in, 60.0, 150.0);
    const double v = kerb_car_speed(&c);
    const double v_a = balance_speed(&m, c.gear);
    /* Settled: no more acceleration. */
    const double v_before = v;
    kt_run(&c, &in, 60.0, 5.0);
    assert_near(kerb_car_speed(&c), v_before, 0.02);
    /* The tyre's small driving slip makes the engine turn ~1 % faster than
     * road speed implies, so allow 1 %. */
    assert_rel(v, v_a, 0.01);
    print_message("top speed %.2f m/s in gear %d, analytic %.2f m/s\n", v, c.gear, v_a);
}

static void parked_car_stays_put(void **state) {
    (void)state;
    const kerb_car_model m = kt_c5();
    kerb_car c = kt_car(&m);
    kerb_car_input none = kerb_default_input();
    kt_run(&c, &none, 60.0, 60.0);
    assert_true(kerb_v2_distance_sq_test(c.body.position) < 1e-6);
    assert_true(c.engine_rpm >= m.def.engine.idle_rpm);
    /* Held on the brake with the steering at full lock and revving. */
    kerb_car b = kt_car(&m);
    kerb_car_input held = kt_input(0.0, 1.0, 1.0);
    kt_run(&b, &held, 60.0, 60.0);
    assert_true(kerb_v2_distance_sq_test(b.body.position) < 1e-6);
    assert_near(b.body.heading, 0.0, 1e-6);
}

static void braking_from_30_stops_and_stays(void **state) {
    (void)state;
    const kerb_car_model m = kt_c5();
    kerb_car c = kt_car(&m);
    c.body.velocity.x = 30.0;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i)
        c.wheels[i].spin = 30.0 / (i < 2 ? m.def.front_tyre.radius : m.def.rear_tyre.radius);
    c.gear = c.target_gear = 5;
    kerb_car_input in = kt_input(0.0, 1.0, 0.0);
    double stopped_at = -1.0, x_stop = 0.0;
    for (int i = 0; i < 60 * 20; ++i) {
        assert_int_equal(kerb_car_step(&c, &in, 1.0 / 60.0), KERB_OK);
        const double v = kerb_car_local_velocity(&c).x;
        assert_true(v >= -1e-9); /* never backwards */
        if (stopped_at < 0.0 && v < 1e-6) {
            stopped_at = c.time;
            x_stop = c.body.position.x;
        }
    }
    assert_true(stopped_at > 0.0 && stopped_at < 6.0);
    assert_near(c.body.position.x, x_stop, 1e-3); /* stays stopped */
    /* Stopping distance is physical: v^2 / (2 mu g) with mu near the tyres'. */
    const double mu = m.def.rear_tyre.friction;
    assert_true(x_stop > 30.0 * 30.0 / (2.0 * mu * 1.1 * 9.81));
    assert_true(x_stop < 30.0 * 30.0 / (2.0 * 0.6 * 9.81));
}

static void braked_wheels_never_outrun_the_road(void **state) {
    (void)state;
    /* Light to full braking down to a stop, in neutral and in gear: a brake
     * may hold a wheel or let it turn, but never spin it faster than the
     * road, and the car never gains speed. */
    const kerb_car_model m = kt_c5();
    const double pedals[] = {0.05, 0.15, 0.4, 1.0};
    const int gears[] = {KERB_GEAR_NEUTRAL, 2};
    for (size_t b = 0; b < sizeof pedals / sizeof pedals[0]; ++b)
        for (size_t g = 0; g < 2; ++g) {
            kerb_car c = kt_car(&m);
            kerb_car_set_rolling(&c, 12.0);
            kerb_car_input in = kt_input(0.0, pedals[b], 0.0);
            in.gear = gears[g];
            double prev = kerb_car_speed(&c);
            for (int i = 0; i < 120 * 20; ++i) {
                assert_int_equal(kerb_car_step(&c, &in, 1.0 / 120.0), KERB_OK);
                const double v = kerb_car_local_velocity(&c).x;
                for (int w = 0; w < KERB_WHEEL_COUNT; ++w) {
                    const double r = w < 2 ? m.def.front_tyre.radius : m.def.rear_tyre.radius;
                    assert_true(c.wheels[w].spin * r <= v * 1.05 + 0.05);
                    assert_true(c.wheels[w].spin >= -1e-9);
                }
                assert_true(kerb_car_speed(&c) <= prev + 1e-9);
                prev = kerb_car_speed(&c);
            }
            assert_true(prev < 0.05);
        }
}

static void coasting_slows_monotonically(void **state) {
    (void)state;
    const kerb_car_model m = kt_c5();
    kerb_car c = kt_car(&m);
    kerb_car_input go = kt_input(1.0, 0.0, 0.0);
    kt_run(&c, &go, 60.0, 12.0);
    kerb_car_input coast = kt_input(0.0, 0.0, 0.0);
    /* For the first tenth of a second after lifting, the tyres' driving slip
     * unwinds and still pushes (physically: the spinning driveline's excess
     * speed); from then on only resistance and engine braking act. */
    kt_run(&c, &coast, 60.0, 0.1);
    double prev = kerb_car_speed(&c);
    for (int i = 0; i < 60 * 240; ++i) {
        assert_int_equal(kerb_car_step(&c, &coast, 1.0 / 60.0), KERB_OK);
        const double v = kerb_car_speed(&c);
        if (!(v <= prev + 1e-9))
            print_error("t=%.3f v=%.9f prev=%.9f gear %d rpm %.1f\n", c.time, v, prev, c.gear, c.engine_rpm);
        assert_true(v <= prev + 1e-9);
        assert_true(c.engine_rpm >= m.def.engine.idle_rpm); /* never stalls */
        assert_true(kerb_car_local_velocity(&c).x >= -1e-9);
        prev = v;
    }
    assert_true(prev < 1.0);
}

static void launch_converges_60_vs_1000_hz(void **state) {
    (void)state;
    const kerb_car_model m = kt_c5();
    kerb_car a = kt_car(&m), b = kt_car(&m);
    kerb_car_input in = kt_input(1.0, 0.0, 0.0);
    kt_run(&a, &in, 60.0, 10.0);
    kt_run(&b, &in, 1000.0, 10.0);
    print_message("10 s launch: %.3f m at 60 Hz, %.3f m at 1000 Hz\n", a.body.position.x, b.body.position.x);
    assert_true(b.body.position.x > 100.0);
    /* 0.8 % apart before a spinning wheel past its peak was held to the
     * curve at the step's end slip; 0.02 % now. */
    assert_rel(a.body.position.x, b.body.position.x, 0.002);
}

/* A car turning steadily, each rate with one internal step per step: the
 * forces act along the car's mid-step heading, so a coarse step adds no
 * spurious thrust (m v omega^2 h / 2 with the start's heading, which made
 * the 60 Hz car 0.12 m/s faster than the 1000 Hz one after 10 s). */
static kerb_car steady_turn(int hz) {
    kerb_car_def def = kerb_corvette_c5_def();
    def.max_substep = 1.0 / hz;
    const kerb_car_model m = kt_model(def);
    kerb_car c = kt_car(&m);
    assert_int_equal(kerb_car_set_rolling(&c, 30.0), KERB_OK);
    const kerb_car_input straight = kt_input(0.3, 0.0, 0.0), turning = kt_input(0.3, 0.0, 0.3);
    kt_run(&c, &straight, hz, 1.0);
    kt_run(&c, &turning, hz, 9.0);
    c.model = NULL; /* the model is local: only the state is returned */
    return c;
}

static void steady_turn_converges_60_vs_1000_hz(void **state) {
    (void)state;
    const kerb_car coarse = steady_turn(60), fine = steady_turn(1000);
    const double dv =
        hypot(coarse.body.velocity.x, coarse.body.velocity.y) - hypot(fine.body.velocity.x, fine.body.velocity.y);
    const double dp =
        hypot(coarse.body.position.x - fine.body.position.x, coarse.body.position.y - fine.body.position.y);
    print_message("steady turn, 60 vs 1000 Hz after 10 s: speed %+.4f m/s, position %.3f m, heading %+.4f rad\n", dv,
                  dp, coarse.body.heading - fine.body.heading);
    assert_true(fabs(fine.body.yaw_rate) > 0.2); /* it is turning */
    assert_near(dv, 0.0, 0.02);
    assert_near(dp, 0.0, 1.0); /* about 300 m of arc */
}

static void same_run_is_bit_identical(void **state) {
    (void)state;
    const kerb_car_model m = kt_c5();
    kerb_car a = kt_car(&m), b = kt_car(&m);
    for (int i = 0; i < 60 * 20; ++i) {
        kerb_car_input in = kt_input(0.5 + 0.5 * sin(i * 0.01), i > 900 ? 0.3 : 0.0, 0.6 * sin(i * 0.02));
        assert_int_equal(kerb_car_step(&a, &in, 1.0 / 60.0), KERB_OK);
        assert_int_equal(kerb_car_step(&b, &in, 1.0 / 60.0), KERB_OK);
    }
    assert_memory_equal(&a.body, &b.body, sizeof a.body);
    assert_true(kerb_car_checksum(&a) == kerb_car_checksum(&b));
    /* And a different input gives a different state. */
    kerb_car_input other = kt_input(0.1, 0.0, 0.0);
    assert_int_equal(kerb_car_step(&b, &other, 1.0 / 60.0), KERB_OK);
    kerb_car_input same = kt_input(0.5, 0.0, 0.0);
    assert_int_equal(kerb_car_step(&a, &same, 1.0 / 60.0), KERB_OK);
    assert_true(kerb_car_checksum(&a) != kerb_car_checksum(&b));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(top_speed_matches_force_balance),     cmocka_unit_test(parked_car_stays_put),
        cmocka_unit_test(braking_from_30_stops_and_stays),     cmocka_unit_test(braked_wheels_never_outrun_the_road),
        cmocka_unit_test(coasting_slows_monotonically),        cmocka_unit_test(launch_converges_60_vs_1000_hz),
        cmocka_unit_test(steady_turn_converges_60_vs_1000_hz), cmocka_unit_test(same_run_is_bit_identical),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
