/* SPDX-License-Identifier: MIT */
/*
 * Determinism across builds: replays an input script (the bundled lap) on
 * kerb's standalone integrator for several car variants and prints one
 * checksum of all final states. The test suite compiles this file with the
 * core sources at -O0, at -O2 and with FMA enabled, once against the kerb
 * library as built, and with the other compiler (GCC or Clang) where there
 * is one;
 * tests/determinism_compare.cmake requires the same checksum from each.
 *
 *   test_determinism_checksum SCRIPT.csv [REPEATS]
 *
 * The script is read with a small reader of its own (t, throttle, brake,
 * steer, handbrake, gear columns in the header's order), so the program
 * needs nothing but the core. Each variant drives the script REPEATS times
 * in a row (default 3) without resetting the car.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kerb/kerb.h"

#define MAX_ROWS 200000

typedef struct row {
    double t;
    kerb_car_input in;
} row;

static row rows[MAX_ROWS];
static size_t row_count;

/* Splits a CSV line in place; returns the number of cells. */
static int split(char *line, char **cells, int cap) {
    int n = 0;
    char *p = line;
    while (n < cap) {
        cells[n++] = p;
        char *comma = strchr(p, ',');
        if (!comma) break;
        *comma = '\0';
        p = comma + 1;
    }
    for (int i = 0; i < n; ++i) {
        char *e = cells[i] + strlen(cells[i]);
        while (e > cells[i] && (e[-1] == '\n' || e[-1] == '\r' || e[-1] == ' ')) *--e = '\0';
        while (*cells[i] == ' ') ++cells[i];
    }
    return n;
}

static int read_script(const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "cannot open %s\n", path);
        return 0;
    }
    char line[1024];
    int col[6] = {-1, -1, -1, -1, -1, -1};
    static const char *const names[6] = {"t", "throttle", "brake", "steer", "handbrake", "gear"};
    int have_header = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == '\n' || line[0] == '\r') continue;
        char *cells[16];
        const int n = split(line, cells, 16);
        if (!have_header) {
            for (int i = 0; i < n; ++i)
                for (int k = 0; k < 6; ++k)
                    if (strcmp(cells[i], names[k]) == 0) col[k] = i;
            have_header = 1;
            continue;
        }
        if (row_count >= MAX_ROWS) break;
        row *r = &rows[row_count++];
        r->in = kerb_default_input();
        double v[5] = {0, 0, 0, 0, 0};
        for (int k = 0; k < 5; ++k)
            if (col[k] >= 0 && col[k] < n) v[k] = strtod(cells[col[k]], NULL);
        r->t = v[0];
        r->in.throttle = v[1];
        r->in.brake = v[2];
        r->in.steer = v[3];
        r->in.handbrake = v[4];
        if (col[5] >= 0 && col[5] < n && cells[col[5]][0] != '\0' && strcmp(cells[col[5]], "auto") != 0)
            r->in.gear = atoi(cells[col[5]]);
    }
    fclose(f);
    return row_count > 0;
}

/* The row in force at time t (the last with row.t <= t + 1e-9). */
static const kerb_car_input *sample(double t) {
    static kerb_car_input idle;
    size_t lo = 0, hi = row_count;
    if (row_count == 0 || rows[0].t > t + 1e-9) {
        idle = kerb_default_input();
        return &idle;
    }
    while (hi - lo > 1) {
        const size_t mid = lo + (hi - lo) / 2;
        if (rows[mid].t <= t + 1e-9)
            lo = mid;
        else
            hi = mid;
    }
    return &rows[lo].in;
}

static uint64_t mix(uint64_t h, uint64_t v) {
    for (int i = 0; i < 8; ++i) {
        h ^= (v >> (8 * i)) & 0xffu;
        h *= 1099511628211ULL;
    }
    return h;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s SCRIPT.csv [REPEATS]\n", argv[0]);
        return 2;
    }
    const int repeats = argc > 2 ? atoi(argv[2]) : 3;
    if (!read_script(argv[1]) || repeats < 1) return 1;
    const double end = rows[row_count - 1].t + 2.0;

    /* Variants: the C5 as it is, with Pacejka tyres and a locked diff, front
     * drive with assists, all-wheel drive with an LSD at 1/60 s sub-steps. */
    kerb_car_def defs[4];
    for (int v = 0; v < 4; ++v) defs[v] = kerb_corvette_c5_def();
    defs[1].front_tyre.model = defs[1].rear_tyre.model = KERB_TYRE_PACEJKA;
    defs[1].driveline.differential = KERB_DIFF_LOCKED;
    defs[2].driveline.layout = KERB_DRIVE_FRONT;
    defs[2].assists.abs = 1.0;
    defs[2].assists.traction_control = 1.0;
    defs[2].assists.stability = 0.7;
    defs[3].driveline.layout = KERB_DRIVE_ALL;
    defs[3].driveline.differential = KERB_DIFF_LIMITED_SLIP;
    defs[3].max_substep = 1.0 / 60.0;

    uint64_t total = 14695981039346656037ULL;
    for (int v = 0; v < 4; ++v) {
        kerb_car_model model;
        kerb_error err;
        if (kerb_car_model_init(&model, &defs[v], &err) != KERB_OK) {
            fprintf(stderr, "variant %d: %s %s\n", v, err.field, err.message);
            return 1;
        }
        kerb_car car;
        kerb_vec2 start = {60.0, 0.0};
        kerb_car_init(&car, &model, start, 0.0);
        const long steps = (long)(end * 60.0 + 0.5);
        for (int rep = 0; rep < repeats; ++rep) {
            for (long k = 0; k < steps; ++k) {
                const kerb_result r = kerb_car_step(&car, sample((double)k / 60.0), 1.0 / 60.0);
                if (r != KERB_OK) {
                    fprintf(stderr, "variant %d: step %ld: %s\n", v, k, kerb_result_string(r));
                    return 1;
                }
            }
        }
        const uint64_t c = kerb_car_checksum(&car);
        printf("variant %d: x %.17g y %.17g heading %.17g checksum 0x%016llx\n", v, car.body.position.x,
               car.body.position.y, car.body.heading, (unsigned long long)c);
        total = mix(total, c);
    }
    printf("checksum 0x%016llx\n", (unsigned long long)total);
    return 0;
}
