/* SPDX-License-Identifier: MIT */
/* The batch step's internal interface (batch.c and the lane functions,
 * which lanes_avx512.c and lanes_avx2.c build from car_lanes.c and
 * driveline_lanes.c at eight and four doubles a vector). Private. */
#ifndef KERB_BATCH_H
#define KERB_BATCH_H

#include "kerb_internal.h"

/* Lane functions exist for GCC 12 or later (the first to ask the CPU for
 * x86-64-v4) and Clang 14 or later, on x86-64. Elsewhere the batch step
 * takes each car alone. */
#if ((defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12) || (defined(__clang__) && __clang_major__ >= 14)) && \
    defined(__x86_64__)
#define KERB_HAVE_LANES 1
#else
#define KERB_HAVE_LANES 0
#endif

/* kerb_cars_step() and kerb_cars_compute_forces() with lanes of `width`
 * doubles (8 or 4, at most kerb_lanes_available()), or 0 for none;
 * *lane_substeps (may be NULL) counts the car sub-steps set up in lanes. */
kerb_result kerb_batch_step(kerb_car *const cars[], const kerb_car_input inputs[],
                            const kerb_surface_contact surfaces[], int count, double dt, kerb_result results[],
                            int width, long *lane_substeps);
kerb_result kerb_batch_forces(kerb_car *const cars[], const kerb_body_state bodies[], const kerb_car_input inputs[],
                              const kerb_surface_contact surfaces[], int count, double dt, kerb_car_forces out[],
                              kerb_result results[], int width, long *lane_substeps);

/* The widest lanes this build and CPU run: 8 with AVX-512 (x86-64-v4), 4
 * with AVX2 (x86-64-v3), 0 if none. */
int kerb_lanes_available(void);

/* The structure of a sub-step's wheel solve, as a small number: sub-steps
 * with the same key can share a lane solve. -1 if the lanes cannot take
 * the sub-step at all (a Pacejka tyre). */
int kerb_wheels_lanes_key(const kerb_substep *st);

#if KERB_HAVE_LANES
/* For width W (8 or 4), the functions named ...8 or ...4:
 *
 * kerb_wheels_solve_lanesW(): kerb_wheels_solve() for st[0..count-1]
 * (count <= W), which must share one key; st[count..W-1] must point at
 * valid sub-steps (any of the first count again): they are computed and
 * thrown away. Each sub-step's wo and transfer receive what
 * kerb_wheels_solve() gives it, held wheels included.
 *
 * The per-sub-step inputs come from `in` (lane l for st[l], every lane
 * valid) if it is not NULL, else from each st[l]->wi.
 *
 * kerb_substep_begin_lanesW(): kerb_substep_begin() for car[0..count-1],
 * which must share one model, with one sub-step h; entries from count to
 * W-1 must point at valid cars, inputs and sub-steps, which are read and
 * not written. surf[l] may be NULL. Unlike kerb_substep_begin(), it reads
 * st[l]->wi_model, which must be set (NULL for a new sub-step), and skips
 * the model's constants in wi where that model's are there already; and
 * it keeps the solve's per-sub-step inputs in `in`, lane l for car l (its
 * lanes from count on hold copies of lane 0's), with st[l]->lanes_in set.
 *
 * kerb_substep_end_lanesW(): kerb_substep_end() for the same cars once
 * their wheels are solved and their differentials settled; with integrate, also kerb_body_integrate() with
 * the forces. out may be NULL, else out[l] receives car l's forces.
 *
 * kerb_cars_copy_lanesW(): *dst[l] = *src[l] for l < count, in whole
 * vector registers. */
#define KERB_DECLARE_LANES(W)                                                                                          \
    void kerb_wheels_solve_lanes##W(kerb_substep *const st[], int count, const kerb_lanes_inputs *in);                 \
    void kerb_substep_begin_lanes##W(kerb_car *const car[], const kerb_car_input *const raw[],                         \
                                     const kerb_surface_contact *const surf[], int count, double h, int telemetry,     \
                                     kerb_substep *const st[], kerb_lanes_inputs *in);                                 \
    void kerb_substep_end_lanes##W(kerb_car *const car[], int count, kerb_substep *const st[], int integrate,          \
                                   kerb_car_forces *const out[]);                                                      \
    void kerb_cars_copy_lanes##W(kerb_car *const dst[], kerb_car *const src[], int count);
KERB_DECLARE_LANES(8)
KERB_DECLARE_LANES(4)
#undef KERB_DECLARE_LANES
#endif

#endif
