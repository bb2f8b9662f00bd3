/* SPDX-License-Identifier: MIT */
/*
 * kerb tracks: walls, surface zones and a start grid, as plain data.
 *
 * A track is caller-owned fixed-size storage (no allocation). kerb_io reads
 * one from a file; kerb_box2d turns its walls into Box2D chains; the surface
 * lookup here works with either integrator.
 */
#ifndef KERB_KERB_TRACK_H
#define KERB_KERB_TRACK_H

#include "kerb/kerb.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KERB_TRACK_MAX_POINTS 4096 /* all wall and zone vertices together */
#define KERB_TRACK_MAX_WALLS 64
#define KERB_TRACK_MAX_ZONES 128
#define KERB_TRACK_MAX_GRID 16
/** Horizontal bands each zone's edges are sorted into, for fast lookups. */
#define KERB_TRACK_ZONE_BANDS 16
/** Room for the bands' edge lists, all zones together. */
#define KERB_TRACK_MAX_BAND_EDGES 16384

/** Built-in surfaces. Factors multiply tyre friction and rolling resistance. */
typedef enum kerb_surface_type {
    KERB_SURFACE_ASPHALT = 0, /**< grip 1.0, rolling 1.0 */
    KERB_SURFACE_KERB = 1,    /**< grip 0.9, rolling 1.5 */
    KERB_SURFACE_GRASS = 2,   /**< grip 0.55, rolling 8 */
    KERB_SURFACE_GRAVEL = 3,  /**< grip 0.6, rolling 20 */
    KERB_SURFACE_ICE = 4,     /**< grip 0.12, rolling 0.5 */
    KERB_SURFACE_COUNT = 5
} kerb_surface_type;

/** Grip and rolling-resistance factors of a surface (dimensionless). */
typedef struct kerb_surface {
    double grip;
    double rolling;
} kerb_surface;

/** The factors of a built-in surface; asphalt for an unknown type. */
KERB_API kerb_surface kerb_surface_of(kerb_surface_type type);

/** Name of a surface ("asphalt", "kerb", "grass", "gravel", "ice"). */
KERB_API const char *kerb_surface_name(kerb_surface_type type);

/** A run of points in kerb_track.points. */
typedef struct kerb_track_span {
    int first; /**< index of the first point */
    int count; /**< number of points */
} kerb_track_span;

/** A wall: a polyline of at least 2 points; closed joins last to first. */
typedef struct kerb_track_wall {
    kerb_track_span span;
    int closed;
} kerb_track_wall;

/** A surface zone: a simple polygon of at least 3 points. Where zones
 *  overlap, the later one wins; outside every zone is the default surface. */
typedef struct kerb_track_zone {
    kerb_track_span span;
    kerb_surface_type surface;
    /** Bounding box of the polygon (m), filled by kerb_track_update_bounds(). */
    kerb_vec2 bounds_min, bounds_max;
    /** Filled by kerb_track_update_bounds(): the polygon's bounding box is
     *  cut into KERB_TRACK_ZONE_BANDS equal horizontal bands, and band b's
     *  edges (each edge i runs from point i-1 to point i of the span, edge
     *  0 from the last point) are kerb_track.band_edges[band_start[b]] up
     *  to band_start[b + 1]. band_start[0] < 0: no bands (the lookup then
     *  tests every edge). */
    int band_start[KERB_TRACK_ZONE_BANDS + 1];
} kerb_track_zone;

/** A start slot: pose of a car's centre of mass. */
typedef struct kerb_track_slot {
    kerb_vec2 position; /**< (m) */
    double heading;     /**< (rad) */
} kerb_track_slot;

/** A whole track. Zero it, then fill it (or let kerb_io read a file). */
typedef struct kerb_track {
    kerb_vec2 points[KERB_TRACK_MAX_POINTS];
    int point_count;
    kerb_track_wall walls[KERB_TRACK_MAX_WALLS];
    int wall_count;
    kerb_track_zone zones[KERB_TRACK_MAX_ZONES];
    int zone_count;
    kerb_track_slot grid[KERB_TRACK_MAX_GRID];
    int grid_count;
    kerb_surface_type default_surface; /**< surface outside every zone */
    char name[64];
    /** Set by kerb_track_update_bounds(): the zones' bounding boxes and
     *  bands are current, so surface lookups skip zones far from the point
     *  and test only the edges at its height. Clear it (or call the function
     *  again) after changing points or zones. */
    int bounds_valid;
    /** The zones' band edge lists (edge indices within each zone). */
    int band_edges[KERB_TRACK_MAX_BAND_EDGES];
    int band_edge_count;
} kerb_track;

/** Computes every zone's bounding box and bands and sets bounds_valid;
 *  kerb_io does this for tracks it reads. Lookups work without it, only
 *  slower. */
KERB_API void kerb_track_update_bounds(kerb_track *track);

/** Surface under a world point (m). */
KERB_API kerb_surface_type kerb_track_surface_at(const kerb_track *track, kerb_vec2 point);

/** Fills the surface factors under each of the car's four wheels. */
KERB_API void kerb_track_surface_contact(const kerb_track *track, const kerb_car *car, kerb_surface_contact *contact,
                                         kerb_surface_type types[KERB_WHEEL_COUNT]);

#ifdef __cplusplus
}
#endif

#endif
