/* SPDX-License-Identifier: MIT */
/* Tracks: surface zones under the wheels. */
#include "kerb/kerb_track.h"

#include "kerb_internal.h"

kerb_surface kerb_surface_of(kerb_surface_type type) {
    /* Typical friction relative to dry asphalt and rolling-resistance factors
     * for soft ground, as used in racing games. */
    static const kerb_surface table[KERB_SURFACE_COUNT] = {
        {1.0, 1.0}, {0.9, 1.5}, {0.55, 8.0}, {0.6, 20.0}, {0.12, 0.5}};
    if ((int)type < 0 || type >= KERB_SURFACE_COUNT) return table[0];
    return table[type];
}

const char *kerb_surface_name(kerb_surface_type type) {
    static const char *names[KERB_SURFACE_COUNT] = {"asphalt", "kerb", "grass", "gravel", "ice"};
    if ((int)type < 0 || type >= KERB_SURFACE_COUNT) return "asphalt";
    return names[type];
}

/* Whether the ray from p toward +x crosses the edge from b to a: the even-odd
 * rule counts these crossings. */
static int crosses(kerb_vec2 a, kerb_vec2 b, kerb_vec2 p) {
    return (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x;
}

/* Even-odd rule point-in-polygon. */
static int inside(const kerb_vec2 *pts, int n, kerb_vec2 p) {
    int in = 0;
    for (int i = 0, j = n - 1; i < n; j = i++)
        if (crosses(pts[i], pts[j], p)) in = !in;
    return in;
}

/* The band of a zone's bounding box that height y falls in. */
static int band_of(const kerb_track_zone *zone, double y) {
    const double height = zone->bounds_max.y - zone->bounds_min.y;
    if (!(height > 0.0)) return 0;
    /* Clamped before the conversion, which NaN or an overflow would make
     * undefined; still monotone in y, which keeps the lookup exact. */
    const double t = (y - zone->bounds_min.y) / height * KERB_TRACK_ZONE_BANDS;
    if (!(t >= 0.0)) return 0;
    if (t >= KERB_TRACK_ZONE_BANDS) return KERB_TRACK_ZONE_BANDS - 1;
    return (int)t;
}

/* The same test with only the edges of p's band: an edge the ray can cross
 * spans p.y, and every edge is listed in each band its height range meets,
 * so the count of crossings, and the answer, are the same. */
static int inside_banded(const kerb_track *track, const kerb_track_zone *zone, kerb_vec2 p) {
    const kerb_vec2 *pts = track->points + zone->span.first;
    const int n = zone->span.count, b = band_of(zone, p.y);
    int in = 0;
    for (int k = zone->band_start[b]; k < zone->band_start[b + 1]; ++k) {
        const int i = track->band_edges[k];
        if (crosses(pts[i], pts[i == 0 ? n - 1 : i - 1], p)) in = !in;
    }
    return in;
}

/* Sorts a zone's edges into its bands; leaves it without bands (-1) if the
 * shared list is full. */
static void build_bands(kerb_track *track, kerb_track_zone *zone) {
    const kerb_vec2 *pts = track->points + zone->span.first;
    const int n = zone->span.count;
    const int start = track->band_edge_count;
    for (int b = 0; b < KERB_TRACK_ZONE_BANDS; ++b) {
        zone->band_start[b] = track->band_edge_count;
        for (int i = 0; i < n; ++i) {
            const kerb_vec2 a = pts[i], c = pts[i == 0 ? n - 1 : i - 1];
            const int lo = band_of(zone, kerb_min(a.y, c.y)), hi = band_of(zone, kerb_max(a.y, c.y));
            if (b < lo || b > hi) continue;
            if (track->band_edge_count >= KERB_TRACK_MAX_BAND_EDGES) {
                track->band_edge_count = start;
                zone->band_start[0] = -1;
                return;
            }
            track->band_edges[track->band_edge_count++] = i;
        }
    }
    zone->band_start[KERB_TRACK_ZONE_BANDS] = track->band_edge_count;
}

static int zone_span_ok(const kerb_track *track, const kerb_track_zone *zone) {
    return zone->span.first >= 0 && zone->span.count >= 3 && zone->span.first + zone->span.count <= track->point_count;
}

void kerb_track_update_bounds(kerb_track *track) {
    if (!track) return;
    const int zones = track->zone_count < KERB_TRACK_MAX_ZONES ? track->zone_count : KERB_TRACK_MAX_ZONES;
    track->band_edge_count = 0;
    for (int z = 0; z < zones; ++z) {
        kerb_track_zone *zone = &track->zones[z];
        zone->band_start[0] = -1;
        if (!zone_span_ok(track, zone)) continue;
        kerb_vec2 lo = track->points[zone->span.first], hi = lo;
        for (int i = 1; i < zone->span.count; ++i) {
            const kerb_vec2 p = track->points[zone->span.first + i];
            lo.x = kerb_min(lo.x, p.x);
            lo.y = kerb_min(lo.y, p.y);
            hi.x = kerb_max(hi.x, p.x);
            hi.y = kerb_max(hi.y, p.y);
        }
        zone->bounds_min = lo;
        zone->bounds_max = hi;
        build_bands(track, zone);
    }
    track->bounds_valid = 1;
}

kerb_surface_type kerb_track_surface_at(const kerb_track *track, kerb_vec2 point) {
    if (!track) return KERB_SURFACE_ASPHALT;
    const int zones = track->zone_count < KERB_TRACK_MAX_ZONES ? track->zone_count : KERB_TRACK_MAX_ZONES;
    for (int z = zones - 1; z >= 0; --z) {
        const kerb_track_zone *zone = &track->zones[z];
        if (!zone_span_ok(track, zone)) continue;
        if (track->bounds_valid && (point.x < zone->bounds_min.x || point.x > zone->bounds_max.x ||
                                    point.y < zone->bounds_min.y || point.y > zone->bounds_max.y))
            continue;
        /* Bands are used only as kerb_track_update_bounds() leaves them:
         * every band of a polygon holds at least two edges. */
        const int banded = track->bounds_valid && zone->band_start[0] >= 0 &&
                           zone->band_start[KERB_TRACK_ZONE_BANDS] > zone->band_start[0] &&
                           zone->band_start[KERB_TRACK_ZONE_BANDS] <= track->band_edge_count;
        const int in = banded ? inside_banded(track, zone, point)
                              : inside(track->points + zone->span.first, zone->span.count, point);
        if (in) return zone->surface;
    }
    return track->default_surface;
}

void kerb_track_surface_contact(const kerb_track *track, const kerb_car *car, kerb_surface_contact *contact,
                                kerb_surface_type types[KERB_WHEEL_COUNT]) {
    /* The wheels' world positions, as kerb_car_wheel_position() gives them,
     * with the heading's sine and cosine taken once. */
    double c = 1.0, sn = 0.0;
    const int valid = kerb_car_ok(car);
    if (valid) kerb_sincos(car->body.heading, &sn, &c);
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const kerb_vec2 p = valid ? kerb_v2_add(car->body.position, kerb_v2_rotate(car->model->wheel_offset[i], c, sn))
                                  : kerb_car_wheel_position(car, i);
        const kerb_surface_type t = kerb_track_surface_at(track, p);
        const kerb_surface s = kerb_surface_of(t);
        contact->grip[i] = s.grip;
        contact->rolling[i] = s.rolling;
        if (types) types[i] = t;
    }
}
