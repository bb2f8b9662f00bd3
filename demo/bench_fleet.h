/* SPDX-License-Identifier: MIT */
/* kerb-bench's field of cars: each car's own driving pattern, and the clock.
 * Shared by the benchmark's modes (kerb_bench.c, bench_compare.c). */
#ifndef KERB_BENCH_FLEET_H
#define KERB_BENCH_FLEET_H

#include "kerb/kerb.h"

#define BENCH_HZ 60
#define BENCH_PI 3.14159265358979323846

/* Per-car driving pattern: throttle, brake and steer waves with the car's own
 * phases and periods, an occasional handbrake pull, automatic gearbox. */
typedef struct car_pattern {
    double phase[3];
    double period[3];
} car_pattern;

/* Monotonic time (s). */
double bench_now_seconds(void);
/* A cheap deterministic hash to [0, 1): gives each car its own phases. */
double bench_unit_hash(unsigned long i, unsigned salt);
/* Where car i of a standalone field starts: on a 10 m grid, 1,000 cars a
 * row, facing its own way, at its own speed (m/s): so that the timed steps
 * see cars cruising, braking and turning, not only launching. */
void bench_start(unsigned long i, kerb_vec2 *position, double *heading, double *speed);
/* Car i's pattern, and its input at time t (s). */
car_pattern bench_pattern_for(unsigned long i);
kerb_car_input bench_input_at(const car_pattern *p, double t);

/* kerb-bench --compare: see bench_compare.c. Returns the exit status. */
int bench_compare(const char *lib_a, const char *lib_b, long cars, long frames);

#endif
