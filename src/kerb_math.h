/* SPDX-License-Identifier: MIT */
/* kerb's own sine, cosine, tangent and arctangent, for the step.
 *
 * Why not libm: the step calls these a dozen times per sub-step, and glibc's
 * versions save and restore the rounding mode on every call, which is slow.
 * These are plain double arithmetic with no
 * branches on the rounding mode and no tables beyond eighteen constants, so they
 * inline, cost a few tens of cycles, and give the same bits with every C99
 * compiler and C library that follows IEEE 754 double arithmetic (kerb is
 * built with -ffp-contract=off): a replay is then bit-identical across
 * platforms, which libm does not promise.
 *
 * Accuracy: within 2 ulp of libm for |x| <= 1e5 (the tangent within 3 ulp
 * for |x| < pi/2, 4 beyond); test_math checks it. Sine, tangent and
 * arctangent are exactly odd, signed zeros included, and cosine is exactly
 * even. Arguments beyond 1e5 rad, which a
 * step never makes (headings are kept in (-pi, pi]), fall back to libm.
 *
 * Method: sine and cosine reduce x by multiples of pi/2 (pi/2 split into
 * three parts so the reduction is exact for |x| < 1e5) and evaluate fitted
 * polynomials on |r| <= pi/4. The arctangent folds |x| > 1 onto 1/|x|,
 * takes the nearest c = k/8 and sums the series of atan((x - c)/(1 + x c)),
 * whose argument is at most 1/16, onto atan(c) (held as two doubles). */
#ifndef KERB_MATH_H
#define KERB_MATH_H

#include <math.h>

/* pi/2 in three parts of at most 33, 33 and 53 significant bits: k * part
 * is exact for k < 2^20. */
#define KERB_PIO2_1 1.5707963267341256
#define KERB_PIO2_2 6.077100506303966e-11
#define KERB_PIO2_3 2.0222662487959506e-21
/* pi/2 as a double and what it leaves out. */
#define KERB_PIO2_HI 1.5707963267948966
#define KERB_PIO2_LO 6.123233995736766e-17
#define KERB_TWO_OVER_PI 0.6366197723675814
#define KERB_MATH_REDUCE_LIMIT 1e5

/* sin and cos of r, |r| <= pi/4: sin r = r + r^3 P(r^2) and
 * cos r = 1 - r^2/2 + r^4 Q(r^2), with P and Q of degree 5 fitted to the
 * exact functions over the interval (Chebyshev least squares, 40 digits):
 * their error, below 2e-17 relative, is under a fifth of an ulp. */
#define KERB_SIN_P5 1.5918129294866608e-10
#define KERB_SIN_P4 (-2.5051131845003624e-08)
#define KERB_SIN_P3 2.755731610255244e-06
#define KERB_SIN_P2 (-0.00019841269836758574)
#define KERB_SIN_P1 0.008333333333330948
#define KERB_SIN_P0 (-0.16666666666666666)
#define KERB_COS_Q5 (-1.1382632425521717e-11)
#define KERB_COS_Q4 2.08761462684032e-09
#define KERB_COS_Q3 (-2.7557317271729793e-07)
#define KERB_COS_Q2 2.480158729876569e-05
#define KERB_COS_Q1 (-0.0013888888888887398)
#define KERB_COS_Q0 0.041666666666666664

/* The kernels' Horner steps, for doubles here and for the batch step's
 * lanes (car_lanes.c): the same operations in the same order. */
#define KERB_SIN_KERNEL(r, z, p)                                                                                       \
    ((p) = (p) * (z) + KERB_SIN_P4, (p) = (p) * (z) + KERB_SIN_P3, (p) = (p) * (z) + KERB_SIN_P2,                      \
     (p) = (p) * (z) + KERB_SIN_P1, (p) = (p) * (z) + KERB_SIN_P0, (r) + (r) * (z) * (p))
/* 1 - z/2 + z^2 p, with the large terms added last. */
#define KERB_COS_KERNEL(z, p)                                                                                          \
    ((p) = (p) * (z) + KERB_COS_Q4, (p) = (p) * (z) + KERB_COS_Q3, (p) = (p) * (z) + KERB_COS_Q2,                      \
     (p) = (p) * (z) + KERB_COS_Q1, (p) = (p) * (z) + KERB_COS_Q0, 1.0 - (0.5 * (z) - (z) * (z) * (p)))

static inline double kerb_sin_kernel(double r) {
    const double z = r * r;
    double p = KERB_SIN_P5;
    return KERB_SIN_KERNEL(r, z, p);
}

static inline double kerb_cos_kernel(double r) {
    const double z = r * r;
    double p = KERB_COS_Q5;
    return KERB_COS_KERNEL(z, p);
}

/* *s = sin x, *c = cos x. */
static inline void kerb_sincos(double x, double *s, double *c) {
    if (!(fabs(x) <= KERB_MATH_REDUCE_LIMIT)) { /* also NaN and infinity */
        *s = sin(x);
        *c = cos(x);
        return;
    }
    /* Reduce |x| and restore the sign after: sine is then exactly odd and
     * cosine exactly even, so mirrored manoeuvres stay mirrored. */
    const double ax = fabs(x);
    double r = ax;
    int quadrant = 0;
    if (ax > 0.7853981633974483) {
        const double k = floor(ax * KERB_TWO_OVER_PI + 0.5);
        r = ((ax - k * KERB_PIO2_1) - k * KERB_PIO2_2) - k * KERB_PIO2_3;
        quadrant = (int)k & 3;
    }
    const double sr = kerb_sin_kernel(r), cr = kerb_cos_kernel(r);
    double sv, cv;
    switch (quadrant) {
    case 0:
        sv = sr;
        cv = cr;
        break;
    case 1:
        sv = cr;
        cv = -sr;
        break;
    case 2:
        sv = -sr;
        cv = -cr;
        break;
    default:
        sv = -cr;
        cv = sr;
        break;
    }
    *s = signbit(x) ? -sv : sv;
    *c = cv;
}

static inline double kerb_tan(double x) {
    double s, c;
    kerb_sincos(x, &s, &c);
    return s / c;
}

/* atan(k/8) in two parts, k = 0..8. */
static const double kerb_atan_hi[9] = {0.0,
                                       0.12435499454676144,
                                       0.24497866312686414,
                                       0.35877067027057225,
                                       0.4636476090008061,
                                       0.5585993153435624,
                                       0.6435011087932844,
                                       0.7188299996216245,
                                       0.7853981633974483};
static const double kerb_atan_lo[9] = {0.0,
                                       -3.1253241424539383e-18,
                                       1.0698755618734451e-17,
                                       -2.4623815582638635e-17,
                                       2.2698777452961687e-17,
                                       -5.4556305485916264e-18,
                                       1.5834785051444286e-17,
                                       -2.1478388444456983e-17,
                                       3.061616997868383e-17};

/* atan t for |t| <= 1/16 by its series, z = t^2, p a scratch variable
 * holding 1/15 on entry: for doubles here and for the batch step's lanes. */
#define KERB_ATAN_SERIES(t, z, p)                                                                                      \
    ((p) = -(p) * (z) + 1.0 / 13.0, (p) = -(p) * (z) + 1.0 / 11.0, (p) = -(p) * (z) + 1.0 / 9.0,                       \
     (p) = -(p) * (z) + 1.0 / 7.0, (p) = -(p) * (z) + 1.0 / 5.0, (p) = -(p) * (z) + 1.0 / 3.0, (t) - (t) * (z) * (p))

static inline double kerb_atan(double x) {
    if (x != x) return x;
    const double ax = fabs(x);
    const int inverted = ax > 1.0;
    const double a = inverted ? 1.0 / ax : ax; /* 1/inf = 0: atan(inf) = pi/2 */
    const int k = (int)(a * 8.0 + 0.5);
    const double ck = 0.125 * k;
    const double t = (a - ck) / (1.0 + a * ck);
    const double z = t * t;
    double p = 1.0 / 15.0;
    const double series = KERB_ATAN_SERIES(t, z, p); /* atan t */
    double r = kerb_atan_hi[k] + (series + kerb_atan_lo[k]);
    if (inverted) r = KERB_PIO2_HI - (r - KERB_PIO2_LO);
    return copysign(r, x);
}

/* atan2(y, x) in [-pi, pi]. */
static inline double kerb_atan2(double y, double x) {
    /* Infinities, NaN and the origin's signed zeros: as libm has them. */
    if (!isfinite(x) || !isfinite(y) || (x == 0.0 && y == 0.0)) return atan2(y, x);
    if (fabs(y) > fabs(x)) {
        /* Nearer the y axis: +-pi/2 - atan(x/y), whose argument is <= 1. */
        const double q = kerb_atan(x / y);
        return y > 0.0 ? KERB_PIO2_HI - (q - KERB_PIO2_LO) : -KERB_PIO2_HI - (q + KERB_PIO2_LO);
    }
    const double r = kerb_atan(y / x);
    if (x > 0.0) return r;
    /* Left half-plane: atan(y/x) +- pi, the sign of y (and of a zero y) deciding. */
    return signbit(y) ? (r - 2.0 * KERB_PIO2_LO) - 2.0 * KERB_PIO2_HI : (r + 2.0 * KERB_PIO2_LO) + 2.0 * KERB_PIO2_HI;
}

#endif
