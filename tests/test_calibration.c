/* SPDX-License-Identifier: MIT */
/* Every bundled car against the published figures in its own file: each
 * figure the file's [published] section gives must come out of the spec
 * sheet within 5 %. Run once per car file (the path is the argument). */
#include "kerb_test.h"
#include "kerb/kerb_io.h"
#include "kerb/kerb_report.h"

#define MPH 0.44704

static const char *car_path;

static void check(const char *what, double model, double published) {
    if (published < 0.0) return; /* not given in the file */
    print_message("  %-22s model %9.3f  published %9.3f  (%+.1f %%)\n", what, model, published,
                  100.0 * (model - published) / published);
    assert_true(model > 0.0);
    assert_rel(model, published, 0.05);
}

static void matches_published_figures(void **state) {
    (void)state;
    kerb_car_def def;
    kerb_io_published pub;
    kerb_io_error err;
    if (kerb_io_car_load(car_path, &def, &pub, &err) != KERB_IO_OK) {
        char buf[512];
        print_error("%s\n", kerb_io_error_format(&err, buf, sizeof buf));
        fail();
    }
    const kerb_car_model m = kt_model(def);
    kerb_spec_sheet s;
    assert_int_equal(kerb_spec_sheet_measure(&m, &s), KERB_OK);
    print_message("%s (%s)\n", car_path, pub.source);
    int given = 0;
    const double figures[] = {pub.zero_to_60mph, pub.zero_to_100kmh,  pub.quarter_mile_time, pub.quarter_mile_speed_mph,
                              pub.top_speed_mph, pub.braking_60mph_m, pub.braking_100kmh_m,  pub.skidpad_g};
    for (size_t i = 0; i < sizeof figures / sizeof figures[0]; ++i) given += figures[i] >= 0.0;
    assert_true(given >= 1); /* every bundled car names at least one real figure */
    check("0-60 mph (s)", s.zero_to_60mph, pub.zero_to_60mph);
    check("0-100 km/h (s)", s.zero_to_100kmh, pub.zero_to_100kmh);
    check("quarter mile (s)", s.quarter_mile_time, pub.quarter_mile_time);
    check("trap speed (mph)", s.quarter_mile_speed / MPH, pub.quarter_mile_speed_mph);
    check("top speed (mph)", s.top_speed / MPH, pub.top_speed_mph);
    check("60-0 mph (m)", s.braking_60mph, pub.braking_60mph_m);
    check("100-0 km/h (m)", s.braking_100kmh, pub.braking_100kmh_m);
    check("skidpad (g)", s.skidpad_g, pub.skidpad_g);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: test_calibration CAR.ini\n");
        return 2;
    }
    car_path = argv[1];
    const struct CMUnitTest tests[] = {cmocka_unit_test(matches_published_figures)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
