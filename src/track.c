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

/* Even-odd rule point-in-polygon. */
static int inside(const kerb_vec2 *pts, int n, kerb_vec2 p) {
    int in = 0;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        const kerb_vec2 a = pts[i], b = pts[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x)
            in = !in;
    }
    return in;
}

static int zone_span_ok(const kerb_track *track, const kerb_track_zone *zone) {
    return zone->span.first >= 0 && zone->span.count >= 3 &&
           zone->span.first + zone->span.count <= track->point_count;
}

void kerb_track_update_bounds(kerb_track *track) {
    if (!track) return;
    const int zones = track->zone_count < KERB_TRACK_MAX_ZONES ? track->zone_count : KERB_TRACK_MAX_ZONES;
    for (int z = 0; z < zones; ++z) {
        kerb_track_zone *zone = &track->zones[z];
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
        if (inside(track->points + zone->span.first, zone->span.count, point)) return zone->surface;
    }
    return track->default_surface;
}

void kerb_track_surface_contact(const kerb_track *track, const kerb_car *car,
                                kerb_surface_contact *contact,
                                kerb_surface_type types[KERB_WHEEL_COUNT]) {
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) {
        const kerb_surface_type t = kerb_track_surface_at(track, kerb_car_wheel_position(car, i));
        const kerb_surface s = kerb_surface_of(t);
        contact->grip[i] = s.grip;
        contact->rolling[i] = s.rolling;
        if (types) types[i] = t;
    }
}
