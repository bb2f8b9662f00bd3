/* SPDX-License-Identifier: MIT */
/* Lanes: several cars' doubles side by side in one SIMD vector, for the
 * lane functions (car_lanes.c, driveline_lanes.c). The including file sets
 * KERB_LANES to 8 (one AVX-512 register) or 4 (one AVX2 register). Private.
 *
 * The vector types are GCC vector extensions (Clang has them too). Every lane
 * computes exactly what the scalar code computes, operation for operation
 * (IEEE 754 add, multiply, divide and square root are exact-rounded in
 * either form, and kerb is built without contraction), so a car stepped in
 * a lane is bit-identical to the same car stepped alone. A branch of the
 * scalar code becomes both sides computed and the lane's side selected. */
#ifndef KERB_LANES_H
#define KERB_LANES_H

#include <stdint.h>

#include "kerb_internal.h"

#include "kerb_batch.h"

/* A vector must be exactly one register of the instruction set its code is
 * built for: wider, GCC breaks its comparisons into scalar code, slower
 * than stepping the cars alone. So the lane functions are built twice, for
 * x86-64-v4 and for x86-64-v3, and batch.c picks the one the CPU runs. */
#if !KERB_HAVE_LANES
#error "lane functions need GCC 12 or Clang 14 or later on x86-64"
#endif
#if KERB_LANES == 8
#define KERB_LANES_TARGETS __attribute__((target("arch=x86-64-v4")))
#define KERB_EACH_LANE(F) F(0), F(1), F(2), F(3), F(4), F(5), F(6), F(7)
#define KERB_LANES_NAME(name) name##8
#elif KERB_LANES == 4
#define KERB_LANES_TARGETS __attribute__((target("arch=x86-64-v3")))
#define KERB_EACH_LANE(F) F(0), F(1), F(2), F(3)
#define KERB_LANES_NAME(name) name##4
#else
#error "KERB_LANES must be 8 or 4"
#endif

typedef double kerb_vd __attribute__((vector_size(8 * KERB_LANES)));
typedef int64_t kerb_vm __attribute__((vector_size(8 * KERB_LANES))); /* masks: -1 true, 0 false */
/* The short names the lane functions use. */
typedef kerb_vd vd;
typedef kerb_vm vm;

/* Helpers take and return vectors by value, so they must inline into the
 * function compiled for the wider instruction set; that no call passes a
 * vector across a function boundary is also why -Wpsabi's notes about the
 * ABI of such calls do not apply. They are built for that instruction set
 * too, so that they may use its builtins. */
#pragma GCC diagnostic ignored "-Wpsabi"
#define KERB_LANES_INLINE static inline __attribute__((always_inline)) KERB_LANES_TARGETS

KERB_LANES_INLINE kerb_vd kerb_vsplat(double x) {
#define KERB_SPLAT_LANE(l) x
    return (kerb_vd){KERB_EACH_LANE(KERB_SPLAT_LANE)};
#undef KERB_SPLAT_LANE
}

/* One field of KERB_LANES structs, at a byte offset into each. Built from
 * registers: writing a vector's lanes one by one goes through memory, and
 * reading it back whole then waits for every store. */
KERB_LANES_INLINE kerb_vd kerb_vgather(const void *const base[KERB_LANES], size_t offset) {
#define KERB_GATHER_LANE(l) (*(const double *)(const void *)((const char *)base[l] + offset))
    return (kerb_vd){KERB_EACH_LANE(KERB_GATHER_LANE)};
#undef KERB_GATHER_LANE
}
/* m ? a : b, lane by lane. A mask lane is all ones or all zeros, so
 * AVX2's blend on its sign bit selects the same bits; GCC does not see
 * that and would spend three instructions (AVX-512 folds them into one). */
KERB_LANES_INLINE kerb_vd kerb_vsel(kerb_vm m, kerb_vd a, kerb_vd b) {
#if KERB_LANES == 4
    /* The compiler's builtin, not <immintrin.h>'s wrapper: built with a
     * wider -march (AVX-512), that wrapper cannot inline into these
     * x86-64-v3 functions. */
    return __builtin_ia32_blendvpd256(b, a, (kerb_vd)m);
#else
    return (kerb_vd)(((kerb_vm)a & m) | ((kerb_vm)b & ~m));
#endif
}
/* As kerb_min / kerb_max: a < b ? a : b and a > b ? a : b. */
KERB_LANES_INLINE kerb_vd kerb_vmin(kerb_vd a, kerb_vd b) { return kerb_vsel(a < b, a, b); }
KERB_LANES_INLINE kerb_vd kerb_vmax(kerb_vd a, kerb_vd b) { return kerb_vsel(a > b, a, b); }
KERB_LANES_INLINE kerb_vd kerb_vabs(kerb_vd a) {
#define KERB_MAGNITUDE_LANE(l) INT64_MAX
    const kerb_vm magnitude = {KERB_EACH_LANE(KERB_MAGNITUDE_LANE)};
#undef KERB_MAGNITUDE_LANE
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
/* A bit per lane whose mask is set (AVX2: the sign bits, in one
 * instruction). */
KERB_LANES_INLINE unsigned kerb_vbits(kerb_vm m) {
#if KERB_LANES == 4
    return (unsigned)__builtin_ia32_movmskpd256((kerb_vd)m);
#else
    unsigned bits = 0;
    for (int l = 0; l < KERB_LANES; ++l)
        if (m[l]) bits |= 1u << l;
    return bits;
#endif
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
#define KERB_ATAN_HI_LANE(l) kerb_atan_hi[k[l]]
#define KERB_ATAN_LO_LANE(l) kerb_atan_lo[k[l]]
    const kerb_vd hi = {KERB_EACH_LANE(KERB_ATAN_HI_LANE)}, lo = {KERB_EACH_LANE(KERB_ATAN_LO_LANE)};
#undef KERB_ATAN_HI_LANE
#undef KERB_ATAN_LO_LANE
    kerb_vd r = hi + (series + lo);
    r = kerb_vsel(inverted, KERB_PIO2_HI - (r - KERB_PIO2_LO), r);
#define KERB_SIGN_LANE(l) INT64_MIN
    const kerb_vm sign = {KERB_EACH_LANE(KERB_SIGN_LANE)};
#undef KERB_SIGN_LANE
    r = (kerb_vd)(((kerb_vm)kerb_vabs(r)) | ((kerb_vm)x & sign)); /* copysign(r, x) */
    return kerb_vsel(finite, r, x);
}

#endif
