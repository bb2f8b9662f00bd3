/* SPDX-License-Identifier: MIT */
/*
 * The batch step: kerb_cars_step() must give every car exactly what
 * kerb_car_step_on() gives it, bit for bit, and its shared lane solve must
 * really take the cars it can (else the first check would hold trivially).
 *
 * Fleets mix car defs (rear, front and all-wheel drive; open, locked and
 * limited-slip differentials; ABS, traction control and stability assist;
 * the simple and Pacejka tyres; one and several sub-steps), start from
 * random states and drive random inputs held for random spells, hard
 * braking, handbrake and gear requests included.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "kerb/kerb.h"
#include "kerb_batch.h"

#define DEF_COUNT 9
/* Fleets: three cars of different defs, then eight of each def side by
 * side, then three more: every chunk of eight mixes defs, every def is the
 * majority of some chunk (so runs in lanes), and the last chunk is partial. */
#define FLEET (3 + 8 * DEF_COUNT + 3)
#define DEF_OF(c) ((c) < 3 ? (c) : ((c)-3) / 8 % DEF_COUNT)

static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;
static double rng_unit(void) {
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 0x2545f4914f6cdd1dULL) >> 11) * (1.0 / 9007199254740992.0);
}
static double rng_range(double lo, double hi) { return lo + (hi - lo) * rng_unit(); }

static kerb_car_model models[DEF_COUNT];

static void build_models(void) {
    const kerb_car_def c5 = kerb_corvette_c5_def();
    kerb_car_def d[DEF_COUNT];
    for (int i = 0; i < DEF_COUNT; ++i) d[i] = c5;
    d[1].front_tyre.model = d[1].rear_tyre.model = KERB_TYRE_PACEJKA;
    d[2].driveline.layout = KERB_DRIVE_FRONT;
    d[2].driveline.differential = KERB_DIFF_OPEN;
    d[3].driveline.layout = KERB_DRIVE_ALL;
    d[3].driveline.differential = KERB_DIFF_LIMITED_SLIP;
    d[4].assists.abs = d[4].assists.traction_control = d[4].assists.stability = 1.0;
    d[5].driveline.differential = KERB_DIFF_OPEN;
    d[5].assists.abs = 0.0;
    d[6].driveline.layout = KERB_DRIVE_ALL;
    d[6].driveline.differential = KERB_DIFF_LOCKED;
    d[6].max_substep = 1.0 / 240.0;
    d[7].assists.grip_multiplier = 0.2;
    d[8] = kerb_default_car_def();
    for (int i = 0; i < DEF_COUNT; ++i) assert_int_equal(kerb_car_model_init(&models[i], &d[i], NULL), KERB_OK);
}

static void random_car(kerb_car *car, const kerb_car_model *model) {
    assert_int_equal(
        kerb_car_init(car, model, kerb_v2(rng_range(-100, 100), rng_range(-100, 100)), rng_range(-3.1, 3.1)), KERB_OK);
    assert_int_equal(kerb_car_set_rolling(car, rng_unit() < 0.2 ? 0.0 : rng_range(-5.0, 60.0)), KERB_OK);
    car->body.yaw_rate = rng_range(-1.0, 1.0);
    car->body.velocity.y += rng_range(-3.0, 3.0);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) car->wheels[i].spin *= rng_range(0.8, 1.3);
}

static kerb_car_input random_input(void) {
    kerb_car_input in = kerb_default_input();
    in.throttle = rng_unit() < 0.3 ? 0.0 : rng_unit();
    in.brake = rng_unit() < 0.6 ? 0.0 : (rng_unit() < 0.3 ? 1.0 : rng_unit());
    in.steer = rng_unit() < 0.02 ? 1e-310 * (rng_unit() < 0.5 ? -1.0 : 1.0) : rng_range(-1.0, 1.0);
    in.handbrake = rng_unit() < 0.9 ? 0.0 : 1.0;
    if (rng_unit() < 0.1) in.gear = (int)rng_range(-1.0, 6.0);
    return in;
}

/* Odd cars the fleets carry: a heading past the sine's reduction range
 * (libm's path) and one whose absurd yaw rate makes every step fail. */
static void add_odd_cars(kerb_car *cars, int count) {
    cars[1].body.heading = 3e5;
    cars[count - 1].body.yaw_rate = 1e300;
}

/* The lane widths a fleet is stepped with: the widest the CPU runs, four
 * (AVX2, which AVX-512 CPUs run too) and none. */
#define WAYS 3
static int way_width(int k) {
    const int widest = kerb_lanes_available();
    return k == 0 ? widest : (k == 1 && widest >= 4 ? 4 : 0);
}
static const char *const way_name[WAYS] = {"widest", "four", "off"};

/* The fleets stepped each way, each a copy of `alone`, and their cars' addresses. */
static void twin_fleets(kerb_car batch[WAYS][FLEET], kerb_car *batch_ptr[WAYS][FLEET], const kerb_car alone[FLEET]) {
    for (int k = 0; k < WAYS; ++k)
        for (int c = 0; c < FLEET; ++c) {
            batch[k][c] = alone[c];
            batch_ptr[k][c] = &batch[k][c];
        }
}

/* A fleet stepped in batches, with the lanes of each width and with none,
 * and its twin stepped car by car stay bit-identical, through every step,
 * with and without surfaces; the lanes really take cars. */
static void batch_equals_car_by_car(void **state) {
    (void)state;
    static kerb_car batch[WAYS][FLEET], alone[FLEET];
    kerb_car *batch_ptr[WAYS][FLEET];
    kerb_car_input in[FLEET];
    kerb_surface_contact surf[FLEET];
    for (int c = 0; c < FLEET; ++c) {
        random_car(&alone[c], &models[DEF_OF(c)]);
        in[c] = random_input();
    }
    add_odd_cars(alone, FLEET);
    twin_fleets(batch, batch_ptr, alone);
    int held[FLEET] = {0};
    long lane_substeps[WAYS] = {0, 0, 0}, failures = 0;
    for (int step = 0; step < 1200; ++step) {
        for (int c = 0; c < FLEET; ++c) {
            if (--held[c] <= 0) {
                in[c] = random_input();
                held[c] = 1 + (int)rng_range(0.0, 40.0);
            }
            for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
                surf[c].grip[i] = rng_unit() < 0.8 ? 1.0 : 0.5;
                surf[c].rolling[i] = surf[c].grip[i] == 1.0 ? 1.0 : 4.0;
            }
        }
        const int on_surfaces = step % 3 == 0;
        kerb_result results[WAYS][FLEET];
        const double dt = step % 50 == 49 ? 1.0 / 30.0 : 1.0 / 60.0;
        for (int k = 0; k < WAYS; ++k)
            kerb_batch_step(batch_ptr[k], in, on_surfaces ? surf : NULL, FLEET, dt, results[k], way_width(k),
                            &lane_substeps[k]);
        for (int c = 0; c < FLEET; ++c) {
            const kerb_result r = kerb_car_step_on(&alone[c], &in[c], on_surfaces ? &surf[c] : NULL, dt);
            failures += r != KERB_OK;
            for (int k = 0; k < WAYS; ++k) {
                assert_int_equal(results[k][c], r);
                if (kerb_car_checksum(&batch[k][c]) != kerb_car_checksum(&alone[c]))
                    fail_msg("car %d (def %d, lanes %s) differs after step %d", c, DEF_OF(c), way_name[k], step);
            }
        }
    }
    assert_int_equal(failures, 1200); /* the absurd car, every step */
    for (int k = 0; k < WAYS; ++k) {
        print_message("lanes %s (%d wide) set up %ld car sub-steps in %ld car steps\n", way_name[k], way_width(k),
                      lane_substeps[k], 1200L * FLEET);
        if (way_width(k))
            assert_true(lane_substeps[k] > 1200L * FLEET / 2);
        else
            assert_int_equal(lane_substeps[k], 0);
    }
}

/* A car listed twice steps twice, in order, as two single-car calls. */
static void batch_steps_a_repeated_car_twice(void **state) {
    (void)state;
    kerb_car a, b, a_alone, b_alone;
    random_car(&a, &models[0]);
    random_car(&b, &models[0]);
    a_alone = a;
    b_alone = b;
    kerb_car *const list[4] = {&a, &b, &a, &a};
    kerb_car_input in[4];
    for (int k = 0; k < 4; ++k) in[k] = random_input();
    assert_int_equal(kerb_cars_step(list, in, NULL, 4, 1.0 / 60.0, NULL), KERB_OK);
    assert_int_equal(kerb_car_step(&a_alone, &in[0], 1.0 / 60.0), KERB_OK);
    assert_int_equal(kerb_car_step(&b_alone, &in[1], 1.0 / 60.0), KERB_OK);
    assert_int_equal(kerb_car_step(&a_alone, &in[2], 1.0 / 60.0), KERB_OK);
    assert_int_equal(kerb_car_step(&a_alone, &in[3], 1.0 / 60.0), KERB_OK);
    assert_true(kerb_car_checksum(&a) == kerb_car_checksum(&a_alone));
    assert_true(kerb_car_checksum(&b) == kerb_car_checksum(&b_alone));
}

/* The forces for a physics engine: a fleet's batch forces, with the
 * lanes on and off, equal the single-car call's, bit for bit, as do the
 * cars' states after, when each step reads a body the caller moved (here,
 * by kerb's own integrator), on surfaces every other step. */
static void batch_forces_equal_car_by_car(void **state) {
    (void)state;
    static kerb_car batch[WAYS][FLEET], alone[FLEET];
    kerb_car *batch_ptr[WAYS][FLEET];
    kerb_car_input in[FLEET];
    kerb_body_state bodies[FLEET];
    kerb_surface_contact surf[FLEET];
    kerb_car_forces out[WAYS][FLEET];
    for (int c = 0; c < FLEET; ++c) random_car(&alone[c], &models[DEF_OF(c)]);
    add_odd_cars(alone, FLEET);
    twin_fleets(batch, batch_ptr, alone);
    for (int c = 0; c < FLEET; ++c) {
        bodies[c] = alone[c].body;
        for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
            surf[c].grip[i] = 0.4 + 0.6 * rng_unit();
            surf[c].rolling[i] = 1.0 + 3.0 * rng_unit();
        }
    }
    long lane_substeps[WAYS] = {0, 0, 0};
    for (int step = 0; step < 600; ++step) {
        for (int c = 0; c < FLEET; ++c)
            if (step % 20 == 0) in[c] = random_input();
        const kerb_surface_contact *on = step % 2 ? surf : NULL;
        kerb_result results[WAYS][FLEET];
        for (int k = 0; k < WAYS; ++k)
            kerb_batch_forces(batch_ptr[k], bodies, in, on, FLEET, 1.0 / 60.0, out[k], results[k], way_width(k),
                              &lane_substeps[k]);
        for (int c = 0; c < FLEET; ++c) {
            kerb_car_forces f;
            const kerb_result r =
                kerb_car_compute_forces(&alone[c], &bodies[c], &in[c], on ? &on[c] : NULL, 1.0 / 60.0, &f);
            for (int k = 0; k < WAYS; ++k) {
                assert_int_equal(results[k][c], r);
                if (r != KERB_OK) continue;
                assert_memory_equal(&out[k][c], &f, sizeof f);
                if (kerb_car_checksum(&batch[k][c]) != kerb_car_checksum(&alone[c]))
                    fail_msg("car %d (def %d, lanes %s) differs after step %d", c, DEF_OF(c), way_name[k], step);
            }
            if (r != KERB_OK) continue;
            kerb_body_integrate(&bodies[c], alone[c].model->def.body.mass, alone[c].model->def.body.yaw_inertia,
                                f.total_force, f.total_torque, 1.0 / 60.0);
        }
    }
    for (int k = 0; k < WAYS; ++k)
        if (way_width(k)) assert_true(lane_substeps[k] > 600L * FLEET / 2);
}

/* The width the API reports follows the CPU as documented: 8 with
 * AVX-512, 4 with AVX2, 1 without (or without lanes in the build). */
static void lane_width_follows_the_cpu(void **state) {
    (void)state;
    int expected = 1;
#if KERB_HAVE_LANES
    __builtin_cpu_init();
    expected = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") ? 8
               : __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")       ? 4
                                                                                       : 1;
#endif
    assert_int_equal(kerb_cars_lane_width(), expected);
}

/* Bad arguments and a failing car: each car gets its own result, a failing
 * car is unchanged and the others still step. */
static void batch_reports_each_car(void **state) {
    (void)state;
    kerb_car cars[3], copy[3];
    kerb_car *const ptr[3] = {&cars[0], &cars[1], &cars[2]};
    kerb_car_input in[3];
    for (int c = 0; c < 3; ++c) {
        assert_int_equal(kerb_car_init(&cars[c], &models[0], kerb_v2(10.0 * c, 0.0), 0.0), KERB_OK);
        assert_int_equal(kerb_car_set_rolling(&cars[c], 20.0), KERB_OK);
        in[c] = kerb_default_input();
        in[c].throttle = 1.0;
    }
    in[1].steer = NAN;
    memcpy(copy, cars, sizeof cars);
    kerb_result results[3];
    assert_int_equal(kerb_cars_step(ptr, in, NULL, 3, 1.0 / 60.0, results), KERB_ERROR_INVALID_INPUT);
    assert_int_equal(results[0], KERB_OK);
    assert_int_equal(results[1], KERB_ERROR_INVALID_INPUT);
    assert_int_equal(results[2], KERB_OK);
    assert_memory_equal(&cars[1], &copy[1], sizeof cars[1]);
    assert_true(cars[0].body.position.x > copy[0].body.position.x);
    assert_true(cars[2].body.position.x > copy[2].body.position.x);
    assert_int_equal(kerb_cars_step(NULL, in, NULL, 3, 1.0 / 60.0, NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_cars_step(ptr, NULL, NULL, 3, 1.0 / 60.0, NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_cars_step(ptr, in, NULL, -1, 1.0 / 60.0, NULL), KERB_ERROR_INVALID_INPUT);
    assert_int_equal(kerb_cars_step(NULL, NULL, NULL, 0, 1.0 / 60.0, NULL), KERB_OK);
    in[1].steer = 0.0;
    assert_int_equal(kerb_cars_step(ptr, in, NULL, 3, 0.0, results), KERB_ERROR_INVALID_DT);
    for (int c = 0; c < 3; ++c) assert_int_equal(results[c], KERB_ERROR_INVALID_DT);
}

/* The lane solve itself: for cars of one structure each lane equals
 * kerb_wheels_solve() bit for bit, wheels held by their brakes included
 * (the random inputs pull the handbrake and brake hard often enough that a
 * good share of the sub-steps hold a wheel). */
static void lanes_solve_equals_wheels_solve(void **state) {
    (void)state;
#if KERB_HAVE_LANES
    if (!kerb_lanes_available()) {
        print_message("this CPU has neither AVX-512 nor AVX2: the batch step runs car by car\n");
        skip();
    }
    static const int defs_with_lanes[] = {0, 2, 3, 4, 5, 6, 7, 8};
    for (int width = kerb_lanes_available(); width >= 4; width /= 2) {
        long compared = 0, holding = 0;
        for (size_t which = 0; which < sizeof defs_with_lanes / sizeof defs_with_lanes[0]; ++which) {
            const kerb_car_model *model = &models[defs_with_lanes[which]];
            kerb_car cars[KERB_LANES_MAX];
            kerb_car_input in[KERB_LANES_MAX];
            for (int l = 0; l < width; ++l) {
                random_car(&cars[l], model);
                in[l] = random_input();
            }
            for (int step = 0; step < 300; ++step) {
                kerb_substep st[KERB_LANES_MAX], ref[KERB_LANES_MAX];
                kerb_substep *lanes[KERB_LANES_MAX];
                int count = 0;
                for (int l = 0; l < width; ++l) {
                    if (step % 25 == 0) in[l] = random_input();
                    kerb_car probe = cars[l];
                    kerb_substep_begin(&probe, &in[l], NULL, 1.0 / 60.0, 1, &st[count]);
                    /* Only lanes of the first lane's structure share the solve. */
                    if (count > 0 && kerb_wheels_lanes_key(&st[count]) != kerb_wheels_lanes_key(&st[0])) continue;
                    ref[count] = st[count];
                    lanes[count] = &st[count];
                    ++count;
                }
                assert_true(kerb_wheels_lanes_key(&st[0]) >= 0);
                for (int j = count; j < width; ++j) lanes[j] = lanes[0];
                if (width == 8)
                    kerb_wheels_solve_lanes8(lanes, count, NULL);
                else
                    kerb_wheels_solve_lanes4(lanes, count, NULL);
                for (int j = 0; j < count; ++j) {
                    kerb_wheels_solve(ref[j].wi, &ref[j].par, ref[j].wo, ref[j].transfer);
                    ++compared;
                    int held = 0;
                    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) held |= ref[j].wo[i].held;
                    holding += held;
                    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
                        const kerb_wheel_solve_out *a = &st[j].wo[i], *b = &ref[j].wo[i];
                        const double got[] = {a->spin, a->force_long, a->force_lat, a->slip_ratio, a->slip_angle};
                        const double want[] = {b->spin, b->force_long, b->force_lat, b->slip_ratio, b->slip_angle};
                        assert_memory_equal(got, want, sizeof got);
                        assert_int_equal(a->held, b->held);
                    }
                    assert_memory_equal(st[j].transfer, ref[j].transfer, sizeof st[j].transfer);
                }
                for (int l = 0; l < width; ++l) kerb_car_step(&cars[l], &in[l], 1.0 / 60.0);
            }
        }
        print_message("%d-wide lanes: %ld sub-steps equal, %ld of them with a wheel held\n", width, compared, holding);
        assert_true(holding > compared / 20);
    }
#else
    skip();
#endif
}

int main(void) {
    build_models();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(batch_equals_car_by_car),       cmocka_unit_test(batch_steps_a_repeated_car_twice),
        cmocka_unit_test(batch_forces_equal_car_by_car), cmocka_unit_test(batch_reports_each_car),
        cmocka_unit_test(lane_width_follows_the_cpu),    cmocka_unit_test(lanes_solve_equals_wheels_solve),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
