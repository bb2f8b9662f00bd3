/* SPDX-License-Identifier: MIT */
/*
 * The batch calls: kerb_cars_step() and kerb_cars_compute_forces() must give
 * every car exactly what the single-car calls in order give it, bit for
 * bit, with each car's own result, a failing car left unchanged.
 *
 * Fleets mix car defs (rear, front and all-wheel drive; open, locked and
 * limited-slip differentials; ABS, traction control and stability assist;
 * the simple and Pacejka tyres; one and several sub-steps), start from
 * random states and drive random inputs held for random spells, hard
 * braking, handbrake and gear requests included.
 */
#include "kerb_test.h"

#define DEF_COUNT 9
/* Fleets: three cars of different defs, then eight of each def side by
 * side, then three more. */
#define FLEET (3 + 8 * DEF_COUNT + 3)
#define DEF_OF(c) ((c) < 3 ? (c) : ((c)-3) / 8 % DEF_COUNT)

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
        kerb_car_init(car, model, kt_v2(kt_rng_range(-100, 100), kt_rng_range(-100, 100)), kt_rng_range(-3.1, 3.1)),
        KERB_OK);
    assert_int_equal(kerb_car_set_rolling(car, kt_rng_unit() < 0.2 ? 0.0 : kt_rng_range(-5.0, 60.0)), KERB_OK);
    car->body.yaw_rate = kt_rng_range(-1.0, 1.0);
    car->body.velocity.y += kt_rng_range(-3.0, 3.0);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) car->wheels[i].spin *= kt_rng_range(0.8, 1.3);
}

static kerb_car_input random_input(void) {
    kerb_car_input in = kerb_default_input();
    in.throttle = kt_rng_unit() < 0.3 ? 0.0 : kt_rng_unit();
    in.brake = kt_rng_unit() < 0.6 ? 0.0 : (kt_rng_unit() < 0.3 ? 1.0 : kt_rng_unit());
    in.steer = kt_rng_unit() < 0.02 ? 1e-310 * (kt_rng_unit() < 0.5 ? -1.0 : 1.0) : kt_rng_range(-1.0, 1.0);
    in.handbrake = kt_rng_unit() < 0.9 ? 0.0 : 1.0;
    if (kt_rng_unit() < 0.1) in.gear = (int)kt_rng_range(-1.0, 6.0);
    return in;
}

/* Odd cars the fleets carry: a heading past the sine's reduction range
 * (libm's path) and one whose absurd yaw rate makes every step fail. */
static void add_odd_cars(kerb_car *cars, int count) {
    cars[1].body.heading = 3e5;
    cars[count - 1].body.yaw_rate = 1e300;
}

#define WAYS 1
static const char *const way_name[WAYS] = {"batch"};

/* The fleets stepped in batches, each a copy of `alone`, and their cars' addresses. */
static void twin_fleets(kerb_car batch[WAYS][FLEET], kerb_car *batch_ptr[WAYS][FLEET], const kerb_car alone[FLEET]) {
    for (int k = 0; k < WAYS; ++k)
        for (int c = 0; c < FLEET; ++c) {
            batch[k][c] = alone[c];
            batch_ptr[k][c] = &batch[k][c];
        }
}

/* The test's own integrator for the bodies a physics engine would move. */
static void euler(kerb_body_state *b, double mass, double inertia, kerb_vec2 force, double torque, double h) {
    b->velocity.x += h * force.x / mass;
    b->velocity.y += h * force.y / mass;
    b->yaw_rate += h * torque / inertia;
    b->position.x += h * b->velocity.x;
    b->position.y += h * b->velocity.y;
    b->heading += h * b->yaw_rate;
}

/* A fleet stepped in batches and its twin stepped car by car stay
 * bit-identical, through every step, with and without surfaces. */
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
    long failures = 0;
    for (int step = 0; step < 1200; ++step) {
        for (int c = 0; c < FLEET; ++c) {
            if (--held[c] <= 0) {
                in[c] = random_input();
                held[c] = 1 + (int)kt_rng_range(0.0, 40.0);
            }
            for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
                surf[c].grip[i] = kt_rng_unit() < 0.8 ? 1.0 : 0.5;
                surf[c].rolling[i] = surf[c].grip[i] == 1.0 ? 1.0 : 4.0;
            }
        }
        const int on_surfaces = step % 3 == 0;
        kerb_result results[WAYS][FLEET];
        const double dt = step % 50 == 49 ? 1.0 / 30.0 : 1.0 / 60.0;
        for (int k = 0; k < WAYS; ++k)
            kerb_cars_step(batch_ptr[k], in, on_surfaces ? surf : NULL, FLEET, dt, results[k]);
        for (int c = 0; c < FLEET; ++c) {
            const kerb_result r = kerb_car_step_on(&alone[c], &in[c], on_surfaces ? &surf[c] : NULL, dt);
            failures += r != KERB_OK;
            for (int k = 0; k < WAYS; ++k) {
                assert_int_equal(results[k][c], r);
                if (kerb_car_checksum(&batch[k][c]) != kerb_car_checksum(&alone[c]))
                    fail_msg("car %d (def %d, %s) differs after step %d", c, DEF_OF(c), way_name[k], step);
            }
        }
    }
    assert_int_equal(failures, 1200); /* the absurd car, every step */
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

/* The forces for a physics engine: a fleet's batch forces equal the
 * single-car call's, bit for bit, as do the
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
            surf[c].grip[i] = 0.4 + 0.6 * kt_rng_unit();
            surf[c].rolling[i] = 1.0 + 3.0 * kt_rng_unit();
        }
    }
    for (int step = 0; step < 600; ++step) {
        for (int c = 0; c < FLEET; ++c)
            if (step % 20 == 0) in[c] = random_input();
        const kerb_surface_contact *on = step % 2 ? surf : NULL;
        kerb_result results[WAYS][FLEET];
        for (int k = 0; k < WAYS; ++k)
            kerb_cars_compute_forces(batch_ptr[k], bodies, in, on, FLEET, 1.0 / 60.0, out[k], results[k]);
        for (int c = 0; c < FLEET; ++c) {
            kerb_car_forces f;
            const kerb_result r =
                kerb_car_compute_forces(&alone[c], &bodies[c], &in[c], on ? &on[c] : NULL, 1.0 / 60.0, &f);
            for (int k = 0; k < WAYS; ++k) {
                assert_int_equal(results[k][c], r);
                if (r != KERB_OK) continue;
                assert_memory_equal(&out[k][c], &f, sizeof f);
                if (kerb_car_checksum(&batch[k][c]) != kerb_car_checksum(&alone[c]))
                    fail_msg("car %d (def %d, %s) differs after step %d", c, DEF_OF(c), way_name[k], step);
            }
            if (r != KERB_OK) continue;
            euler(&bodies[c], alone[c].model->def.body.mass, alone[c].model->def.body.yaw_inertia, f.total_force,
                  f.total_torque, 1.0 / 60.0);
        }
    }
}

/* Bad arguments and a failing car: each car gets its own result, a failing
 * car is unchanged and the others still step. */
static void batch_reports_each_car(void **state) {
    (void)state;
    kerb_car cars[3], copy[3];
    kerb_car *const ptr[3] = {&cars[0], &cars[1], &cars[2]};
    kerb_car_input in[3];
    for (int c = 0; c < 3; ++c) {
        assert_int_equal(kerb_car_init(&cars[c], &models[0], kt_v2(10.0 * c, 0.0), 0.0), KERB_OK);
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

int main(void) {
    build_models();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(batch_equals_car_by_car),
        cmocka_unit_test(batch_steps_a_repeated_car_twice),
        cmocka_unit_test(batch_forces_equal_car_by_car),
        cmocka_unit_test(batch_reports_each_car),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
