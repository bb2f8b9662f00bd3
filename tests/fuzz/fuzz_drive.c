/* SPDX-License-Identifier: MIT */
/* Fuzz target: a car file and a track file in one input, split at the
 * first line "%%track" (without it, the whole input is the car and there
 * is no track). A car the parser accepts is driven for one second on the
 * track's first grid slot (else the origin), on kerb's integrator with the
 * track's surfaces and on Box2D with its walls too. Nothing that passed
 * the parsers may crash or abort (Box2D asserts in float), and every state
 * stays finite: a step may only fail by refusing to go on. */
#include <math.h>

#include "fuzz_common.h"

#include "kerb/kerb_box2d.h"

#define STEPS 60
#define DT (1.0 / 60.0)

static kerb_track track;

static const char separator[] = "\n%%track\n";

static int body_finite(const kerb_body_state *b) {
    return isfinite(b->position.x) && isfinite(b->position.y) && isfinite(b->heading) && isfinite(b->velocity.x) &&
           isfinite(b->velocity.y) && isfinite(b->yaw_rate);
}

/* Full throttle with the steering swept and a stop at the end: straights,
 * slides and wall hits. */
static kerb_car_input input_at(int k) {
    kerb_car_input in = kerb_default_input();
    in.throttle = k < STEPS - 15 ? 1.0 : 0.0;
    in.brake = k < STEPS - 15 ? 0.0 : 1.0;
    in.steer = sin(0.2 * k);
    in.handbrake = (k / 10) % 3 == 2 ? 1.0 : 0.0;
    return in;
}

static void check_step(kerb_result r, const kerb_car *car) {
    FUZZ_CHECK(r == KERB_OK || r == KERB_ERROR_INVALID_STATE);
    FUZZ_CHECK(body_finite(&car->body));
    FUZZ_CHECK(isfinite(car->engine_rpm));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *text = (const char *)data;
    size_t car_size = size;
    const char *track_text = NULL;
    size_t track_size = 0;
    const size_t sep = sizeof separator - 1;
    for (size_t i = 0; i + sep <= size; ++i)
        if (memcmp(text + i, separator, sep) == 0) {
            car_size = i + 1;
            track_text = text + i + sep;
            track_size = size - i - sep;
            break;
        }

    kerb_car_def def;
    kerb_io_error err;
    if (kerb_io_car_parse(text, car_size, "fuzz.ini", &def, NULL, &err) != KERB_IO_OK) return 0;
    kerb_car_model model;
    FUZZ_CHECK(kerb_car_model_init(&model, &def, NULL) == KERB_OK);
    const kerb_track *t = NULL;
    if (track_text && kerb_io_track_parse(track_text, track_size, "fuzz_track.ini", &track, &err) == KERB_IO_OK)
        t = &track;
    kerb_vec2 start = {0.0, 0.0};
    double heading = 0.0;
    if (t && t->grid_count > 0) {
        start = t->grid[0].position;
        heading = t->grid[0].heading;
    }

    /* kerb's own integrator, on the track's surfaces. */
    kerb_car car;
    FUZZ_CHECK(kerb_car_init(&car, &model, start, heading) == KERB_OK);
    for (int k = 0; k < STEPS; ++k) {
        const kerb_car_input in = input_at(k);
        kerb_surface_contact contact;
        kerb_surface_type types[KERB_WHEEL_COUNT];
        if (t) kerb_track_surface_contact(t, &car, &contact, types);
        const kerb_result r = kerb_car_step_on(&car, &in, t ? &contact : NULL, DT);
        check_step(r, &car);
        if (r != KERB_OK) break;
    }

    /* Box2D, with the walls. */
    const kerb_b2_world_def wd = kerb_b2_default_world_def();
    kerb_b2_world *world = kerb_b2_world_create(&wd);
    FUZZ_CHECK(world != NULL);
    FUZZ_CHECK(kerb_b2_world_set_track(world, t) == KERB_OK);
    kerb_car b2car;
    FUZZ_CHECK(kerb_car_init(&b2car, &model, start, heading) == KERB_OK);
    FUZZ_CHECK(kerb_b2_car_add(world, &b2car) != NULL);
    for (int k = 0; k < STEPS; ++k) {
        const kerb_car_input in = input_at(k);
        const kerb_result r = kerb_b2_world_step(world, &in, DT, KERB_B2_WORLD_SUBSTEPS);
        check_step(r, &b2car);
        for (int i = 0; i < kerb_b2_world_hit_count(world); ++i) {
            const kerb_b2_hit h = kerb_b2_world_hit(world, i);
            FUZZ_CHECK(h.car == 0 && h.other_car == -1);
            FUZZ_CHECK(isfinite(h.point.x) && isfinite(h.point.y) && isfinite(h.normal_impulse));
        }
        for (int i = 0; i < kerb_b2_world_contact_event_count(world); ++i) {
            const kerb_b2_contact_event e = kerb_b2_world_contact_event(world, i);
            FUZZ_CHECK(e.car == 0 && e.other_car == -1 && e.wall >= 0 && t && e.wall < t->wall_count);
            FUZZ_CHECK(isfinite(e.normal_speed) && e.tangential_speed >= 0.0 && e.duration >= 0.0);
        }
        if (r != KERB_OK) break;
    }
    kerb_b2_world_destroy(world);
    return 0;
}
