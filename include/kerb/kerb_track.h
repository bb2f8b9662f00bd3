/* SPDX-License-Identifier: MIT */
/*
 * kerb tracks: walls, surface zones, a start grid and a line, as plain data.
 *
 * A track is caller-owned fixed-size storage (no allocation). kerb_io reads
 * one from a file; kerb_box2d turns its walls into Box2D chains; the surface
 * lookup here works with either integrator. The line (a closed curve with
 * the track's width either side, the start/finish at distance 0 and
 * sectors by distance) gives every point its progress along the track.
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
/** Points of a track's line. */
#define KERB_TRACK_MAX_LINE_POINTS 2048
/** Sectors of a lap. */
#define KERB_TRACK_MAX_SECTORS 16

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

/** A point of the track's line, with the track's width either side of it,
 *  facing along the line. */
typedef struct kerb_track_line_point {
    kerb_vec2 position; /**< (m) */
    double width_left;  /**< from the line to the track's left edge (m, >= 0) */
    double width_right; /**< from the line to the track's right edge (m, >= 0) */
} kerb_track_line_point;

/** The track's line: a closed curve through its points in driving order,
 *  the start/finish at the first point (distance 0). Between two points it
 *  is a circular arc whose curvature is the mean of the curvatures of the
 *  circles through each end point and its two neighbours: points sampled
 *  on a circle give that circle exactly, on a straight a straight. */
typedef struct kerb_track_line {
    kerb_track_line_point points[KERB_TRACK_MAX_LINE_POINTS];
    int point_count; /**< 0: the track has no line; else at least 3 */
    /** Distance along the line at which each sector starts (m), strictly
     *  increasing from sector_start[0] = 0, all below the line's length. */
    double sector_start[KERB_TRACK_MAX_SECTORS];
    int sector_count; /**< at least 1 when the line is valid */
    /* Filled by kerb_track_line_update(), for the segment from point i to
     * point i + 1 (the last one back to point 0): */
    double distance[KERB_TRACK_MAX_LINE_POINTS];   /**< distance along the line at point i (m) */
    double arc_length[KERB_TRACK_MAX_LINE_POINTS]; /**< length of segment i (m) */
    double curvature[KERB_TRACK_MAX_LINE_POINTS];  /**< curvature of segment i (1/m, positive turning left) */
    double heading[KERB_TRACK_MAX_LINE_POINTS];    /**< the line's heading where segment i starts (rad) */
    double half_turn[KERB_TRACK_MAX_LINE_POINTS];  /**< half the turn of segment i (rad, signed) */
    double length;                                 /**< the whole line's length (m) */
    int valid;                                     /**< set by kerb_track_line_update() when the line is usable */
} kerb_track_line;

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
    /** The line; point_count 0 if the track has none. */
    kerb_track_line line;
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

/* ------------------------------------------------------------------------ */
/* Progress along the line                                                  */
/* ------------------------------------------------------------------------ */

/** Segments either side of the hint that kerb_track_progress() searches. */
#define KERB_TRACK_PROGRESS_WINDOW 8

/** Where a point is relative to the track's line. */
typedef struct kerb_line_progress {
    double distance;    /**< along the line from the start/finish, in [0, length) (m) */
    double offset;      /**< signed distance from the line, positive to its left (m) */
    double heading;     /**< the line's heading there (rad, in (-pi, pi]) */
    double curvature;   /**< the line's curvature there (1/m, positive turning left) */
    double width_left;  /**< the track's width left of the line there (m) */
    double width_right; /**< the track's width right of the line there (m) */
    int on_track;       /**< 1 if -width_right <= offset <= width_left */
    int segment;        /**< the segment the point projects onto */
    int sector;         /**< the sector that distance lies in */
} kerb_line_progress;

/** Checks the line's points and sectors and fills its derived fields
 *  (distances, arc lengths, curvatures, headings, length), setting valid;
 *  kerb_io does this for tracks it reads. Returns KERB_ERROR_NULL_ARGUMENT
 *  for NULL, KERB_ERROR_INVALID_STATE (valid cleared) for fewer than 3 or
 *  more than KERB_TRACK_MAX_LINE_POINTS points, a coordinate or width that
 *  is not finite, a negative width, two consecutive points closer than
 *  1 mm, or sectors out of order, not starting at 0 or past the length; no
 *  sectors given means one. */
KERB_API kerb_result kerb_track_line_update(kerb_track_line *line);

/** Projects a world point (m) onto the track's line. *hint is the segment
 *  of the last call for the same car (or -1): the call then costs the same
 *  whatever the line, searching KERB_TRACK_PROGRESS_WINDOW segments either
 *  side of it, so the point may move that many segments between calls (a
 *  point further along the line is caught up with over the following
 *  calls; after a jump, pass -1). A hint out of range searches the whole
 *  line once. The nearest point of the searched arcs
 *  wins, so the result is right across the start/finish, off the track and
 *  driving backwards. Updates *hint; returns KERB_ERROR_NULL_ARGUMENT for
 *  NULL pointers, KERB_ERROR_UNINITIALIZED if the line is not valid,
 *  KERB_ERROR_INVALID_INPUT for a point that is not finite (*out and *hint
 *  untouched on failure). */
KERB_API kerb_result kerb_track_progress(const kerb_track *track, kerb_vec2 point, int *hint, kerb_line_progress *out);

/** The point of the line at a distance along it (m, taken modulo the
 *  length, negative counting back from the start/finish), with its heading
 *  (rad) and curvature (1/m); heading and curvature may be NULL. Returns
 *  the segment (-1, outputs untouched, if the line is not valid or the
 *  distance not finite). Costs a binary search over the segments. */
KERB_API int kerb_track_line_point_at(const kerb_track_line *line, double distance, kerb_vec2 *point, double *heading,
                                      double *curvature);

/** The sector a distance along the line (m, in [0, length)) lies in. */
KERB_API int kerb_track_sector_at(const kerb_track_line *line, double distance);

/* ------------------------------------------------------------------------ */
/* Racing line                                                              */
/* ------------------------------------------------------------------------ */

/** Fills *out with a copy of the track whose line is a racing line: each
 *  point moved along the input line's normal there, within its widths less
 *  a clearance, to make least the integral of the squared second
 *  derivative of its position by the input line's distance: the curvature
 *  squared where the line is not stretched, so a minimum-curvature line
 *  (wide into a corner, the apex, wide out). Measured by the input's
 *  distance, a smaller circle bends less: a bend of constant radius is
 *  taken on its inside.
 *  The clearance is margin (m, >= 0) plus half the model's width, or margin
 *  alone for a NULL model. The widths are changed so the track's edges stay
 *  where they were; where the track is narrower than twice the clearance
 *  the point goes to its middle. The start/finish stays at point 0 (moved
 *  sideways with it) and each sector starts at the same place along the
 *  track, at its new distance. The walls, zones and grid are copied as
 *  they are, so a driver initialised with *out drives the racing line.
 *  Deterministic (a fixed number of sweeps, coarse to fine); costs a few
 *  milliseconds for the bundled tracks and allocates nothing. out may be
 *  the track itself. Returns KERB_ERROR_NULL_ARGUMENT, KERB_ERROR_UNINITIALIZED
 *  (no valid line, or a model never initialised), KERB_ERROR_INVALID_INPUT
 *  (margin negative or not finite; *out untouched) or, should the moved
 *  points come within 1 mm of each other, KERB_ERROR_INVALID_STATE with
 *  out's line not valid. */
KERB_API kerb_result kerb_track_racing_line(const kerb_track *track, const kerb_car_model *model, double margin,
                                            kerb_track *out);

/* ------------------------------------------------------------------------ */
/* Lap and sector timing                                                    */
/* ------------------------------------------------------------------------ */

/** How a lap timer judges laps. */
typedef struct kerb_lap_timer_def {
    /** 1: a lap is invalid (it counts, but is never a best lap) once all
     *  four wheels have been off the track at the same time during it. */
    int track_limits;
    /** A sector's start counts only when crossed within the track's width
     *  plus this margin either side (m, >= 0): a car cutting across the
     *  infield far from the line passes nothing. */
    double crossing_margin;
} kerb_lap_timer_def;

/** Track limits on, a 10 m crossing margin. */
KERB_API kerb_lap_timer_def kerb_default_lap_timer_def(void);

/** One car's laps and sectors. A lap counts only when the car has crossed
 *  every sector's start in order and then the start/finish, each forwards:
 *  reversing back over a sector's start takes that sector back (crossing it
 *  again counts it once), and a sector missed leaves the lap running until
 *  the car has passed it. The first forward crossing of the start/finish
 *  starts lap 1, so cars start behind it. Crossing times are interpolated
 *  within the step, linearly in the distance along the line. Times in s,
 *  0 where there is none yet. */
typedef struct kerb_lap_timer {
    kerb_lap_timer_def def;
    int hint;              /**< the car's segment of the line, for kerb_track_progress() */
    double distance;       /**< the car's distance along the line at the last update (m) */
    double offset;         /**< and its offset from the line (m) */
    double time;           /**< time of the last update */
    int next_sector;       /**< the sector whose start the car must cross next */
    int lap_running;       /**< 1 once the car has crossed the start/finish into a lap */
    int laps;              /**< laps completed */
    int current_lap_valid; /**< 0 once the running lap broke the track limits */
    /** When the running lap crossed each sector's start ([0]: the lap's
     *  start); [sector_count]: when the last lap ended. */
    double crossed_at[KERB_TRACK_MAX_SECTORS + 1];
    double last_lap;                             /**< the last completed lap's time */
    int last_lap_valid;                          /**< whether it kept the track limits */
    double last_sectors[KERB_TRACK_MAX_SECTORS]; /**< its sector times */
    double best_lap;                             /**< the best valid lap's time */
    double best_sectors[KERB_TRACK_MAX_SECTORS]; /**< the best time of each sector over valid laps */
    double last_line_time;                       /**< when the last lap was completed */
    double off_track_time;                       /**< time spent with all four wheels off the track */
    int wheels_off;                              /**< 1 if all four wheels were off the track at the last update */
} kerb_lap_timer;

/** Starts timing a car at a world position (its centre of mass, m) at a
 *  time (s). def NULL means kerb_default_lap_timer_def(). Returns
 *  KERB_ERROR_NULL_ARGUMENT, KERB_ERROR_UNINITIALIZED (the track has no
 *  valid line) or KERB_ERROR_INVALID_INPUT (a position or time not finite,
 *  a negative margin); *timer is untouched on failure. */
KERB_API kerb_result kerb_lap_timer_init(kerb_lap_timer *timer, const kerb_lap_timer_def *def, const kerb_track *track,
                                         kerb_vec2 position, double time);

/** Advances the timer to a time (s, not before the last update) with the
 *  car's progress then and whether all four of its wheels are off the
 *  track. Returns KERB_ERROR_NULL_ARGUMENT, KERB_ERROR_UNINITIALIZED or
 *  KERB_ERROR_INVALID_INPUT (time not finite or earlier, progress not
 *  finite), the timer untouched. */
KERB_API kerb_result kerb_lap_timer_update(kerb_lap_timer *timer, const kerb_track *track,
                                           const kerb_line_progress *progress, int all_wheels_off, double time);

/** kerb_lap_timer_update() for a car after its step at a time (s): its
 *  progress from its centre of mass, its wheels (kerb_car_wheel_position())
 *  off the track when outside the line's width. progress (may be NULL)
 *  receives the car's progress. */
KERB_API kerb_result kerb_lap_timer_update_car(kerb_lap_timer *timer, const kerb_track *track, const kerb_car *car,
                                               double time, kerb_line_progress *progress);

/** The running lap's time so far at the timer's last update (0 before lap 1). */
KERB_API double kerb_lap_timer_current_lap(const kerb_lap_timer *timer);

/** The distance the car has covered in the race (m): laps completed times
 *  the line's length, plus the distance into the running lap (before the
 *  first crossing of the start/finish, negative: the distance to it). */
KERB_API double kerb_lap_timer_race_distance(const kerb_lap_timer *timer, const kerb_track *track);

/** Race order: fills order[0..count) with the indices of timers, leader
 *  first: more laps first, then the greater race distance, then the earlier
 *  last lap completion, then the lower index. Returns
 *  KERB_ERROR_NULL_ARGUMENT or KERB_ERROR_INVALID_INPUT (count < 0). */
KERB_API kerb_result kerb_race_order(const kerb_lap_timer *timers, int count, const kerb_track *track, int *order);

#ifdef __cplusplus
}
#endif

#endif
