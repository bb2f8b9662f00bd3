/* SPDX-License-Identifier: MIT */
/* kerb's own sine, cosine, tangent and arctangent (src/kerb_math.h) against
 * libm: the largest error in ulps over the ranges the step uses and beyond,
 * the identities the step relies on, and the edge cases. */
#include "kerb_test.h"

#include "../src/kerb_math.h"

/* |got - want| in units of the last place of want. */
static double ulps(double want, double got) {
    if (want == got) return 0.0;
    const double a = fabs(want);
    const double unit = a > 0.0 ? nextafter(a, INFINITY) - a : nextafter(0.0, 1.0);
    return fabs(got - want) / unit;
}

/* A fixed 64-bit generator, for reproducible samples. */
static double uniform(uint64_t *s, double lo, double hi) {
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

static void sine_and_cosine_within_two_ulps(void **state) {
    (void)state;
    uint64_t seed = 1;
    const double spans[4] = {0.8, 3.2, 100.0, 1e5};
    double worst = 0.0;
    for (int s = 0; s < 4; ++s)
        for (int i = 0; i < 200000; ++i) {
            const double x = uniform(&seed, -spans[s], spans[s]);
            double sn, cs;
            kerb_sincos(x, &sn, &cs);
            worst = fmax(worst, fmax(ulps(sin(x), sn), ulps(cos(x), cs)));
            /* Pythagoras to rounding. */
            assert_near(sn * sn + cs * cs, 1.0, 4e-16);
        }
    print_message("sin/cos: worst %.2f ulp\n", worst);
    assert_true(worst <= 2.0);
}

static void arctangent_within_two_ulps(void **state) {
    (void)state;
    uint64_t seed = 2;
    const double spans[4] = {0.1, 1.0, 20.0, 1e12};
    double worst = 0.0, worst2 = 0.0;
    for (int s = 0; s < 4; ++s)
        for (int i = 0; i < 200000; ++i) {
            const double x = uniform(&seed, -spans[s], spans[s]);
            const double y = uniform(&seed, -spans[s], spans[s]);
            worst = fmax(worst, ulps(atan(x), kerb_atan(x)));
            worst2 = fmax(worst2, ulps(atan2(y, x), kerb_atan2(y, x)));
        }
    print_message("atan: worst %.2f ulp, atan2: worst %.2f ulp\n", worst, worst2);
    assert_true(worst <= 2.0);
    assert_true(worst2 <= 2.0);
}

static void tangent_within_three_ulps(void **state) {
    (void)state;
    uint64_t seed = 3;
    double worst = 0.0;
    for (int i = 0; i < 400000; ++i) {
        const double x = uniform(&seed, -1.5, 1.5);
        worst = fmax(worst, ulps(tan(x), kerb_tan(x)));
        /* atan undoes tan over the steering range. */
        assert_near(kerb_atan(kerb_tan(x)), x, 4e-16 * fmax(1.0, fabs(x)));
    }
    print_message("tan: worst %.2f ulp\n", worst);
    assert_true(worst <= 3.0);
}

static void quadrant_boundaries_and_odd_symmetry(void **state) {
    (void)state;
    for (int k = -8; k <= 8; ++k) {
        const double x = k * (KT_PI / 4.0);
        double s, c, s2, c2;
        kerb_sincos(x, &s, &c);
        kerb_sincos(-x, &s2, &c2);
        assert_true(s == -s2 && c == c2); /* exactly odd and even */
        assert_near(s, sin(x), 1e-15);
        assert_near(c, cos(x), 1e-15);
        /* Just either side of each boundary. */
        const double xs[2] = {nextafter(x, -INFINITY), nextafter(x, INFINITY)};
        for (int j = 0; j < 2; ++j) {
            kerb_sincos(xs[j], &s, &c);
            assert_near(s, sin(xs[j]), 1e-15);
            assert_near(c, cos(xs[j]), 1e-15);
        }
    }
    for (double x = 0.0; x < 50.0; x += 0.37) assert_true(kerb_atan(-x) == -kerb_atan(x));
    /* Signed zeros, as libm keeps them. */
    double s0, c0;
    kerb_sincos(-0.0, &s0, &c0);
    assert_true(s0 == 0.0 && signbit(s0) && c0 == 1.0);
    assert_true(kerb_atan(-0.0) == 0.0 && signbit(kerb_atan(-0.0)));
    assert_true(signbit(kerb_atan2(-0.0, 1.0)) && !signbit(kerb_atan2(0.0, 1.0)));
    assert_true(signbit(kerb_tan(-0.0)));
}

static void edge_cases_match_libm(void **state) {
    (void)state;
    double s, c;
    kerb_sincos(0.0, &s, &c);
    assert_true(s == 0.0 && c == 1.0);
    kerb_sincos(1e300, &s, &c); /* beyond the reduction: libm's answer */
    assert_true(s == sin(1e300) && c == cos(1e300));
    kerb_sincos(NAN, &s, &c);
    assert_true(isnan(s) && isnan(c));
    assert_true(kerb_atan(INFINITY) == KERB_PIO2_HI && kerb_atan(-INFINITY) == -KERB_PIO2_HI);
    assert_true(isnan(kerb_atan(NAN)));
    assert_true(kerb_atan(1.0) == atan(1.0));
    assert_true(kerb_atan2(0.0, -1.0) == atan2(0.0, -1.0));
    assert_true(kerb_atan2(-0.0, -1.0) == atan2(-0.0, -1.0));
    assert_true(kerb_atan2(1.0, 0.0) == atan2(1.0, 0.0));
    assert_true(kerb_atan2(-1.0, 0.0) == atan2(-1.0, 0.0));
    assert_true(kerb_atan2(0.0, 0.0) == atan2(0.0, 0.0));
    assert_true(isnan(kerb_atan2(NAN, 1.0)));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sine_and_cosine_within_two_ulps), cmocka_unit_test(arctangent_within_two_ulps),
        cmocka_unit_test(tangent_within_three_ulps),       cmocka_unit_test(quadrant_boundaries_and_odd_symmetry),
        cmocka_unit_test(edge_cases_match_libm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
