/* SPDX-License-Identifier: MIT */
/*
 * kerb-bench: how fast kerb steps cars, alone and inside Box2D.
 *
 *   kerb-bench [--quick] [--csv | --json] [--repeat N] [--track FILE]
 *   kerb-bench --compare LIB_A LIB_B [--frames N] [--quick]
 *
 * Standalone: N cars (1; 1,000; 100,000) share one kerb_car_model and each
 * drives its own phase-shifted throttle / brake / steer / handbrake pattern
 * through kerb_car_step() at 60 Hz: with the preset's max_substep, with
 * 1/240 s (four sub-steps per 60 Hz step) and with 1/60 s (one sub-step);
 * then the same fleets through kerb_cars_step() (mode "batch"), one call per
 * step for the whole fleet. Only the stepping loop is timed; the
 * inputs for a step are computed before its clock starts.
 *
 * Box2D (when built with the adapter): N cars (1; 100; 1,000) spread along
 * the bundled Kerb Ring track, stepped by kerb_b2_world_step() at 60 Hz. The
 * adapter computes kerb's forces and steps Box2D inside that one call, so the
 * two are separated like this: each step, the whole kerb_b2_world_step() is
 * timed (total); then, outside that timing, copies of every car are made with
 * their current states and the same kerb_cars_compute_forces() calls the
 * adapter made (one for all cars per sub-step, with the same sub-step
 * length and inputs) are timed on the copies (force time), as are the
 * kerb_track_surface_contact() lookups the adapter makes (surface time).
 * Box2D's share is total - force - surface; it includes the adapter's own
 * glue (reading and writing body states, applying forces, hit reports).
 *
 * Driver: 100 cars spread along the track's line, each with its own
 * kerb_driver (skills and seeds spread), at 60 Hz on kerb's integrator:
 * kerb_driver_control() and kerb_car_step_on() timed on their own clocks,
 * per car-step, side by side (CSV rows "driver" and "driven_car").
 *
 * Each configuration runs --repeat times (3 by default) and the fastest
 * run is reported: other work on the machine can only slow a run down.
 *
 * Output: an aligned table; --csv writes CSV (a header and one line per
 * configuration), --json one JSON object per line. --quick is a sub-second run with
 * small counts (for the test suite): it checks that every figure is finite
 * and positive and that every car is still finite, and exits 1 otherwise.
 * Timings are never checked.
 *
 * --compare times two builds of kerb against each other in one process
 * (bench_compare.c).
 */
#define _POSIX_C_SOURCE 199309L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "kerb/kerb.h"
#include "kerb/kerb_driver.h"
#include "kerb/kerb_track.h"
#ifdef KERB_BENCH_HAVE_IO
#include "kerb/kerb_io.h"
#endif
#ifdef KERB_BENCH_HAVE_BOX2D
#include "kerb/kerb_box2d.h"
#endif

#include "assets.h"
#include "bench_fleet.h"

typedef enum output_format { OUT_TABLE, OUT_CSV, OUT_JSON } output_format;

/* One measured configuration. */
typedef struct bench_result {
    const char *mode; /* "standalone", "batch" or "box2d" */
    long cars;
    long steps;             /* 60 Hz steps timed */
    double substeps;        /* internal sub-steps per 60 Hz step (mean) */
    double max_substep;     /* the def's max_substep (s) */
    double ns_per_car_step; /* whole step, per car */
    double car_steps_per_s;
    double ns_per_substep; /* per car and sub-step */
    /* Box2D runs only (ns per 60 Hz step, all cars together). */
    double total_ns;
    double force_ns;
    double surface_ns;
    double box2d_ns;
    double force_share; /* force_ns / box2d_ns */
    long errors;        /* steps that returned an error */
} bench_result;

static int finite_car(const kerb_car *car) {
    const kerb_body_state *b = &car->body;
    return isfinite(b->position.x) && isfinite(b->position.y) && isfinite(b->heading) && isfinite(b->velocity.x) &&
           isfinite(b->velocity.y) && isfinite(b->yaw_rate) && isfinite(car->engine_rpm);
}

/* ---- standalone ---------------------------------------------------------- */

static int bench_standalone(const kerb_car_def *base, double max_substep, int batch, long n, double budget,
                            long min_steps, long max_steps, bench_result *res) {
    kerb_car_def def = *base;
    if (max_substep > 0.0) def.max_substep = max_substep;
    kerb_car_model model;
    kerb_error err;
    if (kerb_car_model_init(&model, &def, &err) != KERB_OK) {
        fprintf(stderr, "kerb-bench: model: %s %s\n", err.field, err.message);
        return 0;
    }
    kerb_car *cars = malloc((size_t)n * sizeof *cars);
    car_pattern *pats = malloc((size_t)n * sizeof *pats);
    kerb_car_input *inputs = malloc((size_t)n * sizeof *inputs);
    kerb_car **ptrs = malloc((size_t)n * sizeof *ptrs);
    if (!cars || !pats || !inputs || !ptrs) {
        fprintf(stderr, "kerb-bench: out of memory for %ld cars\n", n);
        free(cars);
        free(pats);
        free(inputs);
        free(ptrs);
        return 0;
    }
    for (long i = 0; i < n; ++i) {
        kerb_vec2 pos;
        double heading, speed;
        bench_start((unsigned long)i, &pos, &heading, &speed);
        ptrs[i] = &cars[i];
        kerb_car_init(&cars[i], &model, pos, heading);
        kerb_car_set_rolling(&cars[i], speed);
        pats[i] = bench_pattern_for((unsigned long)i);
    }
    const double dt = 1.0 / BENCH_HZ;
    double timed = 0.0;
    long steps = 0, errors = 0;
    /* Untimed warm-up (two steps, one for large fleets), then timed steps
     * until the budget is spent. */
    const long warmup = n >= 10000 ? 1 : 2;
    for (long k = 0;; ++k) {
        const double t = (double)k * dt;
        for (long i = 0; i < n; ++i) inputs[i] = bench_input_at(&pats[i], t);
        const double t0 = bench_now_seconds();
        if (batch) {
            if (kerb_cars_step(ptrs, inputs, NULL, (int)n, dt, NULL) != KERB_OK) ++errors;
        } else {
            for (long i = 0; i < n; ++i)
                if (kerb_car_step(&cars[i], &inputs[i], dt) != KERB_OK) ++errors;
        }
        const double t1 = bench_now_seconds();
        if (k < warmup) continue;
        timed += t1 - t0;
        ++steps;
        if (steps >= max_steps || (steps >= min_steps && timed >= budget)) break;
    }
    int ok = errors == 0;
    for (long i = 0; i < n; ++i)
        if (!finite_car(&cars[i])) ok = 0;
    const int sub = (int)ceil(dt / def.max_substep - 1e-9);
    memset(res, 0, sizeof *res);
    res->mode = batch ? "batch" : "standalone";
    res->cars = n;
    res->steps = steps;
    res->substeps = sub < 1 ? 1 : sub;
    res->max_substep = def.max_substep;
    res->ns_per_car_step = timed * 1e9 / ((double)steps * (double)n);
    res->car_steps_per_s = 1e9 / res->ns_per_car_step;
    res->ns_per_substep = res->ns_per_car_step / res->substeps;
    res->errors = errors;
    free(cars);
    free(pats);
    free(inputs);
    free(ptrs);
    return ok;
}

/* ---- Box2D --------------------------------------------------------------- */

#ifdef KERB_BENCH_HAVE_BOX2D

/* Start poses spread along the track: rows every `row_gap` metres along the
 * line's polyline, up to `across` cars side by side 3 m apart. */
static long spread_along(const kerb_vec2 *line, int points, long n, kerb_track_slot *out) {
    const int across = 5;
    const double row_gap = 7.0;
    double length = 0.0;
    for (int i = 0; i < points; ++i) {
        const kerb_vec2 a = line[i], b = line[(i + 1) % points];
        length += hypot(b.x - a.x, b.y - a.y);
    }
    const long rows = (long)(length / row_gap);
    if (rows < 1) return 0;
    long placed = 0;
    for (long r = 0; r < rows && placed < n; ++r) {
        double s = (double)r * row_gap;
        int seg = 0;
        for (;;) {
            const kerb_vec2 a = line[seg], b = line[(seg + 1) % points];
            const double l = hypot(b.x - a.x, b.y - a.y);
            if (s <= l || seg == points - 1) {
                const double u = l > 0.0 ? s / l : 0.0;
                const double hx = l > 0.0 ? (b.x - a.x) / l : 1.0, hy = l > 0.0 ? (b.y - a.y) / l : 0.0;
                for (int c = 0; c < across && placed < n; ++c) {
                    const double off = 3.0 * ((double)c - 0.5 * (across - 1));
                    out[placed].position.x = a.x + u * (b.x - a.x) - hy * off;
                    out[placed].position.y = a.y + u * (b.y - a.y) + hx * off;
                    out[placed].heading = atan2(hy, hx);
                    ++placed;
                }
                break;
            }
            s -= l;
            ++seg;
        }
    }
    return placed;
}

/* The track's line as the polyline through its points. */
static int line_polyline(const kerb_track *track, kerb_vec2 *pts, int cap) {
    int n = 0;
    for (int i = 0; i < track->line.point_count && n < cap; ++i) pts[n++] = track->line.points[i].position;
    return n;
}

static int bench_box2d(const kerb_car_def *def, const kerb_track *track, const kerb_vec2 *line, int line_points, long n,
                       double budget, long min_steps, long max_steps, bench_result *res) {
    kerb_car_model model;
    kerb_error err;
    if (kerb_car_model_init(&model, def, &err) != KERB_OK) return 0;
    kerb_car *cars = malloc((size_t)n * sizeof *cars);
    kerb_car *copies = malloc((size_t)n * sizeof *copies);
    car_pattern *pats = malloc((size_t)n * sizeof *pats);
    kerb_car_input *inputs = malloc((size_t)n * sizeof *inputs);
    kerb_track_slot *slots = malloc((size_t)n * sizeof *slots);
    kerb_car **copy_ptrs = malloc((size_t)n * sizeof *copy_ptrs);
    kerb_body_state *bodies = malloc((size_t)n * sizeof *bodies);
    kerb_surface_contact *contacts = malloc((size_t)n * sizeof *contacts);
    kerb_car_forces *forces = malloc((size_t)n * sizeof *forces);
    kerb_b2_world *world = NULL;
    int ok = 0;
    if (!cars || !copies || !pats || !inputs || !slots || !copy_ptrs || !bodies || !contacts || !forces) goto done;
    for (long i = 0; i < n; ++i) copy_ptrs[i] = &copies[i];
    long placed = 0;
    if (line_points >= 2) placed = spread_along(line, line_points, n, slots);
    if (placed < n) {
        /* No line: a lattice behind the first grid slot. */
        const kerb_track_slot g = track->grid_count > 0 ? track->grid[0] : slots[0];
        for (long i = placed; i < n; ++i) {
            slots[i].position.x = g.position.x - 7.0 * (double)(i / 4);
            slots[i].position.y = g.position.y + 3.0 * ((double)(i % 4) - 1.5);
            slots[i].heading = g.heading;
        }
    }
    const kerb_b2_world_def wd = kerb_b2_default_world_def();
    world = kerb_b2_world_create(&wd);
    if (!world || kerb_b2_world_set_track(world, track) != KERB_OK) goto done;
    for (long i = 0; i < n; ++i) {
        kerb_car_init(&cars[i], &model, slots[i].position, slots[i].heading);
        kerb_car_set_rolling(&cars[i], 5.0 + 25.0 * bench_unit_hash((unsigned long)i, 9u));
        pats[i] = bench_pattern_for((unsigned long)i);
        if (!kerb_b2_car_add(world, &cars[i])) goto done;
    }
    const double dt = 1.0 / BENCH_HZ;
    double t_total = 0.0, t_force = 0.0, t_surface = 0.0, substeps_sum = 0.0;
    long steps = 0, errors = 0;
    for (long k = 0;; ++k) {
        const double t = (double)k * dt;
        for (long i = 0; i < n; ++i) inputs[i] = bench_input_at(&pats[i], t);
        memcpy(copies, cars, (size_t)n * sizeof *cars);
        const double t0 = bench_now_seconds();
        if (kerb_b2_world_step(world, inputs, dt, KERB_B2_WORLD_SUBSTEPS) != KERB_OK) ++errors;
        const double t1 = bench_now_seconds();
        const int sub = kerb_b2_world_last_substeps(world);
        const double h = dt / sub;
        /* The same kerb work again, on copies of the cars as they were:
         * the adapter's surface lookups, then its one batch call. */
        double ts = 0.0, tf = 0.0;
        for (int j = 0; j < sub; ++j) {
            const double a0 = bench_now_seconds();
            for (long i = 0; i < n; ++i) kerb_track_surface_contact(track, &copies[i], &contacts[i], NULL);
            const double a1 = bench_now_seconds();
            for (long i = 0; i < n; ++i) bodies[i] = copies[i].body;
            kerb_cars_compute_forces(copy_ptrs, bodies, inputs, contacts, (int)n, h, forces, NULL);
            const double a2 = bench_now_seconds();
            ts += a1 - a0;
            tf += a2 - a1;
        }
        if (k < 2) continue;
        t_total += t1 - t0;
        t_surface += ts;
        t_force += tf;
        substeps_sum += sub;
        ++steps;
        if (steps >= max_steps || (steps >= min_steps && t_total >= budget)) break;
    }
    ok = 1;
    for (long i = 0; i < n; ++i)
        if (!finite_car(&cars[i])) ok = 0;
    memset(res, 0, sizeof *res);
    res->mode = "box2d";
    res->cars = n;
    res->steps = steps;
    res->substeps = substeps_sum / (double)steps;
    res->max_substep = def->max_substep;
    res->total_ns = t_total * 1e9 / (double)steps;
    res->force_ns = t_force * 1e9 / (double)steps;
    res->surface_ns = t_surface * 1e9 / (double)steps;
    res->box2d_ns = res->total_ns - res->force_ns - res->surface_ns;
    res->force_share = res->box2d_ns > 0.0 ? res->force_ns / res->box2d_ns : 0.0;
    res->ns_per_car_step = res->total_ns / (double)n;
    res->car_steps_per_s = 1e9 / res->ns_per_car_step;
    res->ns_per_substep = res->ns_per_car_step / res->substeps;
    res->errors = errors;
done:
    kerb_b2_world_destroy(world);
    free(cars);
    free(copies);
    free(pats);
    free(inputs);
    free(slots);
    free(copy_ptrs);
    free(bodies);
    free(contacts);
    free(forces);
    return ok;
}
#endif

/* ---- output -------------------------------------------------------------- */

/* ---- driver -------------------------------------------------------------- */

#ifdef KERB_BENCH_HAVE_IO
/* n cars on the track's line, each with its own driver (skills and seeds
 * spread), stepped at 60 Hz on kerb's integrator with the track's surfaces.
 * Each step times the n kerb_driver_control() calls and then the n
 * kerb_car_step_on() calls on their own clocks (ns per car-step each). */
static int bench_driver(const kerb_car_def *def, const kerb_track *track, long n, long steps, double *driver_ns,
                        double *car_ns) {
    kerb_car_model model;
    if (kerb_car_model_init(&model, def, NULL) != KERB_OK) return 0;
    kerb_driver *drivers = calloc((size_t)n, sizeof *drivers);
    kerb_car *cars = calloc((size_t)n, sizeof *cars);
    kerb_car_input *inputs = calloc((size_t)n, sizeof *inputs);
    kerb_surface_contact *contacts = calloc((size_t)n, sizeof *contacts);
    int ok = drivers && cars && inputs && contacts;
    for (long i = 0; ok && i < n; ++i) {
        kerb_vec2 p;
        double heading;
        kerb_track_line_point_at(&track->line, track->line.length * (double)i / (double)n, &p, &heading, NULL);
        ok = kerb_driver_init(&drivers[i], &model, track, (double)(i % 5) / 4.0, (uint64_t)i + 1) == KERB_OK &&
             kerb_car_init(&cars[i], &model, p, heading) == KERB_OK && kerb_car_set_rolling(&cars[i], 15.0) == KERB_OK;
    }
    double td = 0.0, tc = 0.0;
    const double dt = 1.0 / 60.0;
    for (long k = 0; ok && k < steps; ++k) {
        for (long i = 0; i < n; ++i) kerb_track_surface_contact(track, &cars[i], &contacts[i], NULL);
        const double t0 = bench_now_seconds();
        for (long i = 0; i < n; ++i)
            if (kerb_driver_control(&drivers[i], &cars[i], NULL, 0, dt, &inputs[i]) != KERB_OK) ok = 0;
        const double t1 = bench_now_seconds();
        for (long i = 0; i < n; ++i)
            if (kerb_car_step_on(&cars[i], &inputs[i], &contacts[i], dt) != KERB_OK) ok = 0;
        const double t2 = bench_now_seconds();
        td += t1 - t0;
        tc += t2 - t1;
    }
    *driver_ns = td * 1e9 / (double)(n * steps);
    *car_ns = tc * 1e9 / (double)(n * steps);
    free(drivers);
    free(cars);
    free(inputs);
    free(contacts);
    return ok && isfinite(*driver_ns) && isfinite(*car_ns) && *driver_ns > 0.0 && *car_ns > 0.0;
}
#endif

static void print_result(output_format fmt, const bench_result *r, size_t state_bytes, size_t model_bytes) {
    if (fmt == OUT_CSV) {
        printf("%s,%ld,%ld,%.3f,%.9g,%.2f,%.0f,%.2f,%.0f,%.0f,%.0f,%.0f,%.4f,%zu,%zu,%ld\n", r->mode, r->cars, r->steps,
               r->substeps, r->max_substep, r->ns_per_car_step, r->car_steps_per_s, r->ns_per_substep, r->total_ns,
               r->force_ns, r->surface_ns, r->box2d_ns, r->force_share, state_bytes, model_bytes, r->errors);
    } else if (fmt == OUT_JSON) {
        printf("{\"mode\":\"%s\",\"cars\":%ld,\"steps\":%ld,\"substeps\":%.3f,\"max_substep\":%.9g,"
               "\"ns_per_car_step\":%.2f,\"car_steps_per_s\":%.0f,\"ns_per_substep\":%.2f,"
               "\"total_ns_per_step\":%.0f,\"force_ns_per_step\":%.0f,"
               "\"surface_ns_per_step\":%.0f,\"box2d_ns_per_step\":%.0f,"
               "\"force_share_of_box2d\":%.4f,\"state_bytes\":%zu,\"model_bytes\":%zu,"
               "\"errors\":%ld}\n",
               r->mode, r->cars, r->steps, r->substeps, r->max_substep, r->ns_per_car_step, r->car_steps_per_s,
               r->ns_per_substep, r->total_ns, r->force_ns, r->surface_ns, r->box2d_ns, r->force_share, state_bytes,
               model_bytes, r->errors);
    } else if (strcmp(r->mode, "box2d") != 0) {
        printf("%-10s %8ld %7ld %4.0f  1/%-4.0f %12.1f %14.0f %11.1f\n", r->mode, r->cars, r->steps, r->substeps,
               1.0 / r->max_substep, r->ns_per_car_step, r->car_steps_per_s, r->ns_per_substep);
    } else {
        printf("%-10s %8ld %7ld %4.1f  1/%-4.0f %12.1f %14.0f %11.1f   total %9.3f ms  "
               "kerb forces %8.3f ms  surfaces %8.3f ms  Box2D %9.3f ms  forces/Box2D %5.1f %%\n",
               r->mode, r->cars, r->steps, r->substeps, 1.0 / r->max_substep, r->ns_per_car_step, r->car_steps_per_s,
               r->ns_per_substep, r->total_ns * 1e-6, r->force_ns * 1e-6, r->surface_ns * 1e-6, r->box2d_ns * 1e-6,
               100.0 * r->force_share);
    }
}

static int sane(const bench_result *r) {
    int ok = r->steps > 0 && isfinite(r->ns_per_car_step) && r->ns_per_car_step > 0.0 && isfinite(r->car_steps_per_s) &&
             r->car_steps_per_s > 0.0 && r->errors == 0;
    if (strcmp(r->mode, "box2d") == 0)
        ok = ok && isfinite(r->total_ns) && r->total_ns > 0.0 && isfinite(r->force_ns) && r->force_ns > 0.0 &&
             isfinite(r->surface_ns) && r->surface_ns >= 0.0;
    return ok;
}

static const char *const usage_text = "usage: kerb-bench [--quick] [--csv | --json] [--repeat N] [--track FILE]\n"
                                      "       kerb-bench --compare LIB_A LIB_B [--frames N] [--quick]\n"
                                      "  --quick       sub-second run with small counts; checks the figures are sane\n"
                                      "  --repeat N    run each configuration N times and report the fastest\n"
                                      "                (default 3, 1 with --quick): a shared machine only ever\n"
                                      "                slows a run down\n"
                                      "  --csv         CSV output (header and one line per run)\n"
                                      "  --json        one JSON object per run and line\n"
                                      "  --track FILE  track for the Box2D runs (default: the bundled kerb_ring.ini)\n"
                                      "  --compare LIB_A LIB_B\n"
                                      "                two shared-library builds of kerb (one version), loaded\n"
                                      "                side by side and stepped in turns with 1,000 cars: the\n"
                                      "                ratio of their times, and whether their results agree\n"
                                      "  --frames N    frames for --compare (default 600; 20 with --quick)\n";

int main(int argc, char **argv) {
    output_format fmt = OUT_TABLE;
    int quick = 0, repeat = 0;
    long frames = 0;
    const char *track_path = "kerb_ring.ini";
    const char *compare[2] = {NULL, NULL};
    for (int i = 1; i < argc; ++i) {
        /* An option that takes values, without them. */
        const int wants =
            strcmp(argv[i], "--compare") == 0 ? 2
            : strcmp(argv[i], "--frames") == 0 || strcmp(argv[i], "--track") == 0 || strcmp(argv[i], "--repeat") == 0
                ? 1
                : 0;
        if (i + wants >= argc) {
            fprintf(stderr, "kerb-bench: %s takes %s\n%s", argv[i], wants == 2 ? "two libraries" : "a value",
                    usage_text);
            return 2;
        }
        if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[i], "--compare") == 0) {
            compare[0] = argv[++i];
            compare[1] = argv[++i];
        } else if (strcmp(argv[i], "--frames") == 0) {
            frames = atol(argv[++i]);
            if (frames < 1 || frames > 1000000) {
                fprintf(stderr, "kerb-bench: --frames takes 1 to 1000000\n%s", usage_text);
                return 2;
            }
        } else if (strcmp(argv[i], "--csv") == 0)
            fmt = OUT_CSV;
        else if (strcmp(argv[i], "--json") == 0)
            fmt = OUT_JSON;
        else if (strcmp(argv[i], "--track") == 0)
            track_path = argv[++i];
        else if (strcmp(argv[i], "--repeat") == 0) {
            repeat = atoi(argv[++i]);
            if (repeat < 1 || repeat > 100) {
                fprintf(stderr, "kerb-bench: --repeat takes 1 to 100\n%s", usage_text);
                return 2;
            }
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(usage_text, stdout);
            return 0;
        } else {
            fprintf(stderr, "kerb-bench: unknown option '%s'\n%s", argv[i], usage_text);
            return 2;
        }
    }
    if (compare[0])
        return bench_compare(compare[0], compare[1], quick ? 100 : 1000, frames ? frames : quick ? 20 : 600);
    char track_buf[4300];
    track_path = kerb_demo_find_asset(argv[0], "tracks", track_path, track_buf, sizeof track_buf);
    (void)track_path;
    if (repeat == 0) repeat = quick ? 1 : 3;

    const kerb_car_def def = kerb_corvette_c5_def();
    const size_t state_bytes = sizeof(kerb_car), model_bytes = sizeof(kerb_car_model);
    int ok = 1;
    bench_result r;

    if (fmt == OUT_TABLE) {
        printf("kerb-bench: kerb %s, Corvette C5 preset (max_substep 1/%.4g s), %d Hz steps, "
               "%s run\n",
               kerb_version_string(), 1.0 / def.max_substep, BENCH_HZ, quick ? "quick" : "full");
        printf("state per car: %zu bytes (sizeof(kerb_car)); shared model: %zu bytes "
               "(sizeof(kerb_car_model), once)\n",
               state_bytes, model_bytes);
        printf("\n");
        printf("%-10s %8s %7s %4s  %-6s %12s %14s %11s\n", "mode", "cars", "steps", "sub", "max_h", "ns/car-step",
               "car-steps/s", "ns/substep");
    } else if (fmt == OUT_CSV) {
        printf("mode,cars,steps,substeps,max_substep,ns_per_car_step,car_steps_per_s,"
               "ns_per_substep,total_ns_per_step,force_ns_per_step,surface_ns_per_step,"
               "box2d_ns_per_step,force_share_of_box2d,state_bytes,model_bytes,errors\n");
    }

    /* Standalone: car counts, and step counts bounded by a time budget. */
    static const long counts[3] = {1, 1000, 100000};
    const double budget = quick ? 0.02 : 0.2;
    /* The preset's own max_substep, then 1/240 s and 1/60 s (one sub-step
     * per 60 Hz step) unless the preset already uses that value. */
    double substeps[3] = {def.max_substep, 0.0, 0.0};
    int settings = 1;
    if (fabs(def.max_substep - 1.0 / 240.0) > 1e-12) substeps[settings++] = 1.0 / 240.0;
    if (fabs(def.max_substep - 1.0 / 60.0) > 1e-12) substeps[settings++] = 1.0 / 60.0;
    for (int s = 0; s < settings; ++s) {
        for (int c = 0; c < 3; ++c) {
            long n = counts[c];
            if (quick && n > 1000) n = 2000;
            const long min_steps = n >= 100000 ? 2 : 10;
            const long max_steps = quick ? 200 : (n == 1 ? 100000 : 20000);
            for (int batch = 0; batch < 2; ++batch) {
                for (int k = 0; k < repeat; ++k) {
                    bench_result run;
                    memset(&run, 0, sizeof run);
                    if (!bench_standalone(&def, substeps[s], batch, n, budget, min_steps, max_steps, &run)) ok = 0;
                    if (!sane(&run)) ok = 0;
                    if (k == 0 || run.ns_per_car_step < r.ns_per_car_step) r = run;
                }
                print_result(fmt, &r, state_bytes, model_bytes);
            }
        }
    }

#ifdef KERB_BENCH_HAVE_IO
    {
        /* The driver beside the car it drives: 100 cars on the track. */
        kerb_track *track = calloc(1, sizeof *track);
        kerb_io_error ierr;
        if (!track || kerb_io_track_load(track_path, track, &ierr) != KERB_IO_OK || !track->line.valid) {
            fprintf(stderr, "kerb-bench: %s: cannot read the track or it has no [line]\n", track_path);
            free(track);
            return 1;
        }
        const long n = 100, steps = quick ? 30 : 1200;
        double best_driver = 0.0, best_car = 0.0;
        for (int k = 0; k < repeat; ++k) {
            double driver_ns = 0.0, car_ns = 0.0;
            if (!bench_driver(&def, track, n, steps, &driver_ns, &car_ns)) ok = 0;
            if (k == 0 || driver_ns < best_driver) best_driver = driver_ns;
            if (k == 0 || car_ns < best_car) best_car = car_ns;
        }
        if (fmt == OUT_TABLE)
            printf("\ndriver     %8ld %7ld   kerb_driver_control %.1f ns/car-step, kerb_car_step_on %.1f ns/car-step "
                   "(driver/car %.2f)\n",
                   n, steps, best_driver, best_car, best_car > 0.0 ? best_driver / best_car : 0.0);
        else if (fmt == OUT_CSV)
            printf("driver,%ld,%ld,1,%.9g,%.2f,%.0f,,,,,,,%zu,%zu,0\ndriven_car,%ld,%ld,1,%.9g,%.2f,%.0f,,,,,,,%zu,%zu,"
                   "0\n",
                   n, steps, def.max_substep, best_driver, 1e9 / best_driver, sizeof(kerb_driver), model_bytes, n,
                   steps, def.max_substep, best_car, 1e9 / best_car, state_bytes, model_bytes);
        else
            printf("{\"mode\":\"driver\",\"cars\":%ld,\"steps\":%ld,\"driver_ns_per_car_step\":%.2f,"
                   "\"car_ns_per_car_step\":%.2f,\"driver_over_car\":%.4f}\n",
                   n, steps, best_driver, best_car, best_car > 0.0 ? best_driver / best_car : 0.0);
        free(track);
    }
#endif

#ifdef KERB_BENCH_HAVE_BOX2D
    {
        kerb_track *track = calloc(1, sizeof *track);
        kerb_vec2 line[512];
        int line_points = 0;
        kerb_io_error ierr;
        if (!track || kerb_io_track_load(track_path, track, &ierr) != KERB_IO_OK) {
            char buf[600];
            if (track) fprintf(stderr, "kerb-bench: %s\n", kerb_io_error_format(&ierr, buf, sizeof buf));
            free(track);
            return 1;
        }
        line_points = line_polyline(track, line, 512);
        static const long b2_counts[3] = {1, 100, 1000};
        if (fmt == OUT_TABLE) printf("\n");
        for (int c = 0; c < 3; ++c) {
            long n = b2_counts[c];
            if (quick && n > 100) n = 100;
            const long max_steps = quick ? 20 : 5000;
            for (int k = 0; k < repeat; ++k) {
                bench_result run;
                memset(&run, 0, sizeof run);
                if (!bench_box2d(&def, track, line, line_points, n, quick ? 0.05 : 0.4, 5, max_steps, &run)) ok = 0;
                if (!sane(&run)) ok = 0;
                if (k == 0 || run.total_ns < r.total_ns) r = run;
            }
            print_result(fmt, &r, state_bytes, model_bytes);
        }
        free(track);
        if (fmt == OUT_TABLE)
            printf("\nBox2D runs: total = kerb_b2_world_step(); kerb forces = the same\n"
                   "kerb_cars_compute_forces() calls (one per sub-step) timed on copies of the\n"
                   "cars; surfaces = the adapter's kerb_track_surface_contact() lookups, timed\n"
                   "the same way; Box2D = total - forces - surfaces (includes the adapter).\n");
    }
#endif
    if (fmt == OUT_TABLE) printf("%s\n", ok ? "result ok" : "result FAILED (non-finite figure or car)");
    return ok ? 0 : 1;
}
