/* SPDX-License-Identifier: MIT */
/* The batch step: many cars at once, a lane width (8 or 4) at a time. Each car runs
 * the same phases as kerb_car_step_on() and kerb_car_compute_forces()
 * (kerb_substep_begin, the wheel solve, the limited-slip differential's
 * settling with the solves again it asks for, kerb_substep_end). The cars of a
 * chunk that share a model run the set-up and the end in SIMD lanes
 * (car_lanes.c), and those whose wheel solve has the same structure share
 * it (driveline_lanes.c); the others run alone. Either way every car's
 * result is the one the single-car functions give it, bit for bit. */
#include <string.h>

#include "kerb_internal.h"
#include "kerb_batch.h"

/* One chunk's cars, and what the chunk is asked to do. */
typedef struct chunk {
    int n;
    kerb_car *const *cars;
    const kerb_car_input *inputs;
    const kerb_surface_contact *surfaces; /* may be NULL */
    const kerb_body_state *bodies;        /* forces only: the bodies to read */
    kerb_car_forces *out;                 /* forces only: where they go */
    double dt;
    int lanes;           /* lane width, 8 or 4, or 0 for none */
    long *lane_substeps; /* may be NULL: counts car sub-steps set up in lanes */
    kerb_result *results;
    kerb_substep *st; /* the chunk's sub-steps: KERB_LANES_MAX, kept from chunk to chunk */
} chunk;

int kerb_lanes_available(void) {
#if KERB_HAVE_LANES
    __builtin_cpu_init();
#if defined(__clang__)
    /* Clang asks for features, not levels: x86-64-v3 is AVX2 with FMA and
     * BMI1/2 (and F16C, LZCNT and MOVBE, which every such CPU has and clang
     * cannot ask for; the lane code uses none of them); v4 adds AVX-512 F,
     * BW, CD, DQ and VL. */
    const int v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                   __builtin_cpu_supports("bmi2");
    const int v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                   __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                   __builtin_cpu_supports("avx512vl");
    if (v4) return 8;
    if (v3) return 4;
#else
    if (__builtin_cpu_supports("x86-64-v4")) return 8;
    if (__builtin_cpu_supports("x86-64-v3")) return 4;
#endif
#endif
    return 0;
}

int kerb_wheels_lanes_key(const kerb_substep *st) {
    /* The solve's layout depends only on the car's structure (driveline.c):
     * which axles can lock and which wheels are driven. */
    int key = st->par.axle_lockable[0] | st->par.axle_lockable[1] << 1;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        if (st->wi[i].tyre->model != KERB_TYRE_SIMPLE) return -1;
        if (st->wi[i].drive_weight > 0.0) key |= 1 << (2 + i);
    }
    return key;
}

#if KERB_HAVE_LANES
/* The lane functions of one width. */
static void solve_lanes(int width, kerb_substep *const st[], int count, const kerb_lanes_inputs *in) {
    if (width == 8)
        kerb_wheels_solve_lanes8(st, count, in);
    else
        kerb_wheels_solve_lanes4(st, count, in);
}
static void begin_lanes(int width, kerb_car *const car[], const kerb_car_input *const in[],
                        const kerb_surface_contact *const surf[], int count, double h, int telemetry,
                        kerb_substep *const st[], kerb_lanes_inputs *rows) {
    if (width == 8)
        kerb_substep_begin_lanes8(car, in, surf, count, h, telemetry, st, rows);
    else
        kerb_substep_begin_lanes4(car, in, surf, count, h, telemetry, st, rows);
}
static void end_lanes(int width, kerb_car *const car[], int count, kerb_substep *const st[], int integrate,
                      kerb_car_forces *const out[]) {
    if (width == 8)
        kerb_substep_end_lanes8(car, count, st, integrate, out);
    else
        kerb_substep_end_lanes4(car, count, st, integrate, out);
}
#endif

/* The model most of the active lanes share, and how many share it. */
static const kerb_car_model *common_model(kerb_car *const *cars, const int active[KERB_LANES_MAX], int n,
                                          int *how_many) {
    const kerb_car_model *best = NULL;
    int best_count = 0, first = 0, actives = 0, with_first = 0;
    while (first < n && !active[first]) ++first;
    for (int l = first; l < n; ++l) {
        actives += active[l];
        with_first += active[l] && cars[l]->model == cars[first]->model;
    }
    if (2 * with_first > actives) { /* the common case, one model: no search */
        *how_many = with_first;
        return cars[first]->model;
    }
    for (int l = 0; l < n; ++l) {
        if (!active[l]) continue;
        int same = 0;
        for (int j = 0; j < n; ++j) same += active[j] && cars[j]->model == cars[l]->model;
        if (same > best_count) {
            best = cars[l]->model;
            best_count = same;
        }
    }
    *how_many = best_count;
    return best;
}

/* A shared solve costs about what three cars' solves alone do, whatever
 * the number of lanes it fills: smaller groups solve car by car. */
#define MIN_SHARED_SOLVE 3

/* Every active lane's wheel solve: lanes of one structure share a solve,
 * for every structure MIN_SHARED_SOLVE or more lanes have; the rest solve
 * alone. */
static void solve_wheels(kerb_substep st[KERB_LANES_MAX], const int active[KERB_LANES_MAX], int n, int width) {
    unsigned solved = 0;
#if KERB_HAVE_LANES
    int key[KERB_LANES_MAX];
    /* The key depends on the model alone: worked out once for a run of
     * lanes of one model. */
    const kerb_car_model *keyed = NULL;
    int model_key = -1;
    for (int l = 0; l < n; ++l) {
        key[l] = -1;
        if (!width || !active[l]) continue;
        if (st[l].wi_model != keyed) {
            keyed = st[l].wi_model;
            model_key = kerb_wheels_lanes_key(&st[l]);
        }
        key[l] = model_key;
    }
    unsigned grouped = 0;
    for (int first = 0; first < n; ++first) {
        if (key[first] < 0 || (grouped >> first & 1)) continue;
        kerb_substep *lanes[KERB_LANES_MAX];
        int lane_of[KERB_LANES_MAX], solving = 0;
        for (int l = first; l < n; ++l)
            if (key[l] == key[first]) {
                grouped |= 1u << l;
                lane_of[solving] = l;
                lanes[solving++] = &st[l];
            }
        if (solving < MIN_SHARED_SOLVE) continue;
        for (int j = solving; j < width; ++j) lanes[j] = lanes[0];
        /* The inputs stay in the lanes' rows if the solve's lanes are the
         * rows' own, in order (the first solve of a chunk of one model);
         * else each sub-step takes its own into wi. */
        const kerb_lanes_inputs *rows = lanes[0]->lanes_in;
        for (int j = 0; j < solving && rows; ++j)
            if (lanes[j]->lanes_in != rows || lanes[j]->lane != j) rows = NULL;
        if (!rows)
            for (int j = 0; j < solving; ++j) kerb_substep_take_inputs(lanes[j]);
        solve_lanes(width, lanes, solving, rows);
        for (int j = 0; j < solving; ++j) solved |= 1u << lane_of[j];
    }
#else
    (void)width;
#endif
    for (int l = 0; l < KERB_LANES_MAX; ++l) {
        kerb_substep *s = &st[l];
        if (l < n && active[l] && !(solved >> l & 1)) {
            kerb_substep_take_inputs(s);
            kerb_wheels_solve(s->wi, &s->par, s->wo, s->transfer);
        }
    }
}

/* One sub-step of the active lanes (h[l] each; integrate, or write forces
 * to out[l]). */
static void substep_chunk(const chunk *ch, const int active[KERB_LANES_MAX], const double h[KERB_LANES_MAX],
                          const int telemetry[KERB_LANES_MAX], int integrate,
                          kerb_car_forces *const out[KERB_LANES_MAX], kerb_substep st[KERB_LANES_MAX]) {
    const int n = ch->n;
    int in_lanes[KERB_LANES_MAX] = {0};
    int sharing = 0, count = 0;
    const kerb_car_model *model = common_model(ch->cars, active, n, &sharing);
#if KERB_HAVE_LANES
    /* The cars of the most common model (if two or more) run the set-up and
     * the end in lanes. Cars of one model split dt alike: they share h. */
    kerb_car *lane_car[KERB_LANES_MAX];
    const kerb_car_input *lane_in[KERB_LANES_MAX];
    const kerb_surface_contact *lane_surf[KERB_LANES_MAX];
    kerb_substep *lane_st[KERB_LANES_MAX];
    kerb_car_forces *lane_out[KERB_LANES_MAX];
    kerb_lanes_inputs rows; /* their solve's inputs */
    int first = -1;
    if (ch->lanes && sharing >= 2) {
        for (int l = 0; l < n; ++l)
            if (active[l] && ch->cars[l]->model == model) {
                if (first < 0) first = l;
                in_lanes[l] = 1;
                lane_car[count] = ch->cars[l];
                lane_in[count] = &ch->inputs[l];
                lane_surf[count] = ch->surfaces ? &ch->surfaces[l] : NULL;
                lane_out[count] = out ? out[l] : NULL;
                lane_st[count++] = &st[l];
            }
        for (int j = count; j < ch->lanes; ++j) {
            lane_car[j] = lane_car[0];
            lane_in[j] = lane_in[0];
            lane_surf[j] = lane_surf[0];
            lane_out[j] = lane_out[0];
            lane_st[j] = lane_st[0];
        }
        begin_lanes(ch->lanes, lane_car, lane_in, lane_surf, count, h[first], telemetry[first], lane_st, &rows);
        if (ch->lane_substeps) *ch->lane_substeps += count;
    }
#else
    (void)model;
    (void)sharing;
    (void)count;
#endif
    for (int l = 0; l < n; ++l)
        if (active[l] && !in_lanes[l])
            kerb_substep_begin(ch->cars[l], &ch->inputs[l], ch->surfaces ? &ch->surfaces[l] : NULL, h[l], telemetry[l],
                               &st[l]);
    solve_wheels(st, active, n, ch->lanes);
    /* The limited-slip differentials' checks, and the solves again they
     * call for, shared too (kerb_substep_settle_differential). */
    int again[KERB_LANES_MAX] = {0};
    /* Ends: each retry spends one of a car's lsd_solves_left, two per
     * limited-slip axle. */
    for (int round = 0;; ++round) {
        int any = 0;
        for (int l = 0; l < n; ++l) {
            again[l] = (round == 0 ? active[l] : again[l]) && kerb_substep_differential_retry(&st[l]);
            any |= again[l];
        }
        if (!any) break;
        solve_wheels(st, again, n, ch->lanes);
    }
    for (int l = 0; l < n; ++l) {
        if (!active[l] || in_lanes[l]) continue;
        kerb_car *car = ch->cars[l];
        kerb_car_forces f;
        kerb_substep_end(car, &st[l], &f);
        if (out) *out[l] = f;
        if (!integrate) continue;
        const kerb_body_def *b = &car->model->def.body;
        kerb_body_integrate(&car->body, b->mass, b->yaw_inertia, f.total_force, f.total_torque, h[l]);
    }
#if KERB_HAVE_LANES
    if (count > 0) end_lanes(ch->lanes, lane_car, count, lane_st, integrate, out ? lane_out : NULL);
#endif
}

/* saved[l] = *cars[l] for the cars that step: they step in place, and the
 * copy puts a car back if its step fails. The lanes' copy moves whole
 * vector registers. */
static void save_cars(int width, kerb_car saved[KERB_LANES_MAX], kerb_car *const cars[], const int stepping[], int n) {
#if KERB_HAVE_LANES
    if (width) {
        kerb_car *dst[KERB_LANES_MAX], *src[KERB_LANES_MAX];
        int count = 0;
        for (int l = 0; l < n; ++l)
            if (stepping[l]) {
                dst[count] = &saved[l];
                src[count++] = cars[l];
            }
        if (width == 8)
            kerb_cars_copy_lanes8(dst, src, count);
        else
            kerb_cars_copy_lanes4(dst, src, count);
        return;
    }
#else
    (void)width;
#endif
    for (int l = 0; l < n; ++l)
        if (stepping[l]) saved[l] = *cars[l];
}

/* Up to a lane width of cars, each by dt on kerb's integrator. */
static void step_chunk(const chunk *ch) {
    kerb_car before[KERB_LANES_MAX];
    kerb_substep *const st = ch->st;
    int substeps[KERB_LANES_MAX], most = 0, last_substeps = 0, stepping[KERB_LANES_MAX] = {0};
    const kerb_car_model *last_model = NULL;
    for (int l = 0; l < ch->n; ++l) {
        kerb_car *car = ch->cars[l];
        ch->results[l] = kerb_car_step_check(car, &ch->inputs[l], ch->surfaces ? &ch->surfaces[l] : NULL, ch->dt);
        substeps[l] = 0;
        stepping[l] = ch->results[l] == KERB_OK;
        if (!stepping[l]) continue;
        /* The split depends on the model alone (and dt): worked out once
         * for a run of cars of one model. */
        if (car->model != last_model) {
            last_model = car->model;
            last_substeps = kerb_car_substeps(car, ch->dt);
        }
        substeps[l] = last_substeps;
        if (substeps[l] > most) most = substeps[l];
    }
    save_cars(ch->lanes, before, ch->cars, stepping, ch->n);
    for (int step = 0; step < most; ++step) {
        int active[KERB_LANES_MAX], telemetry[KERB_LANES_MAX];
        double h[KERB_LANES_MAX];
        for (int l = 0; l < ch->n; ++l) {
            active[l] = step < substeps[l];
            h[l] = active[l] ? ch->dt / substeps[l] : 0.0;
            telemetry[l] = step == substeps[l] - 1;
        }
        substep_chunk(ch, active, h, telemetry, 1, NULL, st);
    }
    for (int l = 0; l < ch->n; ++l) {
        if (ch->results[l] != KERB_OK || kerb_car_step_outcome(ch->cars[l]) == KERB_OK) continue;
        *ch->cars[l] = before[l];
        ch->results[l] = KERB_ERROR_INVALID_STATE;
    }
}

/* Up to a lane width of cars' forces over dt. */
static void forces_chunk(const chunk *ch) {
    kerb_car before[KERB_LANES_MAX];
    kerb_substep *const st = ch->st;
    kerb_car_forces forces[KERB_LANES_MAX], *out[KERB_LANES_MAX];
    int active[KERB_LANES_MAX], telemetry[KERB_LANES_MAX];
    double h[KERB_LANES_MAX];
    for (int l = 0; l < ch->n; ++l) {
        kerb_car *car = ch->cars[l];
        out[l] = &forces[l];
        h[l] = ch->dt;
        telemetry[l] = 1;
        ch->results[l] = kerb_car_forces_check(car, &ch->bodies[l], &ch->inputs[l],
                                               ch->surfaces ? &ch->surfaces[l] : NULL, ch->dt, &ch->out[l]);
        active[l] = ch->results[l] == KERB_OK;
    }
    save_cars(ch->lanes, before, ch->cars, active, ch->n);
    for (int l = 0; l < ch->n; ++l)
        if (active[l]) ch->cars[l]->body = ch->bodies[l];
    substep_chunk(ch, active, h, telemetry, 0, out, st);
    for (int l = 0; l < ch->n; ++l) {
        if (!active[l]) continue;
        if (kerb_car_forces_outcome(ch->cars[l], &forces[l]) != KERB_OK) {
            *ch->cars[l] = before[l];
            ch->results[l] = KERB_ERROR_INVALID_STATE;
            continue;
        }
        ch->out[l] = forces[l];
    }
}

/* Runs `run` over the cars in chunks of a lane width; per-car results into
 * results (may be NULL); returns the first error, or KERB_OK. */
static kerb_result run_chunks(void (*run)(const chunk *), chunk whole, int count) {
    kerb_result first = KERB_OK;
    kerb_result *results = whole.results;
    const int width = whole.lanes ? whole.lanes : KERB_LANES_MAX;
    /* One set of sub-steps for the whole call: those of cars of one model
     * keep the model's constants from chunk to chunk. */
    kerb_substep st[KERB_LANES_MAX];
    for (int l = 0; l < KERB_LANES_MAX; ++l) st[l].wi_model = NULL;
    whole.st = st;
    for (int base = 0; base < count; base += whole.n) {
        kerb_result chunk_results[KERB_LANES_MAX];
        chunk ch = whole;
        /* A chunk ends before a car it already holds: a car listed twice
         * then steps twice, in order, as two single-car calls would. */
        ch.n = 1;
        while (ch.n < width && ch.n < count - base) {
            int repeated = 0;
            for (int j = 0; j < ch.n; ++j) repeated |= whole.cars[base + j] == whole.cars[base + ch.n];
            if (repeated) break;
            ++ch.n;
        }
        whole.n = ch.n;
        ch.cars = whole.cars + base;
        ch.inputs = whole.inputs + base;
        ch.surfaces = whole.surfaces ? whole.surfaces + base : NULL;
        ch.bodies = whole.bodies ? whole.bodies + base : NULL;
        ch.out = whole.out ? whole.out + base : NULL;
        ch.results = chunk_results;
        run(&ch);
        for (int l = 0; l < ch.n; ++l) {
            if (results) results[base + l] = chunk_results[l];
            if (first == KERB_OK) first = chunk_results[l];
        }
    }
    return first;
}

/* The arguments every batch call has, as the whole call's chunk. */
static chunk whole_call(kerb_car *const cars[], const kerb_car_input inputs[], const kerb_surface_contact surfaces[],
                        double dt, kerb_result results[], int width, long *lane_substeps) {
    chunk whole;
    memset(&whole, 0, sizeof whole);
    whole.cars = cars;
    whole.inputs = inputs;
    whole.surfaces = surfaces;
    whole.dt = dt;
    whole.lanes = width;
    whole.lane_substeps = lane_substeps;
    whole.results = results;
    return whole;
}

kerb_result kerb_batch_step(kerb_car *const cars[], const kerb_car_input inputs[],
                            const kerb_surface_contact surfaces[], int count, double dt, kerb_result results[],
                            int width, long *lane_substeps) {
    if (count < 0) return KERB_ERROR_INVALID_INPUT;
    if (count > 0 && (!cars || !inputs)) return KERB_ERROR_NULL_ARGUMENT;
    return run_chunks(step_chunk, whole_call(cars, inputs, surfaces, dt, results, width, lane_substeps), count);
}

kerb_result kerb_batch_forces(kerb_car *const cars[], const kerb_body_state bodies[], const kerb_car_input inputs[],
                              const kerb_surface_contact surfaces[], int count, double dt, kerb_car_forces out[],
                              kerb_result results[], int width, long *lane_substeps) {
    if (count < 0) return KERB_ERROR_INVALID_INPUT;
    if (count > 0 && (!cars || !bodies || !inputs || !out)) return KERB_ERROR_NULL_ARGUMENT;
    chunk whole = whole_call(cars, inputs, surfaces, dt, results, width, lane_substeps);
    whole.bodies = bodies;
    whole.out = out;
    return run_chunks(forces_chunk, whole, count);
}

int kerb_cars_lane_width(void) {
    const int width = kerb_lanes_available();
    return width ? width : 1;
}

kerb_result kerb_cars_step(kerb_car *const cars[], const kerb_car_input inputs[], const kerb_surface_contact surfaces[],
                           int count, double dt, kerb_result results[]) {
    return kerb_batch_step(cars, inputs, surfaces, count, dt, results, kerb_lanes_available(), NULL);
}

kerb_result kerb_cars_compute_forces(kerb_car *const cars[], const kerb_body_state bodies[],
                                     const kerb_car_input inputs[], const kerb_surface_contact surfaces[], int count,
                                     double dt, kerb_car_forces out[], kerb_result results[]) {
    return kerb_batch_forces(cars, bodies, inputs, surfaces, count, dt, out, results, kerb_lanes_available(), NULL);
}
