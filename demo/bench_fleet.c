/* SPDX-License-Identifier: MIT */
/* kerb-bench's field of cars: driving patterns and the clock. */
#define _POSIX_C_SOURCE 199309L

#include "bench_fleet.h"

#include <math.h>
#include <time.h>

double bench_now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double bench_unit_hash(unsigned long i, unsigned salt) {
    unsigned long long x = (unsigned long long)i * 0x9e3779b97f4a7c15ULL + salt * 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 31;
    x *= 0x94d049bb133111ebULL;
    x ^= x >> 29;
    return (double)(x >> 11) * (1.0 / 9007199254740992.0);
}

void bench_start(unsigned long i, kerb_vec2 *position, double *heading, double *speed) {
    position->x = (double)(i % 1000) * 10.0;
    position->y = (double)(i / 1000) * 10.0;
    *heading = 2.0 * BENCH_PI * bench_unit_hash(i, 7u) - BENCH_PI;
    *speed = 60.0 * bench_unit_hash(i, 9u);
}

car_pattern bench_pattern_for(unsigned long i) {
    car_pattern p;
    for (unsigned k = 0; k < 3; ++k) {
        p.phase[k] = 2.0 * BENCH_PI * bench_unit_hash(i, k + 1u);
        p.period[k] = 2.0 + 6.0 * bench_unit_hash(i, k + 11u);
    }
    return p;
}

kerb_car_input bench_input_at(const car_pattern *p, double t) {
    kerb_car_input in = kerb_default_input();
    const double w0 = sin(2.0 * BENCH_PI * t / p->period[0] + p->phase[0]);
    const double w1 = sin(2.0 * BENCH_PI * t / p->period[1] + p->phase[1]);
    const double w2 = sin(2.0 * BENCH_PI * t / p->period[2] + p->phase[2]);
    in.throttle = w0 > -0.2 ? 0.6 + 0.4 * w0 : 0.0;
    in.brake = w1 > 0.7 ? (w1 - 0.7) / 0.3 : 0.0;
    in.steer = 0.9 * w2;
    in.handbrake = w1 < -0.97 ? 1.0 : 0.0;
    return in;
}
