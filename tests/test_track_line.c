/* SPDX-License-Identifier: MIT */
/* The track's line: its arcs, and progress along it against a circle's
 * exact answers, across the start/finish, off the track, over a driven lap
 * and driving it backwards. */
#include "kerb_test_track.h"

static kerb_track track;

/* The step from distance a to distance b along a closed line of length L,
 * taken the short way round, and whether it passed the start/finish. */
static double line_step(double a, double b, double length, int *wrapped) {
    double d = b - a;
    *wrapped = 0;
    if (d < -0.5 * length) {
        d += length;
        *wrapped = 1;
    } else if (d > 0.5 * length) {
        d -= length;
        *wrapped = -1;
    }
    return d;
}

/* A point at polar angle theta from the lowest point of a circle about
 * centre, offset metres inside it (to the left driving anticlockwise). */
static kerb_vec2 on_circle(kerb_vec2 centre, double r, double theta, double offset) {
    const double a = -KT_PI / 2.0 + theta;
    const kerb_vec2 p = {centre.x + (r - offset) * cos(a), centre.y + (r - offset) * sin(a)};
    return p;
}

/* Distance along = R theta to 1e-9 relative, offset, heading and curvature
 * exact, on and off the track, with a hint walking round and with none. */
static void circle_distance_is_r_theta(void **state) {
    (void)state;
    const kerb_vec2 centre = {30.0, -20.0};
    const double r = 50.0, w = 4.0;
    kt_circle_line(&track, centre, r, 64, w);
    assert_rel(track.line.length, 2.0 * KT_PI * r, 1e-12);
    const double offsets[] = {-3.0, -0.5, 0.0, 2.5, 4.5, -7.0, 20.0};
    for (size_t k = 0; k < sizeof offsets / sizeof offsets[0]; ++k) {
        int hint = 0;
        for (int i = 1; i < 1000; ++i) {
            const double theta = 2.0 * KT_PI * i / 1000.0;
            const kerb_vec2 p = on_circle(centre, r, theta, offsets[k]);
            kerb_line_progress walked, fresh;
            int none = -1;
            assert_int_equal(kerb_track_progress(&track, p, &hint, &walked), KERB_OK);
            assert_int_equal(kerb_track_progress(&track, p, &none, &fresh), KERB_OK);
            assert_rel(walked.distance, r * theta, 1e-9);
            assert_near(walked.offset, offsets[k], 1e-9);
            assert_near(walked.heading, atan2(sin(theta), cos(theta)), 1e-9);
            assert_rel(walked.curvature, 1.0 / r, 1e-9);
            assert_int_equal(walked.on_track, fabs(offsets[k]) <= w);
            assert_near(walked.width_left, w, 0.0);
            assert_near(fresh.distance, walked.distance, 1e-12);
            assert_near(fresh.offset, walked.offset, 1e-12);
        }
    }
}

/* Clockwise, the curvature and the offsets change sign; distance = R theta. */
static void clockwise_circle(void **state) {
    (void)state;
    const double r = 20.0;
    const int n = 24;
    memset(&track.line, 0, sizeof track.line);
    for (int i = 0; i < n; ++i) {
        const double a = KT_PI / 2.0 - 2.0 * KT_PI * i / n; /* from the top, heading +x */
        track.line.points[i].position.x = r * cos(a);
        track.line.points[i].position.y = r * sin(a);
        track.line.points[i].width_left = 2.0;
        track.line.points[i].width_right = 5.0;
    }
    track.line.point_count = n;
    assert_int_equal(kerb_track_line_update(&track.line), KERB_OK);
    int hint = -1;
    for (int i = 1; i < 300; ++i) {
        const double theta = 2.0 * KT_PI * i / 300.0, a = KT_PI / 2.0 - theta, inside = 3.0;
        /* Inside a clockwise circle is to the right. */
        const kerb_vec2 p = {(r - inside) * cos(a), (r - inside) * sin(a)};
        kerb_line_progress got;
        assert_int_equal(kerb_track_progress(&track, p, &hint, &got), KERB_OK);
        assert_rel(got.distance, r * theta, 1e-9);
        assert_near(got.offset, -inside, 1e-9);
        assert_rel(got.curvature, -1.0 / r, 1e-9);
        assert_true(got.on_track); /* 3 m right of the line, 5 m of track there */
    }
}

/* The point at a distance projects back onto that distance, with no
 * offset and the same heading, on a stadium of straights and bends. */
static void point_at_round_trip(void **state) {
    (void)state;
    const double sectors[] = {0.0, 150.0, 300.0};
    kt_stadium_line(&track, 100.0, 40.0, 4.0, 6.0, sectors, 3);
    const double length = track.line.length;
    int hint = -1;
    for (double d = 0.0; d < length; d += 0.37) {
        kerb_vec2 p;
        double heading, curvature;
        const int seg = kerb_track_line_point_at(&track.line, d, &p, &heading, &curvature);
        assert_true(seg >= 0);
        kerb_line_progress got;
        assert_int_equal(kerb_track_progress(&track, p, &hint, &got), KERB_OK);
        assert_near(got.distance, d, 1e-9);
        assert_near(got.offset, 0.0, 1e-9);
        assert_near(got.heading, heading, 1e-9);
        assert_near(got.curvature, curvature, 0.0);
        assert_int_equal(got.sector, d >= 300.0 ? 2 : (d >= 150.0 ? 1 : 0));
    }
    /* Distances wrap either way round. */
    kerb_vec2 a, b;
    kerb_track_line_point_at(&track.line, 10.0, &a, NULL, NULL);
    kerb_track_line_point_at(&track.line, 10.0 - 3.0 * length, &b, NULL, NULL);
    assert_near(a.x, b.x, 1e-9);
    assert_near(a.y, b.y, 1e-9);
    /* The straights are straight, the bends' middles the bends' circles. */
    double k;
    kerb_track_line_point_at(&track.line, 50.0, &a, NULL, &k);
    assert_near(k, 0.0, 1e-15);
    assert_near(a.y, 0.0, 1e-12);
    kerb_track_line_point_at(&track.line, 100.0 + KT_PI * 20.0, &a, NULL, &k);
    assert_rel(k, 1.0 / 40.0, 1e-12);
    assert_near(hypot(a.x - 100.0, a.y - 40.0), 40.0, 1e-9);
}

/* Just behind and just past the start/finish, on and off the track. */
static void across_the_start_line(void **state) {
    (void)state;
    kt_stadium_line(&track, 100.0, 40.0, 5.0, 6.0, NULL, 0);
    const double length = track.line.length;
    const double sides[] = {0.0, 3.0, -5.0, 9.0};
    for (size_t k = 0; k < sizeof sides / sizeof sides[0]; ++k) {
        kerb_vec2 a, b;
        double ha, hb;
        kerb_track_line_point_at(&track.line, -0.25, &a, &ha, NULL);
        kerb_track_line_point_at(&track.line, 0.25, &b, &hb, NULL);
        a.x -= sides[k] * sin(ha);
        a.y += sides[k] * cos(ha);
        b.x -= sides[k] * sin(hb);
        b.y += sides[k] * cos(hb);
        int hint = -1;
        kerb_line_progress behind, past;
        assert_int_equal(kerb_track_progress(&track, a, &hint, &behind), KERB_OK);
        assert_int_equal(kerb_track_progress(&track, b, &hint, &past), KERB_OK);
        assert_near(behind.distance, length - 0.25, 1e-9);
        assert_near(past.distance, 0.25, 1e-9);
        assert_near(behind.offset, sides[k], 1e-9);
        assert_near(past.offset, sides[k], 1e-9);
        assert_int_equal(behind.sector, 0);
        assert_int_equal(past.on_track, fabs(sides[k]) <= 6.0);
        int wrapped;
        assert_near(line_step(behind.distance, past.distance, length, &wrapped), 0.5, 1e-9);
        assert_int_equal(wrapped, 1);
    }
}

/* A point further along the line than the window reaches: each call moves
 * the hint at most the window, towards the point, until it finds it. */
static void hint_catches_up(void **state) {
    (void)state;
    kt_stadium_line(&track, 100.0, 40.0, 2.0, 6.0, NULL, 0);
    const kerb_vec2 p = {60.0, 1.5}; /* 30 segments along the start straight */
    int none = -1, hint = 0;
    kerb_line_progress want, got;
    assert_int_equal(kerb_track_progress(&track, p, &none, &want), KERB_OK);
    assert_near(want.distance, 60.0, 1e-3); /* the first segment, into the bend, is an arc */
    int calls = 0;
    do {
        const int before = hint;
        assert_int_equal(kerb_track_progress(&track, p, &hint, &got), KERB_OK);
        assert_true(hint > before && hint - before <= KERB_TRACK_PROGRESS_WINDOW);
        ++calls;
    } while (hint != want.segment && calls < track.line.point_count);
    assert_int_equal(calls, (30 + KERB_TRACK_PROGRESS_WINDOW - 1) / KERB_TRACK_PROGRESS_WINDOW);
    assert_near(got.distance, want.distance, 0.0);
}

/* A car driven two laps round the stadium by pure pursuit: the distance
 * never goes back and passes the start/finish once a lap; the same path
 * driven backwards never goes forward and passes it once a lap. */
static void driven_lap_is_monotonic(void **state) {
    (void)state;
    kt_stadium_line(&track, 120.0, 30.0, 5.0, 6.0, NULL, 0);
    const double length = track.line.length, dt = 1.0 / 60.0;
    kerb_car_model model = kt_model(kerb_corvette_c5_def());
    kerb_vec2 start;
    double heading;
    kerb_track_line_point_at(&track.line, -40.0, &start, &heading, NULL);
    kerb_car car;
    assert_int_equal(kerb_car_init(&car, &model, start, heading), KERB_OK);
    enum { STEPS = 60 * 120 };
    static kerb_vec2 path[STEPS];
    int hint = -1, wraps = 0, n = 0;
    kerb_line_progress p;
    assert_int_equal(kerb_track_progress(&track, car.body.position, &hint, &p), KERB_OK);
    double last = p.distance, travelled = 0.0;
    while (n < STEPS && travelled < 2.0 * length + 20.0) {
        const double v = kerb_car_speed(&car);
        kerb_vec2 target;
        kerb_track_line_point_at(&track.line, p.distance + 5.0 + 0.4 * v, &target, NULL, NULL);
        const double c = cos(car.body.heading), s = sin(car.body.heading);
        const double dx = target.x - car.body.position.x, dy = target.y - car.body.position.y;
        const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
        kerb_car_input in = kerb_default_input();
        in.steer = atan(2.0 * ly / (lx * lx + ly * ly) * model.wheelbase) / model.def.steering.max_angle;
        in.steer = in.steer > 1.0 ? 1.0 : (in.steer < -1.0 ? -1.0 : in.steer);
        in.throttle = v < 15.0 ? 0.4 : 0.0;
        assert_int_equal(kerb_car_step(&car, &in, dt), KERB_OK);
        path[n++] = car.body.position;
        assert_int_equal(kerb_track_progress(&track, car.body.position, &hint, &p), KERB_OK);
        assert_true(p.on_track);
        int wrapped;
        const double step = line_step(last, p.distance, length, &wrapped);
        assert_true(step >= 0.0);
        travelled += step;
        wraps += wrapped;
        last = p.distance;
    }
    assert_true(travelled >= 2.0 * length);
    /* From 40 m behind the line, two laps and 20 m: across the line twice. */
    assert_int_equal(wraps, 2);
    int back_wraps = 0;
    hint = -1;
    assert_int_equal(kerb_track_progress(&track, path[n - 1], &hint, &p), KERB_OK);
    last = p.distance;
    double back = 0.0;
    for (int i = n - 2; i >= 0; --i) {
        assert_int_equal(kerb_track_progress(&track, path[i], &hint, &p), KERB_OK);
        int wrapped;
        const double step = line_step(last, p.distance, length, &wrapped);
        assert_true(step <= 0.0);
        back += step;
        back_wraps += wrapped;
        last = p.distance;
    }
    assert_int_equal(back_wraps, -2);
    assert_near(back, -travelled, 1e-6 * travelled);
}

/* Bad lines are refused; bad calls leave the outputs alone. */
static void refuses_bad_input(void **state) {
    (void)state;
    kerb_track_line line;
    memset(&line, 0, sizeof line);
    assert_int_equal(kerb_track_line_update(NULL), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_track_line_update(&line), KERB_ERROR_INVALID_STATE);
    const kerb_vec2 square[] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    for (int i = 0; i < 4; ++i) {
        line.points[i].position = square[i];
        line.points[i].width_left = line.points[i].width_right = 1.0;
    }
    line.point_count = 4;
    assert_int_equal(kerb_track_line_update(&line), KERB_OK);
    assert_int_equal(line.sector_count, 1);
    kerb_track_line bad = line;
    bad.points[2].width_left = -1.0;
    assert_int_equal(kerb_track_line_update(&bad), KERB_ERROR_INVALID_STATE);
    assert_false(bad.valid);
    bad = line;
    bad.points[2].position = bad.points[1].position;
    assert_int_equal(kerb_track_line_update(&bad), KERB_ERROR_INVALID_STATE);
    bad = line;
    bad.points[3].position.y = NAN;
    assert_int_equal(kerb_track_line_update(&bad), KERB_ERROR_INVALID_STATE);
    bad = line;
    bad.sector_count = 2;
    bad.sector_start[1] = line.length + 1.0;
    assert_int_equal(kerb_track_line_update(&bad), KERB_ERROR_INVALID_STATE);

    memset(&track, 0, sizeof track);
    kerb_line_progress out, before;
    memset(&out, 0x5a, sizeof out);
    before = out;
    int hint = 3;
    const kerb_vec2 p = {1, 1}, nan_point = {NAN, 0};
    assert_int_equal(kerb_track_progress(&track, p, &hint, &out), KERB_ERROR_UNINITIALIZED);
    track.line = line;
    assert_int_equal(kerb_track_progress(NULL, p, &hint, &out), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_track_progress(&track, p, NULL, &out), KERB_ERROR_NULL_ARGUMENT);
    assert_int_equal(kerb_track_progress(&track, nan_point, &hint, &out), KERB_ERROR_INVALID_INPUT);
    assert_memory_equal(&out, &before, sizeof out);
    assert_int_equal(hint, 3);
    kerb_vec2 q = {7, 7};
    assert_int_equal(kerb_track_line_point_at(&track.line, INFINITY, &q, NULL, NULL), -1);
    assert_near(q.x, 7.0, 0.0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(circle_distance_is_r_theta),
        cmocka_unit_test(clockwise_circle),
        cmocka_unit_test(point_at_round_trip),
        cmocka_unit_test(across_the_start_line),
        cmocka_unit_test(hint_catches_up),
        cmocka_unit_test(driven_lap_is_monotonic),
        cmocka_unit_test(refuses_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
