/* SPDX-License-Identifier: MIT */
/* Tracks: surface zones under the wheels, with and without bounding boxes. */
#include "kerb_test.h"
#include "kerb/kerb_track.h"

static kerb_track track;

static void add_zone(kerb_track *t, kerb_surface_type s, const kerb_vec2 *pts, int n) {
    kerb_track_zone *z = &t->zones[t->zone_count++];
    z->span.first = t->point_count;
    z->span.count = n;
    z->surface = s;
    for (int i = 0; i < n; ++i) t->points[t->point_count++] = pts[i];
}

static int setup(void **state) {
    (void)state;
    memset(&track, 0, sizeof track);
    track.default_surface = KERB_SURFACE_GRASS;
    const kerb_vec2 road[] = {{0, -5}, {100, -5}, {100, 5}, {0, 5}};
    const kerb_vec2 ice[] = {{40, 3.5}, {60, 3.5}, {60, 8}, {45, 9}}; /* over the road's left edge */
    add_zone(&track, KERB_SURFACE_ASPHALT, road, 4);
    add_zone(&track, KERB_SURFACE_ICE, ice, 4);
    return 0;
}

static void zones_and_default(void **state) {
    (void)state;
    const kerb_vec2 on_road = {10, 0}, on_grass = {10, 20}, on_ice = {50, 4}, ice_off_road = {50, 6};
    assert_int_equal(kerb_track_surface_at(&track, on_road), KERB_SURFACE_ASPHALT);
    assert_int_equal(kerb_track_surface_at(&track, on_grass), KERB_SURFACE_GRASS);
    assert_int_equal(kerb_track_surface_at(&track, on_ice), KERB_SURFACE_ICE); /* later zone wins */
    assert_int_equal(kerb_track_surface_at(&track, ice_off_road), KERB_SURFACE_ICE);
    assert_int_equal(kerb_track_surface_at(NULL, on_road), KERB_SURFACE_ASPHALT);
    assert_true(kerb_surface_of(KERB_SURFACE_ICE).grip < 0.2);
    assert_true(kerb_surface_of(KERB_SURFACE_GRASS).rolling > 1.0);
    assert_string_equal(kerb_surface_name(KERB_SURFACE_GRAVEL), "gravel");
}

static void bounds_change_nothing_but_speed(void **state) {
    (void)state;
    kerb_track with = track;
    kerb_track_update_bounds(&with);
    assert_true(with.bounds_valid);
    assert_near(with.zones[1].bounds_min.x, 40.0, 0.0);
    assert_near(with.zones[1].bounds_max.y, 9.0, 0.0);
    for (double x = -10.0; x <= 110.0; x += 0.7)
        for (double y = -12.0; y <= 12.0; y += 0.3) {
            const kerb_vec2 p = {x, y};
            assert_int_equal(kerb_track_surface_at(&with, p), kerb_track_surface_at(&track, p));
        }
}

/* Bands give the same answer as testing every edge, on concave star-shaped
 * zones with many vertices, overlapping, at random points and exactly on
 * vertices. */
static void bands_change_nothing_but_speed(void **state) {
    (void)state;
    static kerb_track stars;
    memset(&stars, 0, sizeof stars);
    stars.default_surface = KERB_SURFACE_ASPHALT;
    uint64_t seed = 7;
    for (int z = 0; z < 12; ++z) {
        kerb_vec2 pts[90];
        const int n = 5 + 7 * z;
        const double cx = 30.0 * (z % 4), cy = 25.0 * (z / 4);
        for (int i = 0; i < n; ++i) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            const double r = (i % 2 ? 8.0 : 20.0) * (0.6 + 0.4 * (double)(seed >> 11) / 9007199254740992.0);
            const double a = 2.0 * KT_PI * i / n;
            pts[i].x = cx + r * cos(a);
            pts[i].y = cy + r * sin(a);
        }
        add_zone(&stars, (kerb_surface_type)(1 + z % 4), pts, n);
    }
    kerb_track banded = stars;
    kerb_track_update_bounds(&banded);
    assert_true(banded.bounds_valid);
    assert_true(banded.band_edge_count > 0);
    long differ = 0, checked = 0;
    for (double x = -30.0; x <= 120.0; x += 0.37)
        for (double y = -30.0; y <= 80.0; y += 0.29) {
            const kerb_vec2 p = {x, y};
            differ += kerb_track_surface_at(&banded, p) != kerb_track_surface_at(&stars, p);
            ++checked;
        }
    for (int i = 0; i < stars.point_count; ++i) {
        differ += kerb_track_surface_at(&banded, stars.points[i]) != kerb_track_surface_at(&stars, stars.points[i]);
        ++checked;
    }
    print_message("%ld points, %ld differ; %d band edges for %d polygon edges\n", checked, differ,
                  banded.band_edge_count, stars.point_count);
    assert_int_equal(differ, 0);
    /* Points no lookup can place: the same answer, and no undefined
     * conversion on the way (the asan preset checks that). */
    const kerb_vec2 odd[4] = {{NAN, NAN}, {10.0, NAN}, {NAN, 10.0}, {1e308, -1e308}};
    for (int i = 0; i < 4; ++i)
        assert_int_equal(kerb_track_surface_at(&banded, odd[i]), kerb_track_surface_at(&stars, odd[i]));
    /* A full edge list falls back to testing every edge. */
    kerb_track full = stars;
    kerb_track_update_bounds(&full);
    full.band_edge_count = KERB_TRACK_MAX_BAND_EDGES;
    for (int z = 0; z < full.zone_count; ++z) full.zones[z].band_start[0] = -1;
    for (double x = -30.0; x <= 120.0; x += 1.3) {
        const kerb_vec2 p = {x, 20.0};
        assert_int_equal(kerb_track_surface_at(&full, p), kerb_track_surface_at(&stars, p));
    }
}

static void surfaces_under_each_wheel(void **state) {
    (void)state;
    kerb_car_model m = kt_c5();
    kerb_car c;
    const kerb_vec2 at = {50.0, 3.5}; /* left wheels on ice, right on asphalt */
    assert_int_equal(kerb_car_init(&c, &m, at, 0.0), KERB_OK);
    kerb_surface_contact contact;
    kerb_surface_type types[KERB_WHEEL_COUNT];
    kerb_track_surface_contact(&track, &c, &contact, types);
    assert_int_equal(types[KERB_WHEEL_FRONT_LEFT], KERB_SURFACE_ICE);
    assert_int_equal(types[KERB_WHEEL_FRONT_RIGHT], KERB_SURFACE_ASPHALT);
    assert_near(contact.grip[KERB_WHEEL_FRONT_LEFT], kerb_surface_of(KERB_SURFACE_ICE).grip, 0.0);
    assert_near(contact.rolling[KERB_WHEEL_REAR_RIGHT], 1.0, 0.0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(zones_and_default),
        cmocka_unit_test(bounds_change_nothing_but_speed),
        cmocka_unit_test(bands_change_nothing_but_speed),
        cmocka_unit_test(surfaces_under_each_wheel),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
