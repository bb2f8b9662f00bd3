/* SPDX-License-Identifier: MIT */
/*
 * kerb-bench --compare LIB_A LIB_B: two builds of kerb, side by side in one
 * process, timed in turns.
 *
 * On a shared machine the same program can run 40 % slower from one minute
 * to the next, so timing two builds one after the other cannot show a
 * change of a few per cent. Here both builds (shared libraries, such as
 * build/shared/src/libkerb.so.* from two source trees) are loaded into this
 * process. Each drives its own copy of the standalone field of cars with the
 * same inputs. Every frame both step, in alternating order, so a slow spell
 * slows both alike. What is reported is the ratio of their mean times,
 * through kerb_cars_compute_forces() (the adapter's call; the bodies are
 * moved by a plain Euler step here) and through kerb_cars_step().
 *
 * It also reports whether the two builds ended every car in the same state
 * (kerb_car_checksum()): a change meant to be faster and nothing else
 * should say yes.
 *
 * Both builds must have this program's public structs (kerb_car and
 * kerb_car_input as in its own kerb.h): builds of one version. The model
 * is kept in a larger buffer, so a build may add fields to kerb_car_model.
 */
#define _POSIX_C_SOURCE 200809L

#include "bench_fleet.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__unix__) || defined(__APPLE__)
#include <dlfcn.h>

/* Room for a build's kerb_car_model, whatever fields it adds. */
#define MODEL_ROOM (64 * 1024)

/* One build, its functions, and its own field. */
typedef struct build {
    const char *path;
    void *handle;
    const char *(*version)(void);
    kerb_car_def (*c5)(void);
    kerb_result (*model_init)(kerb_car_model *, const kerb_car_def *, kerb_error *);
    kerb_result (*car_init)(kerb_car *, const kerb_car_model *, kerb_vec2, double);
    kerb_result (*set_rolling)(kerb_car *, double);
    kerb_result (*forces)(kerb_car *const[], const kerb_body_state[], const kerb_car_input[],
                          const kerb_surface_contact[], int, double, kerb_car_forces[], kerb_result[]);
    kerb_result (*step)(kerb_car *const[], const kerb_car_input[], const kerb_surface_contact[], int, double,
                        kerb_result[]);
    kerb_result (*car_forces)(kerb_car *, const kerb_body_state *, const kerb_car_input *, const kerb_surface_contact *,
                              double, kerb_car_forces *);
    kerb_result (*car_step)(kerb_car *, const kerb_car_input *, const kerb_surface_contact *, double);
    uint64_t (*checksum)(const kerb_car *);
    kerb_car_model *model;
    kerb_car *cars;
    kerb_car **ptrs;
    kerb_body_state *bodies;
    kerb_car_forces *out;
    double seconds;
    long errors;
} build;

/* dlsym's object pointer as a function pointer, through memory: ISO C has
 * no cast between the two. */
static int find(build *b, const char *name, void *fn, size_t size) {
    void *p = dlsym(b->handle, name);
    if (!p) {
        fprintf(stderr, "kerb-bench: %s has no %s\n", b->path, name);
        return 0;
    }
    memcpy(fn, &p, size);
    return 1;
}
#define FIND(b, field, name) find(b, name, &(b)->field, sizeof(b)->field)

static int open_build(build *b, const char *path, long cars) {
    memset(b, 0, sizeof *b);
    b->path = path;
    b->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!b->handle) {
        fprintf(stderr, "kerb-bench: %s\n", dlerror());
        return 0;
    }
    if (!FIND(b, version, "kerb_version_string") || !FIND(b, c5, "kerb_corvette_c5_def") ||
        !FIND(b, model_init, "kerb_car_model_init") || !FIND(b, car_init, "kerb_car_init") ||
        !FIND(b, set_rolling, "kerb_car_set_rolling") || !FIND(b, forces, "kerb_cars_compute_forces") ||
        !FIND(b, step, "kerb_cars_step") || !FIND(b, checksum, "kerb_car_checksum") ||
        !FIND(b, car_forces, "kerb_car_compute_forces") || !FIND(b, car_step, "kerb_car_step_on"))
        return 0;
    if (strcmp(b->version(), kerb_version_string()) != 0) {
        fprintf(stderr, "kerb-bench: %s is kerb %s, this program kerb %s: their structs may differ\n", path,
                b->version(), kerb_version_string());
        return 0;
    }
    b->model = malloc(MODEL_ROOM);
    b->cars = malloc((size_t)cars * sizeof *b->cars);
    b->ptrs = malloc((size_t)cars * sizeof *b->ptrs);
    b->bodies = malloc((size_t)cars * sizeof *b->bodies);
    b->out = malloc((size_t)cars * sizeof *b->out);
    if (!b->model || !b->cars || !b->ptrs || !b->bodies || !b->out) {
        fprintf(stderr, "kerb-bench: out of memory for %ld cars\n", cars);
        return 0;
    }
    return 1;
}

static void close_build(build *b) {
    free(b->model);
    free(b->cars);
    free(b->ptrs);
    free(b->bodies);
    free(b->out);
    if (b->handle) dlclose(b->handle);
}

/* A fresh field: the standalone benchmark's, on this build's own model. */
static int reset_field(build *b, long cars) {
    const kerb_car_def def = b->c5();
    if (b->model_init(b->model, &def, NULL) != KERB_OK) return 0;
    for (long i = 0; i < cars; ++i) {
        kerb_vec2 pos;
        double heading, speed;
        bench_start((unsigned long)i, &pos, &heading, &speed);
        b->ptrs[i] = &b->cars[i];
        if (b->car_init(&b->cars[i], b->model, pos, heading) != KERB_OK) return 0;
        b->set_rolling(&b->cars[i], speed);
    }
    b->seconds = 0.0;
    b->errors = 0;
    return 1;
}

/* What is timed: the batch calls, or the single-car calls in a loop. */
enum { MODE_CARS_FORCES, MODE_CARS_STEP, MODE_CAR_FORCES, MODE_CAR_STEP, MODE_COUNT };
static const char *const mode_name[MODE_COUNT] = {"kerb_cars_compute_forces", "kerb_cars_step",
                                                  "kerb_car_compute_forces", "kerb_car_step_on"};

/* One frame of build b: forces (then a plain Euler step of the bodies) or
 * a step; only kerb's calls are timed. */
static void frame(build *b, const kerb_car_input *inputs, long cars, int mode, const kerb_car_def *def) {
    const double h = 1.0 / BENCH_HZ;
    if (mode == MODE_CARS_STEP || mode == MODE_CAR_STEP) {
        const double t0 = bench_now_seconds();
        if (mode == MODE_CARS_STEP) {
            if (b->step(b->ptrs, inputs, NULL, (int)cars, h, NULL) != KERB_OK) ++b->errors;
        } else {
            for (long i = 0; i < cars; ++i)
                if (b->car_step(&b->cars[i], &inputs[i], NULL, h) != KERB_OK) ++b->errors;
        }
        b->seconds += bench_now_seconds() - t0;
        return;
    }
    for (long i = 0; i < cars; ++i) b->bodies[i] = b->cars[i].body;
    const double t0 = bench_now_seconds();
    if (mode == MODE_CARS_FORCES) {
        if (b->forces(b->ptrs, b->bodies, inputs, NULL, (int)cars, h, b->out, NULL) != KERB_OK) ++b->errors;
    } else {
        for (long i = 0; i < cars; ++i)
            if (b->car_forces(&b->cars[i], &b->bodies[i], &inputs[i], NULL, h, &b->out[i]) != KERB_OK) ++b->errors;
    }
    b->seconds += bench_now_seconds() - t0;
    for (long i = 0; i < cars; ++i) {
        kerb_body_state *s = &b->cars[i].body;
        s->velocity.x += h * b->out[i].total_force.x / def->body.mass;
        s->velocity.y += h * b->out[i].total_force.y / def->body.mass;
        s->yaw_rate += h * b->out[i].total_torque / def->body.yaw_inertia;
        s->position.x += h * s->velocity.x;
        s->position.y += h * s->velocity.y;
        s->heading += h * s->yaw_rate;
    }
}

int bench_compare(const char *lib_a, const char *lib_b, long cars, long frames) {
    build b[2];
    int status = 1;
    kerb_car_input *inputs = malloc((size_t)cars * sizeof *inputs);
    car_pattern *pats = malloc((size_t)cars * sizeof *pats);
    const int opened = open_build(&b[0], lib_a, cars) & open_build(&b[1], lib_b, cars);
    if (!inputs || !pats || !opened) goto done;
    for (long i = 0; i < cars; ++i) pats[i] = bench_pattern_for((unsigned long)i);
    const kerb_car_def def = kerb_corvette_c5_def();
    printf("kerb-bench --compare: A = %s, B = %s (kerb %s); %ld cars, %ld frames at %d Hz\n", lib_a, lib_b,
           kerb_version_string(), cars, frames, BENCH_HZ);
    int same = 1, ok = 1;
    for (int mode = 0; mode < MODE_COUNT; ++mode) {
        if (!reset_field(&b[0], cars) || !reset_field(&b[1], cars)) goto done;
        for (long k = 0; k < frames; ++k) {
            for (long i = 0; i < cars; ++i) inputs[i] = bench_input_at(&pats[i], (double)k / BENCH_HZ);
            const int first = (int)(k & 1); /* each goes first every other frame */
            frame(&b[first], inputs, cars, mode, &def);
            frame(&b[1 - first], inputs, cars, mode, &def);
        }
        for (long i = 0; i < cars; ++i) same &= b[0].checksum(&b[0].cars[i]) == b[1].checksum(&b[1].cars[i]);
        const double per = 1e9 / (double)(cars * frames);
        printf("%-24s A %8.1f ns/car-step   B %8.1f ns/car-step   B/A %.3f   errors %ld / %ld\n", mode_name[mode],
               b[0].seconds * per, b[1].seconds * per, b[1].seconds / b[0].seconds, b[0].errors, b[1].errors);
        ok &= b[0].errors == 0 && b[1].errors == 0;
    }
    printf("same bits: %s\n", same ? "yes" : "no");
    status = ok ? 0 : 1;
done:
    close_build(&b[0]);
    close_build(&b[1]);
    free(inputs);
    free(pats);
    return status;
}

#else

int bench_compare(const char *lib_a, const char *lib_b, long cars, long frames) {
    (void)lib_a;
    (void)lib_b;
    (void)cars;
    (void)frames;
    fprintf(stderr, "kerb-bench: --compare needs dlopen (a Unix-like system)\n");
    return 1;
}

#endif
