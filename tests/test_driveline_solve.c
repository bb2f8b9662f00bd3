/* SPDX-License-Identifier: MIT */
/*
 * The wheel solve's locked axle (src/driveline.c, internal): the torque it
 * reports moving between its wheels is the one that holds them together.
 *
 * A locked axle is solved as one spin; the limited-slip clutch then weighs
 * that torque against its limit. If it is the true torque of the
 * constraint, the same wheels solved apart, with it moved from one to the
 * other as a drive torque, must end the step turning as one, at the locked
 * axle's spin, with the same tyre forces. Checked with the brakes braking
 * the two wheels differently (ABS does), wheels that turned apart at the
 * start, uneven loads in a turn, and an axle its brakes held that the
 * tyres turn backwards within the step.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>

#include "kerb/kerb.h"
#include "kerb_internal.h"
#include "kerb_test.h"

enum { REAR = 1, LEFT = 2 * REAR, RIGHT = 2 * REAR + 1 };

/* The sub-step of a rolling C5 (rear drive, limited slip) up to its solve,
 * in gear (or in neutral), with the rear axle locked and the drive torque
 * shared evenly. */
static kerb_substep rear_locked_substep(const kerb_car_model *m, double speed, double steer, double throttle,
                                        double gap, int in_gear) {
    kerb_car c = kt_car(m);
    kerb_car_set_rolling(&c, speed);
    c.wheels[LEFT].spin -= 0.5 * gap;
    c.wheels[RIGHT].spin += 0.5 * gap;
    kerb_car_input in = kt_input(throttle, 0.0, steer);
    in.gear = in_gear ? c.gear : 0;
    kerb_substep st;
    kerb_substep_prepare(&c, &c.body, &in, NULL, 1.0 / 60.0, 1, &st);
    const double drive = st.wi[LEFT].drive_torque + st.wi[RIGHT].drive_torque;
    st.wi[LEFT].drive_torque = st.wi[RIGHT].drive_torque = 0.5 * drive;
    st.par.axle_locked[REAR] = 1;
    return st;
}

/* Solves st locked, then apart with the reported torque moved: returns
 * the locked transfer; asserts the two agree. */
static double transfer_holds_wheels_together(kerb_substep st, const char *what) {
    kerb_wheel_solve_out locked[KERB_WHEEL_COUNT], apart[KERB_WHEEL_COUNT];
    double transfer[2], transfer_apart[2];
    kerb_wheels_solve(st.wi, &st.par, locked, transfer);
    st.par.axle_locked[REAR] = 0;
    st.wi[LEFT].drive_torque += transfer[REAR];
    st.wi[RIGHT].drive_torque -= transfer[REAR];
    kerb_wheels_solve(st.wi, &st.par, apart, transfer_apart);
    const double spin = locked[LEFT].spin, scale = fmax(1.0, fabs(spin));
    print_message("%s: transfer %.2f N*m; locked spin %.6f, apart %.6f / %.6f rad/s; held %d\n", what, transfer[REAR],
                  spin, apart[LEFT].spin, apart[RIGHT].spin, locked[LEFT].held);
    assert_int_equal(locked[LEFT].held, 0);
    assert_near(apart[LEFT].spin, spin, 1e-9 * scale);
    assert_near(apart[RIGHT].spin, spin, 1e-9 * scale);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        assert_near(apart[i].force_long, locked[i].force_long, 1e-6 * fmax(1.0, fabs(locked[i].force_long)));
        assert_near(apart[i].force_lat, locked[i].force_lat, 1e-6 * fmax(1.0, fabs(locked[i].force_lat)));
    }
    return transfer[REAR];
}

static void locked_axle_transfer_is_the_torque_that_holds_it(void **state) {
    (void)state;
    const kerb_car_model m = kt_c5();

    /* Under power in a turn: the tyres' torques differ (uneven loads). */
    const double cornering =
        transfer_holds_wheels_together(rear_locked_substep(&m, 20.0, 0.3, 0.4, 0.0, 1), "power in a turn");
    assert_true(fabs(cornering) > 1.0);

    /* Sliding brakes, 500 and 200 N*m: half their difference goes to the
     * wheel braked harder, on top of what the tyres need. */
    kerb_substep st = rear_locked_substep(&m, 20.0, 0.0, 0.0, 0.0, 1);
    const double even = transfer_holds_wheels_together(st, "even brakes (none)");
    st.wi[LEFT].brake_torque = 500.0;
    st.wi[RIGHT].brake_torque = 200.0;
    const double uneven = transfer_holds_wheels_together(st, "left braked harder");
    assert_true(uneven - even > 100.0);

    /* Wheels turning 2 rad/s apart: bringing them together takes I/2 * gap / h. */
    const double apart =
        transfer_holds_wheels_together(rear_locked_substep(&m, 20.0, 0.0, 0.0, 2.0, 1), "2 rad/s apart");
    assert_rel(apart - even, 0.5 * m.def.rear_tyre.wheel_inertia * 2.0 * 60.0, 0.05);

    /* Held by its brakes, rolling backwards in neutral: the tyres turn the
     * axle back within the step, and the brakes then act against that way.
     * (In neutral: a brake's hold on spins the engine couples is decided
     * spin by spin, so apart they would not match.) */
    st = rear_locked_substep(&m, -3.0, 0.0, 0.0, 0.0, 0);
    st.wi[LEFT].spin = st.wi[RIGHT].spin = 0.0;
    st.wi[LEFT].drive_torque = st.wi[RIGHT].drive_torque = 0.0;
    st.wi[LEFT].brake_torque = 900.0;
    st.wi[RIGHT].brake_torque = 600.0;
    kerb_wheel_solve_out out[KERB_WHEEL_COUNT];
    double transfer[2];
    kerb_wheels_solve(st.wi, &st.par, out, transfer);
    assert_true(out[LEFT].spin < 0.0); /* let go, backwards */
    const double released = transfer_holds_wheels_together(st, "released backwards");
    /* Against a backward spin the left brake, the harder, pushes its wheel
     * forward more: the clutch moves half the difference back to it. */
    assert_near(released, 0.5 * (600.0 - 900.0), 30.0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(locked_axle_transfer_is_the_torque_that_holds_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
