/* The batch step: many cars at once, KERB_LANES at a time. Each car runs
 * the same three phases as kerb_car_step_on() (kerb_substep_begin, the wheel
 * solve, kerb_substep_end); the wheel solve, the step's costliest part, is
 * shared by the cars of a chunk that have the same structure, one car per
 * SIMD lane (driveline_lanes.c). The rest solve alone. Either way every
 * car's result is the one kerb_car_step_on() gives it, bit for bit. */
#include <string.h>

#include "kerb_internal.h"
#include "kerb_lanes.h"

/* The most common key among the lanes that have one, and how many have
 * it; -1 if none has. */
static int common_key(const int key[KERB_LANES], const int active[KERB_LANES], int n, int *how_many) {
    int best = -1, best_count = 0;
    for (int l = 0; l < n; ++l) {
        if (!active[l] || key[l] < 0) continue;
        int same = 0;
        for (int j = 0; j < n; ++j) same += active[j] && key[j] == key[l];
        if (same > best_count) {
            best = key[l];
            best_count = same;
        }
    }
    *how_many = best_count;
    return best;
}

/* Up to KERB_LANES cars, each by dt. */
static void step_chunk(kerb_car *cars, const kerb_car_input *inputs, const kerb_surface_contact *surfaces, int n,
                       double dt, kerb_result *results) {
    kerb_car before[KERB_LANES];
    kerb_substep st[KERB_LANES];
    int substeps[KERB_LANES], most = 0;
    for (int l = 0; l < n; ++l) {
        const kerb_surface_contact *surf = surfaces ? &surfaces[l] : NULL;
        results[l] = kerb_car_step_check(&cars[l], &inputs[l], surf, dt);
        substeps[l] = 0;
        if (results[l] != KERB_OK) continue;
        substeps[l] = kerb_car_substeps(&cars[l], dt);
        if (substeps[l] > most) most = substeps[l];
        before[l] = cars[l]; /* stepped in place: the copy puts a car back if its step fails */
    }
    for (int step = 0; step < most; ++step) {
        int active[KERB_LANES], key[KERB_LANES];
        for (int l = 0; l < n; ++l) {
            active[l] = step < substeps[l];
            key[l] = -1;
            if (!active[l]) continue;
            const double h = dt / substeps[l];
            kerb_substep_begin(&cars[l], &inputs[l], surfaces ? &surfaces[l] : NULL, h, step == substeps[l] - 1, &st[l]);
            key[l] = kerb_wheels_lanes_key(&st[l]);
        }
        /* The lanes of the most common structure share one solve (if two
         * or more have it); the rest, and any lane it leaves, solve alone. */
        int shared = 0;
        const int common = common_key(key, active, n, &shared);
        unsigned solved = 0;
        int lane_of[KERB_LANES];
        if (common >= 0 && shared >= 2) {
            kerb_substep *lanes[KERB_LANES];
            int count = 0;
            for (int l = 0; l < n; ++l)
                if (active[l] && key[l] == common) {
                    lane_of[count] = l;
                    lanes[count++] = &st[l];
                }
            for (int j = count; j < KERB_LANES; ++j) lanes[j] = lanes[0];
            const unsigned done = kerb_wheels_solve_lanes(lanes, count);
            for (int j = 0; j < count; ++j)
                if (done >> j & 1) solved |= 1u << lane_of[j];
        }
        for (int l = 0; l < n; ++l) {
            if (!active[l]) continue;
            if (!(solved >> l & 1)) kerb_wheels_solve(st[l].wi, &st[l].par, st[l].wo, st[l].transfer);
            kerb_car_forces f;
            kerb_substep_end(&cars[l], &st[l], &f);
            const kerb_body_def *b = &cars[l].model->def.body;
            kerb_body_integrate(&cars[l].body, b->mass, b->yaw_inertia, f.total_force, f.total_torque, st[l].h);
        }
    }
    for (int l = 0; l < n; ++l) {
        if (results[l] != KERB_OK) continue;
        if (kerb_car_step_outcome(&cars[l]) != KERB_OK) {
            cars[l] = before[l];
            results[l] = KERB_ERROR_INVALID_STATE;
        }
    }
}

kerb_result kerb_cars_step(kerb_car *cars, const kerb_car_input *inputs, const kerb_surface_contact *surfaces,
                           int count, double dt, kerb_result *results) {
    if (count < 0) return KERB_ERROR_INVALID_INPUT;
    if (count > 0 && (!cars || !inputs)) return KERB_ERROR_NULL_ARGUMENT;
    kerb_result first = KERB_OK;
    for (int base = 0; base < count; base += KERB_LANES) {
        const int n = count - base < KERB_LANES ? count - base : KERB_LANES;
        kerb_result chunk[KERB_LANES];
        step_chunk(cars + base, inputs + base, surfaces ? surfaces + base : NULL, n, dt, chunk);
        for (int l = 0; l < n; ++l) {
            if (results) results[base + l] = chunk[l];
            if (first == KERB_OK) first = chunk[l];
        }
    }
    return first;
}
