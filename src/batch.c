/* The batch step: many cars at once, KERB_LANES at a time. Each car runs
 * the same three phases as kerb_car_step_on() (kerb_substep_begin, the wheel
 * solve, kerb_substep_end); the wheel solve, the step's costliest part, is
 * shared by the cars of a chunk that have the same structure, one car per
 * SIMD lane (driveline_lanes.c). The rest solve alone. Either way every
 * car's result is the one kerb_car_step_on() gives it, bit for bit. */
#include <string.h>

#include "kerb_internal.h"
#include "kerb_lanes.h"

/* The model most of the active lanes share, and how many share it. */
static const kerb_car_model *common_model(const kerb_car *cars, const int active[KERB_LANES], int n, int *how_many) {
    const kerb_car_model *best = NULL;
    int best_count = 0;
    for (int l = 0; l < n; ++l) {
        if (!active[l]) continue;
        int same = 0;
        for (int j = 0; j < n; ++j) same += active[j] && cars[j].model == cars[l].model;
        if (same > best_count) {
            best = cars[l].model;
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
        int active[KERB_LANES], in_lanes[KERB_LANES], key[KERB_LANES];
        for (int l = 0; l < n; ++l) {
            active[l] = step < substeps[l];
            in_lanes[l] = 0;
        }
        /* The cars of the most common model (if two or more) run the
         * sub-step's set-up and end in lanes; the rest alone. Cars of one
         * model split dt alike, so they share h too. */
        int sharing = 0, count = 0;
        const kerb_car_model *model = common_model(cars, active, n, &sharing);
#if KERB_LANES > 1
        kerb_car *lane_car[KERB_LANES];
        const kerb_car_input *lane_in[KERB_LANES];
        const kerb_surface_contact *lane_surf[KERB_LANES];
        kerb_substep *lane_st[KERB_LANES];
        if (sharing >= 2) {
            int first = -1;
            for (int l = 0; l < n; ++l)
                if (active[l] && cars[l].model == model) {
                    if (first < 0) first = l;
                    in_lanes[l] = 1;
                    lane_car[count] = &cars[l];
                    lane_in[count] = &inputs[l];
                    lane_surf[count] = surfaces ? &surfaces[l] : NULL;
                    lane_st[count++] = &st[l];
                }
            for (int j = count; j < KERB_LANES; ++j) {
                lane_car[j] = lane_car[0];
                lane_in[j] = lane_in[0];
                lane_surf[j] = lane_surf[0];
                lane_st[j] = lane_st[0];
            }
            kerb_substep_begin_lanes(lane_car, lane_in, lane_surf, count, dt / substeps[first],
                                     step == substeps[first] - 1, lane_st);
        }
#else
        (void)model;
        (void)sharing;
#endif
        for (int l = 0; l < n; ++l) {
            key[l] = -1;
            if (!active[l]) continue;
            if (!in_lanes[l])
                kerb_substep_begin(&cars[l], &inputs[l], surfaces ? &surfaces[l] : NULL, dt / substeps[l],
                                   step == substeps[l] - 1, &st[l]);
            key[l] = kerb_wheels_lanes_key(&st[l]);
        }
        /* Lanes of one structure share a solve, for every structure two or
         * more lanes have; the rest, and any lane a shared solve leaves,
         * solve alone. */
        unsigned solved = 0, grouped = 0;
        for (int first = 0; first < n; ++first) {
            if (!active[first] || key[first] < 0 || (grouped >> first & 1)) continue;
            kerb_substep *lanes[KERB_LANES];
            int lane_of[KERB_LANES], solving = 0;
            for (int l = first; l < n; ++l)
                if (active[l] && key[l] == key[first]) {
                    grouped |= 1u << l;
                    lane_of[solving] = l;
                    lanes[solving++] = &st[l];
                }
            if (solving < 2) continue;
            for (int j = solving; j < KERB_LANES; ++j) lanes[j] = lanes[0];
            const unsigned done = kerb_wheels_solve_lanes(lanes, solving);
            for (int j = 0; j < solving; ++j)
                if (done >> j & 1) solved |= 1u << lane_of[j];
        }
        for (int l = 0; l < n; ++l) {
            if (!active[l]) continue;
            if (!(solved >> l & 1)) kerb_wheels_solve(st[l].wi, &st[l].par, st[l].wo, st[l].transfer);
            if (in_lanes[l]) continue;
            kerb_car_forces f;
            kerb_substep_end(&cars[l], &st[l], &f);
            const kerb_body_def *b = &cars[l].model->def.body;
            kerb_body_integrate(&cars[l].body, b->mass, b->yaw_inertia, f.total_force, f.total_torque, st[l].h);
        }
#if KERB_LANES > 1
        if (count > 0) kerb_substep_end_lanes(lane_car, count, lane_st, 1, NULL);
#endif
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
