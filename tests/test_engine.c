/* SPDX-License-Identifier: MIT */
/* Engine: torque curve lookup (seed 2.1), throttle, limiter, engine braking, HP (seed 1.1). */
#include "kerb_test.h"

static kerb_engine_def engine(void) { return kerb_corvette_c5_def().engine; }

static void curve_exact_at_points(void **state) {
    (void)state;
    const kerb_engine_def e = engine();
    for (int i = 0; i < e.torque_point_count; ++i)
        assert_near(kerb_engine_max_torque(&e, e.torque_curve_rpm[i]), e.torque_curve_nm[i], 1e-12);
}

static void curve_linear_between_points(void **state) {
    (void)state;
    const kerb_engine_def e = engine();
    for (int i = 1; i < e.torque_point_count; ++i) {
        const double x0 = e.torque_curve_rpm[i - 1], x1 = e.torque_curve_rpm[i];
        const double y0 = e.torque_curve_nm[i - 1], y1 = e.torque_curve_nm[i];
        for (int k = 1; k < 4; ++k) {
            const double t = k / 4.0;
            assert_near(kerb_engine_max_torque(&e, x0 + t * (x1 - x0)), y0 + t * (y1 - y0), 1e-9);
        }
    }
}

static void curve_clamped_outside(void **state) {
    (void)state;
    const kerb_engine_def e = engine();
    const int n = e.torque_point_count;
    assert_near(kerb_engine_max_torque(&e, 0.0), e.torque_curve_nm[0], 0.0);
    assert_near(kerb_engine_max_torque(&e, -500.0), e.torque_curve_nm[0], 0.0);
    assert_near(kerb_engine_max_torque(&e, 1e6), e.torque_curve_nm[n - 1], 0.0);
}

static void single_point_curve_is_flat(void **state) {
    (void)state;
    kerb_engine_def e = engine();
    e.torque_point_count = 1;
    assert_near(kerb_engine_max_torque(&e, 100.0), e.torque_curve_nm[0], 0.0);
    assert_near(kerb_engine_max_torque(&e, 9000.0), e.torque_curve_nm[0], 0.0);
}

static void throttle_scales_torque(void **state) {
    (void)state;
    const kerb_engine_def e = engine();
    /* At idle engine braking is zero, so torque is exactly throttle * curve (seed 2.1). */
    const double rpm = e.idle_rpm;
    for (int k = 0; k <= 4; ++k) {
        const double u = k / 4.0;
        assert_near(kerb_engine_torque(&e, rpm, u), u * kerb_engine_max_torque(&e, rpm), 1e-9);
    }
}

static void engine_braking_when_closed(void **state) {
    (void)state;
    const kerb_engine_def e = engine();
    assert_near(kerb_engine_torque(&e, e.idle_rpm, 0.0), 0.0, 1e-12);
    double prev = 0.0;
    for (double rpm = e.idle_rpm + 100.0; rpm < e.limiter_rpm; rpm += 500.0) {
        const double t = kerb_engine_torque(&e, rpm, 0.0);
        assert_true(t < 0.0);
        assert_true(t < prev); /* grows with speed */
        prev = t;
    }
    assert_near(kerb_engine_torque(&e, e.limiter_rpm, 0.0), -e.engine_braking_nm, 1e-9);
}

static void limiter_cuts_drive(void **state) {
    (void)state;
    const kerb_engine_def e = engine();
    assert_true(kerb_engine_torque(&e, e.limiter_rpm - e.limiter_band_rpm - 1.0, 1.0) > 300.0);
    assert_true(kerb_engine_torque(&e, e.limiter_rpm, 1.0) <= 0.0);
    assert_true(kerb_engine_torque(&e, e.limiter_rpm + 500.0, 1.0) <= 0.0);
    /* Halfway through the band, half the drive torque is left. */
    const double mid = e.limiter_rpm - 0.5 * e.limiter_band_rpm;
    assert_near(kerb_engine_torque(&e, mid, 1.0), 0.5 * kerb_engine_max_torque(&e, mid), 1e-9);
}

static void horsepower_formula(void **state) {
    (void)state;
    /* HP = T(lb-ft) * rpm / 5252: the LS1's 350 lb-ft at 5252 rpm is 350 hp,
     * and its published 345 hp at 5,600 rpm means 323.6 lb-ft there. */
    assert_near(kerb_horsepower(350.0, 5252.0), 350.0, 1e-12);
    assert_near(kerb_horsepower(345.0 * 5252.0 / 5600.0, 5600.0), 345.0, 1e-9);
    assert_near(kerb_nm_to_lbft(475.0), 350.3, 0.1);
    /* 1 hp = 0.7457 kW: both helpers agree. */
    const double nm = 439.0, rpm = 5600.0;
    assert_near(kerb_power_kw(nm, rpm), kerb_horsepower(kerb_nm_to_lbft(nm), rpm) * 0.745699872, 0.01);
    /* The preset's curve gives the published 345 hp (257 kW) at 5,600 rpm. */
    const kerb_engine_def e = engine();
    assert_near(kerb_horsepower(kerb_nm_to_lbft(kerb_engine_max_torque(&e, 5600.0)), 5600.0), 345.0, 3.0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(curve_exact_at_points),  cmocka_unit_test(curve_linear_between_points),
        cmocka_unit_test(curve_clamped_outside),  cmocka_unit_test(single_point_curve_is_flat),
        cmocka_unit_test(throttle_scales_torque), cmocka_unit_test(engine_braking_when_closed),
        cmocka_unit_test(limiter_cuts_drive),     cmocka_unit_test(horsepower_formula),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
