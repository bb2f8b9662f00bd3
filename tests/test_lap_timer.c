/* SPDX-License-Identifier: MIT */
/* Lap and sector timing: crossing times against a car at constant speed on
 * a circle, laps that must not count (reversing, cutting the infield),
 * track limits and race order. */
#include "kerb_test_track.h"

static kerb_track track;

/* A point moving along the line: where it is and when. */
typedef struct mover {
    kerb_lap_timer timer;
    int hint;
} mover;

static void move_to(mover *m, kerb_vec2 p, int all_off, double t) {
    kerb_line_progress progress;
    assert_int_equal(kerb_track_progress(&track, p, &m->hint, &progress), KERB_OK);
    assert_int_equal(kerb_lap_timer_update(&m->timer, &track, &progress, all_off, t), KERB_OK);
}

static kerb_vec2 along(double distance, double offset) {
    kerb_vec2 p;
    double heading;
    assert_true(kerb_track_line_point_at(&track.line, distance, &p, &heading, NULL) >= 0);
    p.x -= offset * sin(heading);
    p.y += offset * cos(heading);
    return p;
}

static void start(mover *m, kerb_vec2 p, double t) {
    m->hint = -1;
    assert_int_equal(kerb_lap_timer_init(&m->timer, NULL, &track, p, t), KERB_OK);
}

/* On a circle (distance = R theta exactly) at 30 m/s from 20 m behind the
 * line, sampled at uneven steps: every crossing within 1e-6 s of its time. */
static void crossing_times_are_interpolated(void **state) {
    (void)state;
    const double sectors[] = {0.0, 100.0, 200.0}, r = 60.0, v = 30.0, behind = 20.0;
    const kerb_vec2 centre = {0.0, 60.0};
    kt_circle_line(&track, centre, r, 48, 6.0);
    memcpy(track.line.sector_start, sectors, sizeof sectors);
    track.line.sector_count = 3;
    assert_int_equal(kerb_track_line_update(&track.line), KERB_OK);
    const double length = track.line.length;
    mover m;
    const double t0 = 3.25;
    double t = t0;
    start(&m, along(-behind, 1.0), t);
    int k = 0;
    while (m.timer.laps < 2) {
        t += k++ % 3 ? 1.0 / 60.0 : 1.0 / 37.0;
        const double theta = (v * (t - t0) - behind) / r;
        const kerb_vec2 p = {centre.x + (r - 1.0) * sin(theta), centre.y - (r - 1.0) * cos(theta)};
        move_to(&m, p, 0, t);
        if (m.timer.laps == 0 && m.timer.lap_running) {
            assert_near(m.timer.crossed_at[0], t0 + behind / v, 1e-6);
            if (m.timer.next_sector == 2) assert_near(m.timer.crossed_at[1], t0 + (behind + 100.0) / v, 1e-6);
        }
    }
    /* Lap 2 just done. */
    assert_near(m.timer.last_line_time, t0 + (behind + 2.0 * length) / v, 1e-6);
    assert_near(m.timer.last_lap, length / v, 1e-6);
    assert_near(m.timer.best_lap, length / v, 1e-6);
    assert_true(m.timer.last_lap_valid);
    assert_near(m.timer.last_sectors[0], 100.0 / v, 1e-6);
    assert_near(m.timer.last_sectors[1], 100.0 / v, 1e-6);
    assert_near(m.timer.last_sectors[2], (length - 200.0) / v, 1e-6);
    assert_near(m.timer.best_sectors[2], (length - 200.0) / v, 1e-6);
    assert_near(kerb_lap_timer_current_lap(&m.timer), t - m.timer.last_line_time, 1e-12);
    assert_int_equal(m.timer.next_sector, 1);
}

/* Over the line and back, back over a sector's start, a whole lap driven
 * backwards: none of it counts; the lap driven forwards afterwards does,
 * its first sector timed from the last crossing. */
static void reversing_counts_nothing(void **state) {
    (void)state;
    const double sectors[] = {0.0, 200.0};
    kt_stadium_line(&track, 150.0, 40.0, 5.0, 6.0, sectors, 2);
    const double length = track.line.length;
    mover m;
    double t = 0.0, d = -10.0;
    start(&m, along(d, 0.0), t);
    /* Forwards 20 m, backwards 20 m, forwards 20 m: the line three times. */
    const double moves[] = {20.0, -20.0, 20.0};
    for (int s = 0; s < 3; ++s)
        for (int i = 0; i < 20; ++i) {
            d += moves[s] / 20.0;
            t += 0.1;
            move_to(&m, along(d, 0.0), 0, t);
        }
    assert_int_equal(m.timer.laps, 0);
    assert_true(m.timer.lap_running);
    assert_near(m.timer.crossed_at[0], 5.0, 1e-9); /* the third crossing, at 10 m of the third move */
    /* To 10 m past sector 1's start, back 20 m, forwards again. */
    while (d < 210.0) move_to(&m, along(d += 1.0, 0.0), 0, t += 0.05);
    assert_int_equal(m.timer.next_sector, 0);
    while (d > 190.0) move_to(&m, along(d -= 1.0, 0.0), 0, t += 0.05);
    assert_int_equal(m.timer.next_sector, 1);
    const double again = t + 0.5; /* back at 200 m, 10 steps on */
    while (d < length + 10.0) move_to(&m, along(d += 1.0, 0.0), 0, t += 0.05);
    assert_int_equal(m.timer.laps, 1);
    assert_near(m.timer.last_sectors[0], again - 5.0, 1e-9);
    assert_near(m.timer.last_lap, m.timer.last_sectors[0] + m.timer.last_sectors[1], 1e-9);
    /* Two laps backwards: nothing. */
    const int laps = m.timer.laps;
    while (d > -length) move_to(&m, along(d -= 1.5, 0.0), 0, t += 0.05);
    assert_int_equal(m.timer.laps, laps);
}

/* Cutting across the stadium's first bend, through its infield, misses
 * sector 1's start: the line after it counts nothing, and the lap runs on
 * until the car has been round properly. */
static void cutting_the_infield_counts_nothing(void **state) {
    (void)state;
    const double r = 40.0, straight = 150.0;
    const double sectors[] = {0.0, straight + KT_PI * r / 2.0}; /* sector 1 at the first bend's apex */
    kt_stadium_line(&track, straight, r, 5.0, 6.0, sectors, 2);
    const double length = track.line.length;
    mover m;
    double t = 0.0, d = -10.0;
    start(&m, along(d, 0.0), t);
    const double step = 1.5;
    while (d < straight - 20.0) move_to(&m, along(d += step, 0.0), 0, t += 0.05);
    assert_true(m.timer.lap_running);
    /* Straight across to the back straight. */
    const kerb_vec2 from = along(d, 0.0), to = {straight - 20.0, 2.0 * r};
    const int cut_steps = (int)(hypot(to.x - from.x, to.y - from.y) / step);
    for (int i = 1; i <= cut_steps; ++i) {
        const kerb_vec2 p = {from.x + (to.x - from.x) * i / cut_steps, from.y + (to.y - from.y) * i / cut_steps};
        move_to(&m, p, 0, t += 0.05);
    }
    int hint = -1;
    kerb_line_progress at;
    kerb_track_progress(&track, to, &hint, &at);
    d = at.distance;
    while (d < length + 10.0) move_to(&m, along(d += step, 0.0), 0, t += 0.05);
    assert_int_equal(m.timer.laps, 0);
    assert_int_equal(m.timer.next_sector, 1);
    /* Round again, properly: one lap, and a long one. */
    d -= length;
    while (d < length + 10.0) move_to(&m, along(d += step, 0.0), 0, t += 0.05);
    assert_int_equal(m.timer.laps, 1);
    assert_true(m.timer.last_lap > 1.5 * length / step * 0.05);
}

/* All four wheels off for one step spoils that lap, not the next. */
static void track_limits(void **state) {
    (void)state;
    const double sectors[] = {0.0};
    kt_stadium_line(&track, 100.0, 30.0, 5.0, 6.0, sectors, 1);
    const double length = track.line.length;
    for (int rule = 0; rule < 2; ++rule) {
        mover m;
        kerb_lap_timer_def def = kerb_default_lap_timer_def();
        def.track_limits = rule;
        m.hint = -1;
        double t = 0.0, d = -5.0;
        assert_int_equal(kerb_lap_timer_init(&m.timer, &def, &track, along(d, 0.0), t), KERB_OK);
        int was_off = 0;
        while (d < 3.0 * length + 5.0) {
            d += 2.0;
            t += 0.1;
            const int off = !was_off && d > length + 50.0; /* one step, in lap 2 */
            was_off |= off;
            move_to(&m, along(d, 0.0), off, t);
            if (m.timer.laps == 1) assert_true(m.timer.last_lap_valid);
            if (m.timer.laps == 2) assert_int_equal(m.timer.last_lap_valid, !rule);
        }
        assert_int_equal(m.timer.laps, 3);
        assert_true(m.timer.last_lap_valid);
        assert_near(m.timer.off_track_time, 0.1, 1e-12);
        assert_near(m.timer.best_lap, length / 20.0, 1e-9);
    }
}

/* The car's own wheels: on the line, and beyond the track's edge. */
static void wheels_of_a_car(void **state) {
    (void)state;
    kt_stadium_line(&track, 100.0, 30.0, 5.0, 6.0, NULL, 0);
    kerb_car_model model = kt_model(kerb_corvette_c5_def());
    kerb_car car;
    /* Centre 6.5 m left of the line: the left wheels are off, the right on. */
    const kerb_vec2 p = {50.0, 6.5}, far = {50.0, 9.0};
    assert_int_equal(kerb_car_init(&car, &model, p, 0.0), KERB_OK);
    kerb_lap_timer timer;
    assert_int_equal(kerb_lap_timer_init(&timer, NULL, &track, p, 0.0), KERB_OK);
    kerb_line_progress got;
    assert_int_equal(kerb_lap_timer_update_car(&timer, &track, &car, 0.1, &got), KERB_OK);
    assert_false(got.on_track);
    assert_false(timer.wheels_off);
    assert_int_equal(kerb_car_init(&car, &model, far, 0.0), KERB_OK);
    assert_int_equal(kerb_lap_timer_update_car(&timer, &track, &car, 0.3, NULL), KERB_OK);
    assert_true(timer.wheels_off);
    assert_near(timer.off_track_time, 0.2, 1e-12);
}

/* Laps first, then distance; ties keep their order. */
static void race_order(void **state) {
    (void)state;
    kt_stadium_line(&track, 100.0, 30.0, 5.0, 6.0, NULL, 0);
    const double length = track.line.length;
    kerb_lap_timer t[5];
    const kerb_vec2 p = {10.0, 0.0};
    for (int i = 0; i < 5; ++i) assert_int_equal(kerb_lap_timer_init(&t[i], NULL, &track, p, 0.0), KERB_OK);
    t[0].laps = 2, t[0].lap_running = 1, t[0].distance = 10.0;
    t[1].laps = 3, t[1].lap_running = 1, t[1].distance = 5.0;
    t[2].laps = 2, t[2].lap_running = 1, t[2].distance = 200.0;
    t[3].laps = 0, t[3].lap_running = 0, t[3].distance = length - 3.0; /* still behind the line */
    t[4].laps = 2, t[4].lap_running = 1, t[4].distance = 10.0;
    int order[5];
    assert_int_equal(kerb_race_order(t, 5, &track, order), KERB_OK);
    const int want[5] = {1, 2, 0, 4, 3};
    for (int i = 0; i < 5; ++i) assert_int_equal(order[i], want[i]);
    assert_near(kerb_lap_timer_race_distance(&t[3], &track), -3.0, 1e-9);
    assert_near(kerb_lap_timer_race_distance(&t[2], &track), 2.0 * length + 200.0, 1e-9);
    assert_int_equal(kerb_race_order(t, -1, &track, order), KERB_ERROR_INVALID_INPUT);
}

static void refuses_bad_input(void **state) {
    (void)state;
    kt_stadium_line(&track, 100.0, 30.0, 5.0, 6.0, NULL, 0);
    kerb_lap_timer timer, before;
    const kerb_vec2 p = {10.0, 0.0};
    assert_int_equal(kerb_lap_timer_init(&timer, NULL, &track, p, 1.0), KERB_OK);
    before = timer;
    kerb_line_progress progress;
    int hint = -1;
    assert_int_equal(kerb_track_progress(&track, p, &hint, &progress), KERB_OK);
    assert_int_equal(kerb_lap_timer_update(&timer, &track, &progress, 0, 0.5), KERB_ERROR_INVALID_INPUT);
    assert_int_equal(kerb_lap_timer_update(&timer, &track, &progress, 0, NAN), KERB_ERROR_INVALID_INPUT);
    assert_int_equal(kerb_lap_timer_update(&timer, &track, NULL, 0, 2.0), KERB_ERROR_NULL_ARGUMENT);
    assert_memory_equal(&timer, &before, sizeof timer);
    kerb_lap_timer_def def = kerb_default_lap_timer_def();
    def.crossing_margin = -1.0;
    assert_int_equal(kerb_lap_timer_init(&timer, &def, &track, p, 1.0), KERB_ERROR_INVALID_INPUT);
    track.line.valid = 0;
    assert_int_equal(kerb_lap_timer_init(&timer, NULL, &track, p, 1.0), KERB_ERROR_UNINITIALIZED);
    assert_int_equal(kerb_lap_timer_update(&timer, &track, &progress, 0, 2.0), KERB_ERROR_UNINITIALIZED);
    assert_memory_equal(&timer, &before, sizeof timer);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crossing_times_are_interpolated),
        cmocka_unit_test(reversing_counts_nothing),
        cmocka_unit_test(cutting_the_infield_counts_nothing),
        cmocka_unit_test(track_limits),
        cmocka_unit_test(wheels_of_a_car),
        cmocka_unit_test(race_order),
        cmocka_unit_test(refuses_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
