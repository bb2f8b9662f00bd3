/* Lanes: several cars' doubles side by side in one SIMD vector, for the
 * batch step (batch.c, driveline_lanes.c). Private, not installed.
 *
 * The vector types are GCC vector extensions. Every lane
 * computes exactly what the scalar code computes, operation for operation
 * (IEEE 754 add, multiply, divide and square root are exact-rounded in
 * either form, and kerb is built without contraction), so a car stepped in
 * a lane is bit-identical to the same car stepped alone. A branch of the
 * scalar code becomes both sides computed and the lane's side selected. */
#ifndef KERB_LANES_H
#define KERB_LANES_H

#include <stdint.h>

#include "kerb_internal.h"

/* Eight doubles are one AVX-512 register: on x86-64 with GCC the lane
 * functions are built for x86-64-v4 (AVX-512) and used only where the CPU
 * has it (kerb_lanes_available()). At any other width GCC breaks the
 * vectors' comparisons into scalar code, slower than stepping cars alone,
 * so other CPUs and compilers step the cars one by one. (GCC 12 is the
 * first to ask the CPU for x86-64-v4.) */
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12 && defined(__x86_64__)

#define KERB_LANES 8 /* the helpers below spell out eight lanes */

typedef double kerb_vd __attribute__((vector_size(8 * KERB_LANES)));
typedef int64_t kerb_vm __attribute__((vector_size(8 * KERB_LANES))); /* masks: -1 true, 0 false */

/* Helpers take and return vectors by value, so they must inline into the
 * function compiled for the wider instruction set; that no call passes a
 * vector across a function boundary is also why -Wpsabi's notes about the
 * ABI of such calls do not apply. */
#pragma GCC diagnostic ignored "-Wpsabi"
#define KERB_LANES_INLINE static inline __attribute__((always_inline))
#define KERB_LANES_TARGETS __attribute__((target("arch=x86-64-v4")))

KERB_LANES_INLINE kerb_vd kerb_vsplat(double x) { return (kerb_vd){x, x, x, x, x, x, x, x}; }

/* One field of eight structs, at a byte offset into each. */
KERB_LANES_INLINE kerb_vd kerb_vgather(const void *const base[KERB_LANES], size_t offset) {
#define KERB_GATHER_LANE(l) (*(const double *)(const void *)((const char *)base[l] + offset))
    return (kerb_vd){KERB_GATHER_LANE(0), KERB_GATHER_LANE(1), KERB_GATHER_LANE(2), KERB_GATHER_LANE(3),
                     KERB_GATHER_LANE(4), KERB_GATHER_LANE(5), KERB_GATHER_LANE(6), KERB_GATHER_LANE(7)};
#undef KERB_GATHER_LANE
}
/* m ? a : b, lane by lane. */
KERB_LANES_INLINE kerb_vd kerb_vsel(kerb_vm m, kerb_vd a, kerb_vd b) {
    return (kerb_vd)(((kerb_vm)a & m) | ((kerb_vm)b & ~m));
}
/* As kerb_min / kerb_max: a < b ? a : b and a > b ? a : b. */
KERB_LANES_INLINE kerb_vd kerb_vmin(kerb_vd a, kerb_vd b) { return kerb_vsel(a < b, a, b); }
KERB_LANES_INLINE kerb_vd kerb_vmax(kerb_vd a, kerb_vd b) { return kerb_vsel(a > b, a, b); }
KERB_LANES_INLINE kerb_vd kerb_vabs(kerb_vd a) {
    const kerb_vm magnitude = {INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX};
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

/* kerb_sincos() in lanes. Lanes beyond its reduction's range (or not
 * finite) take the scalar function, which hands them to libm. */
KERB_LANES_INLINE void kerb_vsincos(kerb_vd x, kerb_vd *s_out, kerb_vd *c_out) {
    const kerb_vd ax = kerb_vabs(x);
    const kerb_vm big = ax > 0.7853981633974483;
    /* floor of a non-negative value is its truncation. */
    const kerb_vm inside = ax <= KERB_MATH_REDUCE_LIMIT;
    const kerb_vd kf = __builtin_convertvector(
        __builtin_convertvector(kerb_vsel(inside, ax * KERB_TWO_OVER_PI + 0.5, kerb_vsplat(0.0)), kerb_vm), kerb_vd);
    const kerb_vd reduced = ((ax - kf * KERB_PIO2_1) - kf * KERB_PIO2_2) - kf * KERB_PIO2_3;
    const kerb_vd r = kerb_vsel(big, reduced, ax);
    const kerb_vm q = __builtin_convertvector(kerb_vsel(big, kf, kerb_vsplat(0.0)), kerb_vm) & 3;
    const kerb_vd z = r * r;
    kerb_vd p = kerb_vsplat(KERB_SIN_P5), pc = kerb_vsplat(KERB_COS_Q5);
    const kerb_vd sr = KERB_SIN_KERNEL(r, z, p);
    const kerb_vd cr = KERB_COS_KERNEL(z, pc);
    const kerb_vm odd = (q & 1) != 0;
    kerb_vd sv = kerb_vsel(odd, cr, sr), cv = kerb_vsel(odd, sr, cr);
    sv = kerb_vsel((q & 2) != 0, -sv, sv);
    cv = kerb_vsel(((q + 1) & 2) != 0, -cv, cv);
    const kerb_vm negative = (kerb_vm)x < 0; /* the sign bit */
    kerb_vd s = kerb_vsel(negative, -sv, sv), c = cv;
    const kerb_vm outside = ~inside;
    if (kerb_vbits(outside))
        for (int l = 0; l < KERB_LANES; ++l)
            if (outside[l]) {
                double sl, cl;
                kerb_sincos(x[l], &sl, &cl);
                s[l] = sl;
                c[l] = cl;
            }
    *s_out = s;
    *c_out = c;
}

/* kerb_atan() in lanes (NaN lanes give NaN, as it does). */
KERB_LANES_INLINE kerb_vd kerb_vatan(kerb_vd x) {
    const kerb_vd ax = kerb_vabs(x), one = kerb_vsplat(1.0);
    const kerb_vm inverted = ax > one;
    const kerb_vd a = kerb_vbits(inverted) ? kerb_vsel(inverted, one / ax, ax) : ax;
    const kerb_vm finite = a == a;
    const kerb_vm k = __builtin_convertvector(kerb_vsel(finite, a * 8.0 + 0.5, kerb_vsplat(0.0)), kerb_vm);
    const kerb_vd ck = 0.125 * __builtin_convertvector(k, kerb_vd);
    const kerb_vd t = (a - ck) / (1.0 + a * ck);
    const kerb_vd z = t * t;
    kerb_vd p = kerb_vsplat(1.0 / 15.0);
    const kerb_vd series = KERB_ATAN_SERIES(t, z, p);
    const kerb_vd hi = {kerb_atan_hi[k[0]], kerb_atan_hi[k[1]], kerb_atan_hi[k[2]], kerb_atan_hi[k[3]],
                        kerb_atan_hi[k[4]], kerb_atan_hi[k[5]], kerb_atan_hi[k[6]], kerb_atan_hi[k[7]]};
    const kerb_vd lo = {kerb_atan_lo[k[0]], kerb_atan_lo[k[1]], kerb_atan_lo[k[2]], kerb_atan_lo[k[3]],
                        kerb_atan_lo[k[4]], kerb_atan_lo[k[5]], kerb_atan_lo[k[6]], kerb_atan_lo[k[7]]};
    kerb_vd r = hi + (series + lo);
    r = kerb_vsel(inverted, KERB_PIO2_HI - (r - KERB_PIO2_LO), r);
    const kerb_vm sign = {INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN};
    r = (kerb_vd)(((kerb_vm)kerb_vabs(r)) | ((kerb_vm)x & sign)); /* copysign(r, x) */
    return kerb_vsel(finite, r, x);
}


#else

#define KERB_LANES 1

#endif

/* kerb_cars_step() and kerb_cars_compute_forces() with the lanes on or off
 * (on only where kerb_lanes_available()); *lane_substeps (may be NULL)
 * counts the car sub-steps whose set-up ran in lanes. */
kerb_result kerb_batch_step(kerb_car *const cars[], const kerb_car_input inputs[], const kerb_surface_contact surfaces[],
                            int count, double dt, kerb_result results[], int use_lanes, long *lane_substeps);
kerb_result kerb_batch_forces(kerb_car *const cars[], const kerb_body_state bodies[], const kerb_car_input inputs[],
                              const kerb_surface_contact surfaces[], int count, double dt, kerb_car_forces out[],
                              kerb_result results[], int use_lanes, long *lane_substeps);

/* 1 if the lane functions can run here (built with them, on a CPU with
 * AVX-512), else 0: then the batch step takes each car alone. */
int kerb_lanes_available(void);

/* The structure of a sub-step's wheel solve, as a small number: sub-steps
 * with the same key can share kerb_wheels_solve_lanes(). -1 if that
 * function cannot take the sub-step at all (a Pacejka tyre). */
int kerb_wheels_lanes_key(const kerb_substep *st);

/* kerb_wheels_solve() for st[0..count-1] (count <= KERB_LANES), which must
 * share one key; st[count..KERB_LANES-1] must point at valid sub-steps
 * (any of the first count again): they are computed and thrown away.
 * Returns a bit per sub-step solved into its wo and transfer; the others
 * (a brake stops a wheel within the step) are left untouched for
 * kerb_wheels_solve(). Only where kerb_lanes_available(). */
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
