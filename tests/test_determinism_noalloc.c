/* SPDX-License-Identifier: MIT */
/*
 * No allocation in kerb's core: this program is linked together with the
 * core's sources and -Wl,--wrap=malloc (and calloc, realloc, free,
 * aligned_alloc, posix_memalign), so that every allocation call made by
 * kerb's code lands in a counting wrapper here. It then sets up cars and
 * steps them many times through every entry point of a game's frame: model
 * and car init, kerb_car_step, kerb_car_step_on with surfaces,
 * kerb_car_compute_forces, kerb_cars_step and kerb_cars_compute_forces, the track surface lookup, the stepper, pose
 * interpolation and the input recorder (into a buffer). Any allocation while
 * armed fails the test.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kerb/kerb.h"
#include "kerb/kerb_loop.h"
#include "kerb/kerb_track.h"

void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void __real_free(void *p);
void *__real_aligned_alloc(size_t alignment, size_t size);
int __real_posix_memalign(void **p, size_t alignment, size_t size);

void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);
void __wrap_free(void *p);
void *__wrap_aligned_alloc(size_t alignment, size_t size);
int __wrap_posix_memalign(void **p, size_t alignment, size_t size);

static volatile int armed;
static volatile long allocations;
/* volatile: the compiler assumes malloc touches no program data and would
 * otherwise move the stores to armed across the calls. */
static void *volatile probe;

void *__wrap_malloc(size_t size) {
    if (armed) ++allocations;
    return __real_malloc(size);
}
void *__wrap_calloc(size_t n, size_t size) {
    if (armed) ++allocations;
    return __real_calloc(n, size);
}
void *__wrap_realloc(void *p, size_t size) {
    if (armed) ++allocations;
    return __real_realloc(p, size);
}
void __wrap_free(void *p) {
    if (armed && p) ++allocations;
    __real_free(p);
}
void *__wrap_aligned_alloc(size_t alignment, size_t size) {
    if (armed) ++allocations;
    return __real_aligned_alloc(alignment, size);
}
int __wrap_posix_memalign(void **p, size_t alignment, size_t size) {
    if (armed) ++allocations;
    return __real_posix_memalign(p, alignment, size);
}

#define CARS 64
#define STEPS 600

static kerb_track track;
static kerb_car cars[CARS];
/* A second field stepped through the batch functions. */
static kerb_car field[CARS];
static kerb_car *field_ptr[CARS];
static kerb_car_input field_in[CARS];
static kerb_body_state field_body[CARS];
static kerb_surface_contact field_contact[CARS];
static kerb_car_forces field_forces[CARS];
static char record_buffer[1 << 16];

int main(void) {
    /* The probe itself: an allocation here must be counted. */
    armed = 1;
    probe = malloc(16);
    armed = 0;
    free(probe);
    if (allocations != 1) {
        printf("the malloc wrapper is not in effect (%ld calls seen)\n", allocations);
        return 1;
    }
    allocations = 0;

    /* A small track: grass everywhere, an asphalt square and an ice patch. */
    static const kerb_vec2 pts[] = {{-200, -200}, {200, -200}, {200, 200}, {-200, 200},
                                    {10, 10},     {40, 10},    {40, 40},   {10, 40}};
    memcpy(track.points, pts, sizeof pts);
    track.point_count = 8;
    track.zones[0].span.first = 0;
    track.zones[0].span.count = 4;
    track.zones[0].surface = KERB_SURFACE_ASPHALT;
    track.zones[1].span.first = 4;
    track.zones[1].span.count = 4;
    track.zones[1].surface = KERB_SURFACE_ICE;
    track.zone_count = 2;
    track.default_surface = KERB_SURFACE_GRASS;

    armed = 1;
    kerb_car_def def = kerb_corvette_c5_def();
    kerb_car_def fwd = kerb_default_car_def();
    fwd.driveline.layout = KERB_DRIVE_FRONT;
    fwd.front_tyre.model = fwd.rear_tyre.model = KERB_TYRE_PACEJKA;
    fwd.assists.abs = fwd.assists.traction_control = fwd.assists.stability = 1.0;
    kerb_car_model models[2];
    kerb_error err;
    int ok = kerb_car_model_init(&models[0], &def, &err) == KERB_OK &&
             kerb_car_model_init(&models[1], &fwd, &err) == KERB_OK;
    for (int i = 0; i < CARS; ++i) {
        const kerb_vec2 pos = {(double)(i % 8) * 12.0 - 40.0, (double)(i / 8) * 12.0 - 40.0};
        ok = ok && kerb_car_init(&cars[i], &models[i % 2], pos, 0.1 * i) == KERB_OK;
        if (i % 3 == 0) ok = ok && kerb_car_set_rolling(&cars[i], 3.0 * i) == KERB_OK;
    }
    for (int i = 0; i < CARS; ++i) {
        field[i] = cars[i];
        field_ptr[i] = &field[i];
    }
    kerb_stepper stepper;
    ok = ok && kerb_stepper_init_hz(&stepper, 60, 8) == KERB_OK;
    kerb_input_recorder rec;
    ok = ok && kerb_input_recorder_init(&rec, 60.0, record_buffer, sizeof record_buffer, NULL, 1) == KERB_RECORD_OK;
    double checksum_mix = 0.0;
    for (int k = 0; k < STEPS && ok; ++k) {
        kerb_stepper_frame frame;
        kerb_stepper_advance_ns(&stepper, 16666667 + (k % 5) * 1000000 - 2000000, &frame);
        for (int s = 0; s < frame.steps; ++s) {
            for (int i = 0; i < CARS; ++i) {
                kerb_car_input in = kerb_default_input();
                in.throttle = 0.5 + 0.5 * sin(0.05 * k + i);
                in.brake = (k + i) % 97 < 10 ? 1.0 : 0.0;
                in.steer = sin(0.03 * k + 0.5 * i);
                in.handbrake = (k + i) % 131 < 5 ? 1.0 : 0.0;
                in.gear = i % 4 == 0 ? (k / 120) % 7 - 1 : KERB_GEAR_AUTOMATIC;
                field_in[i] = in;
                const kerb_car before = cars[i];
                kerb_result r;
                if (i % 3 == 0) {
                    r = kerb_car_step(&cars[i], &in, stepper.dt);
                } else if (i % 3 == 1) {
                    kerb_surface_contact contact;
                    kerb_surface_type types[KERB_WHEEL_COUNT];
                    kerb_track_surface_contact(&track, &cars[i], &contact, types);
                    r = kerb_car_step_on(&cars[i], &in, &contact, stepper.dt);
                } else {
                    kerb_car_forces f;
                    kerb_body_state b = cars[i].body;
                    r = kerb_car_compute_forces(&cars[i], &b, &in, NULL, stepper.dt, &f);
                    /* Integrate the body here, as an external engine would. */
                    const double m = cars[i].model->def.body.mass;
                    const double iz = cars[i].model->def.body.yaw_inertia;
                    b.velocity.x += stepper.dt * f.total_force.x / m;
                    b.velocity.y += stepper.dt * f.total_force.y / m;
                    b.yaw_rate += stepper.dt * f.total_torque / iz;
                    b.position.x += stepper.dt * b.velocity.x;
                    b.position.y += stepper.dt * b.velocity.y;
                    b.heading += stepper.dt * b.yaw_rate;
                    cars[i].body = b;
                }
                if (r != KERB_OK) {
                    armed = 0;
                    printf("car %d step %d: %s\n", i, k, kerb_result_string(r));
                    ok = 0;
                    break;
                }
                if (i == 0) kerb_input_recorder_record(&rec, &in);
                kerb_car_pose pose;
                kerb_car_pose_lerp(&before, &cars[i], frame.alpha, &pose);
                checksum_mix += pose.position.x * 1e-9 + (double)(kerb_car_checksum(&cars[i]) & 0xff);
            }
            /* The same field in one call: stepped, or its forces for an
             * external integrator on the track's surfaces. */
            kerb_result r;
            if (k % 2 == 0) {
                r = kerb_cars_step(field_ptr, field_in, NULL, CARS, stepper.dt, NULL);
            } else {
                for (int i = 0; i < CARS; ++i) {
                    field_body[i] = field[i].body;
                    kerb_track_surface_contact(&track, &field[i], &field_contact[i], NULL);
                }
                r = kerb_cars_compute_forces(field_ptr, field_body, field_in, field_contact, CARS, stepper.dt,
                                             field_forces, NULL);
            }
            if (ok && r != KERB_OK) {
                armed = 0;
                printf("batch step %d: %s\n", k, kerb_result_string(r));
                ok = 0;
            }
        }
    }
    kerb_input_recorder_finish(&rec);
    armed = 0;

    printf("%d cars x %d frames stepped; %ld allocation calls from kerb while stepping (mix %g)\n", CARS, STEPS,
           allocations, checksum_mix);
    if (!ok) return 1;
    if (allocations != 0) {
        printf("FAILED: kerb allocated\n");
        return 1;
    }
    printf("no allocation: ok\n");
    return 0;
}
