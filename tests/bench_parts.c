/* SPDX-License-Identifier: MIT */
/*
 * Where a batch step's time goes: the benchmark's 1,000-car field (the C5
 * at 60 Hz, kerb-bench's driving patterns), timed through kerb_cars_step()
 * whole, and through its implicit four-wheel solve alone, in SIMD lanes and
 * car by car, on sub-steps set up from the same states (the lanes read them
 * from each sub-step, as the batch step's solves after its first do). The
 * solve is internal: this program compiles the core in. Figures are per
 * car-step, from the run of three whose whole step was quickest. It fails
 * if a lane's result differs from the car-by-car solve's.
 *
 * usage: bench_parts [--quick]
 */
#define _POSIX_C_SOURCE 199309L

#include <stdio.h>
#include <string.h>

#include "bench_fleet.h"
#include "kerb/kerb.h"
#include "kerb_batch.h"

enum { CARS = 1000 };

static kerb_car cars[CARS], probe[CARS];
static kerb_car *car_ptr[CARS];
static kerb_car_input inputs[CARS];
static kerb_substep st[CARS], ref[CARS];
static int key[CARS];
static car_pattern patterns[CARS];

/* The lane solve over the sub-steps, in runs of one layout (key[], as the
 * batch step groups them, three cars at least): returns the cars it took. */
static long solve_in_lanes(int width) {
    long taken = 0;
#if KERB_HAVE_LANES
    for (int i = 0; i < CARS;) {
        kerb_substep *lanes[KERB_LANES_MAX];
        const int first = i;
        int count = 0;
        while (i < CARS && count < width && key[i] == key[first]) lanes[count++] = &st[i++];
        for (int j = count; j < width; ++j) lanes[j] = lanes[0];
        if (key[first] < 0 || count < 3) continue;
        if (width == 8)
            kerb_wheels_solve_lanes8(lanes, count, NULL);
        else
            kerb_wheels_solve_lanes4(lanes, count, NULL);
        taken += count;
    }
#else
    (void)width;
#endif
    return taken;
}

int main(int argc, char **argv) {
    const int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const int steps = quick ? 10 : 300, runs = quick ? 1 : 3;
    static kerb_car_model model;
    const kerb_car_def def = kerb_corvette_c5_def();
    if (kerb_car_model_init(&model, &def, NULL) != KERB_OK) return 1;
    const int width = kerb_lanes_available();
    double best[3] = {1e30, 1e30, 1e30}; /* whole step, lane solve, solve car by car (s per car-step) */
    long in_lanes = 0, best_in_lanes = 0;
    for (int run = 0; run < runs; ++run) {
        for (unsigned long i = 0; i < CARS; ++i) {
            kerb_vec2 position;
            double heading, speed;
            bench_start(i, &position, &heading, &speed);
            kerb_car_init(&cars[i], &model, position, heading);
            kerb_car_set_rolling(&cars[i], speed);
            car_ptr[i] = &cars[i];
            patterns[i] = bench_pattern_for(i);
        }
        double whole = 0.0, lanes = 0.0, alone = 0.0;
        in_lanes = 0;
        for (int k = 0; k < steps; ++k) {
            for (int i = 0; i < CARS; ++i) inputs[i] = bench_input_at(&patterns[i], k / 60.0);
            /* The solve's inputs, as the step would set them up. */
            for (int i = 0; i < CARS; ++i) {
                probe[i] = cars[i];
                kerb_substep_begin(&probe[i], &inputs[i], NULL, 1.0 / 60.0, 1, &st[i]);
                kerb_substep_take_inputs(&st[i]);
                key[i] = kerb_wheels_lanes_key(&st[i]);
                ref[i] = st[i];
            }
            double t0 = bench_now_seconds();
            if (width) in_lanes += solve_in_lanes(width);
            lanes += bench_now_seconds() - t0;
            t0 = bench_now_seconds();
            for (int i = 0; i < CARS; ++i) kerb_wheels_solve(ref[i].wi, &ref[i].par, ref[i].wo, ref[i].transfer);
            alone += bench_now_seconds() - t0;
            for (int i = 0; i < CARS && width; ++i)
                if (memcmp(st[i].wo, ref[i].wo, sizeof st[i].wo) != 0 ||
                    memcmp(st[i].transfer, ref[i].transfer, sizeof st[i].transfer) != 0) {
                    printf("bench_parts: car %d, step %d: the lane solve differs from the car-by-car one\n", i, k);
                    return 1;
                }
            t0 = bench_now_seconds();
            if (kerb_cars_step(car_ptr, inputs, NULL, CARS, 1.0 / 60.0, NULL) != KERB_OK) return 1;
            whole += bench_now_seconds() - t0;
        }
        const double per[3] = {whole / ((double)steps * CARS), in_lanes ? lanes / (double)in_lanes : 0.0,
                               alone / ((double)steps * CARS)};
        if (per[0] < best[0]) { /* all three from one run, so they compare */
            for (int p = 0; p < 3; ++p) best[p] = per[p];
            best_in_lanes = in_lanes;
        }
    }
    printf("bench_parts: %d cars, %d steps at 60 Hz, %d-wide lanes (0: none), best of %d run(s)\n", CARS, steps, width,
           runs);
    printf("kerb_cars_step, whole          %8.1f ns per car-step\n", 1e9 * best[0]);
    if (width)
        printf("the wheel solve alone, lanes   %8.1f ns per car  (%.0f %% of the step; %ld of %ld cars)\n",
               1e9 * best[1], 100.0 * best[1] / best[0], best_in_lanes, (long)steps * CARS);
    printf("the wheel solve alone, by car  %8.1f ns per car\n", 1e9 * best[2]);
    printf("result ok\n");
    return 0;
}
