/* Lanes: several cars' doubles side by side in one SIMD vector, for the
 * batch step (batch.c, driveline_lanes.c). Private, not installed.
 *
 * The vector types are GCC and clang vector extensions; other compilers get
 * KERB_LANES 1 and the batch step solves every car on its own. Every lane
 * computes exactly what the scalar code computes, operation for operation
 * (IEEE 754 add, multiply, divide and square root are exact-rounded in
 * either form, and kerb is built without contraction), so a car stepped in
 * a lane is bit-identical to the same car stepped alone. A branch of the
 * scalar code becomes both sides computed and the lane's side selected. */
#ifndef KERB_LANES_H
#define KERB_LANES_H

#include <stdint.h>

#include "kerb_internal.h"

#if defined(__GNUC__)

#define KERB_LANES 8

typedef double kerb_vd __attribute__((vector_size(8 * KERB_LANES)));
typedef int64_t kerb_vm __attribute__((vector_size(8 * KERB_LANES))); /* masks: -1 true, 0 false */

/* Helpers take and return vectors by value, so they must inline into the
 * function compiled for the wider instruction set; that no call passes a
 * vector across a function boundary is also why -Wpsabi's notes about the
 * ABI of such calls do not apply. */
#pragma GCC diagnostic ignored "-Wpsabi"
#define KERB_LANES_INLINE static inline __attribute__((always_inline))

/* On x86-64 ELF with GCC the lane functions are compiled three times, for
 * AVX-512, AVX2 and the baseline, and the loader picks the best the CPU
 * runs (the results are the same bits on all three). */
#if defined(__x86_64__) && defined(__ELF__) && !defined(__clang__)
#define KERB_LANES_TARGETS __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define KERB_LANES_TARGETS
#endif

KERB_LANES_INLINE kerb_vd kerb_vsplat(double x) {
    kerb_vd v;
    for (int l = 0; l < KERB_LANES; ++l) v[l] = x;
    return v;
}
/* m ? a : b, lane by lane. */
KERB_LANES_INLINE kerb_vd kerb_vsel(kerb_vm m, kerb_vd a, kerb_vd b) {
    return (kerb_vd)(((kerb_vm)a & m) | ((kerb_vm)b & ~m));
}
/* As kerb_min / kerb_max: a < b ? a : b and a > b ? a : b. */
KERB_LANES_INLINE kerb_vd kerb_vmin(kerb_vd a, kerb_vd b) { return kerb_vsel(a < b, a, b); }
KERB_LANES_INLINE kerb_vd kerb_vmax(kerb_vd a, kerb_vd b) { return kerb_vsel(a > b, a, b); }
KERB_LANES_INLINE kerb_vd kerb_vabs(kerb_vd a) {
    kerb_vm magnitude;
    for (int l = 0; l < KERB_LANES; ++l) magnitude[l] = INT64_MAX;
    return (kerb_vd)((kerb_vm)a & magnitude);
}
KERB_LANES_INLINE kerb_vd kerb_vsqrt(kerb_vd a) {
    kerb_vd r = a;
    for (int l = 0; l < KERB_LANES; ++l) r[l] = sqrt(r[l]);
    return r;
}
/* As kerb_sign: 1, -1 or 0. */
KERB_LANES_INLINE kerb_vd kerb_vsign(kerb_vd x) {
    const kerb_vd zero = kerb_vsplat(0.0);
    return kerb_vsel(x > zero, kerb_vsplat(1.0), kerb_vsel(x < zero, kerb_vsplat(-1.0), zero));
}
/* A bit per lane whose mask is set. */
KERB_LANES_INLINE unsigned kerb_vbits(kerb_vm m) {
    unsigned bits = 0;
    for (int l = 0; l < KERB_LANES; ++l)
        if (m[l]) bits |= 1u << l;
    return bits;
}

#else

#define KERB_LANES 1

#endif

/* The structure of a sub-step's wheel solve, as a small number: sub-steps
 * with the same key can share kerb_wheels_solve_lanes(). -1 if that
 * function cannot take the sub-step at all (a Pacejka tyre). */
int kerb_wheels_lanes_key(const kerb_substep *st);

/* kerb_wheels_solve() for st[0..count-1] (count <= KERB_LANES), which must
 * share one key; st[count..KERB_LANES-1] must point at valid sub-steps
 * (any of the first count again): they are computed and thrown away.
 * Returns a bit per sub-step solved into its wo and transfer; the others
 * (a brake stops a wheel within the step) are left untouched for
 * kerb_wheels_solve(). With KERB_LANES 1 it solves none. */
unsigned kerb_wheels_solve_lanes(kerb_substep *const st[KERB_LANES], int count);

#if KERB_LANES > 1
/* kerb_substep_begin() for car[0..count-1] (count <= KERB_LANES), which
 * must share one model, with one sub-step h; entries from count on must
 * point at valid cars, inputs and sub-steps, which are read and not
 * written. surf[l] may be NULL. */
void kerb_substep_begin_lanes(kerb_car *const car[KERB_LANES], const kerb_car_input *const raw[KERB_LANES],
                              const kerb_surface_contact *const surf[KERB_LANES], int count, double h,
                              int telemetry, kerb_substep *const st[KERB_LANES]);
/* kerb_substep_end() for the same cars once their wheels are solved; with
 * integrate, also kerb_body_integrate() with the forces. out may be NULL,
 * else out[l] receives car l's forces. */
void kerb_substep_end_lanes(kerb_car *const car[KERB_LANES], int count, kerb_substep *const st[KERB_LANES],
                            int integrate, kerb_car_forces *const out[KERB_LANES]);
#endif

#endif
