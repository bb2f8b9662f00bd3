/* SPDX-License-Identifier: MIT */
/* A racing line: the track's line moved within its widths to the least
 * curvature, by projected Gauss-Seidel sweeps on the lateral offsets, coarse
 * levels first so the long bends settle in a few sweeps. */
#include <math.h>
#include <string.h>

#include "kerb/kerb_track.h"
#include "kerb_internal.h"
#include "kerb_math.h"

/* Strides of the levels, coarsest first (every 32nd point, then every 16th, ...). */
#define RACING_LINE_COARSEST_STRIDE 32
/* A level needs this many points to describe a closed line. */
#define RACING_LINE_MIN_LEVEL_POINTS 6
/* Sweeps at each level, and the over-relaxation of each update. */
#define RACING_LINE_SWEEPS 400
#define RACING_LINE_RELAXATION 1.6

/* The working state. The out track's derived line fields are overwritten by
 * kerb_track_line_update() at the end, so they hold the normals and offsets
 * meanwhile and the optimiser needs no storage of its own. */
typedef struct band {
    const kerb_track_line_point *points; /* the input line's points and widths */
    const double *distance;              /* the input line's distance at each point (m) */
    double length;                       /* the input line's length (m) */
    double *normal_x, *normal_y;         /* the input line's left normal at each point */
    double *offset;                      /* each point's offset along it (m, positive left) */
    double clearance;                    /* kept from either edge (m) */
    int n;
} band;

/* The offsets point i may take (m): its widths less the clearance, or the
 * middle of the track where it is narrower than twice the clearance. */
static void offset_range(const band *b, int i, double *lowest, double *highest) {
    const double left = b->points[i].width_left, right = b->points[i].width_right;
    *lowest = b->clearance - right;
    *highest = left - b->clearance;
    if (*lowest > *highest) *lowest = *highest = 0.5 * (left - right);
}

static double clamp_offset(const band *b, int i, double offset) {
    double lowest, highest;
    offset_range(b, i, &lowest, &highest);
    return kerb_clamp(offset, lowest, highest);
}

static kerb_vec2 band_point(const band *b, int i) {
    const kerb_vec2 p = b->points[i].position;
    return (kerb_vec2){p.x + b->offset[i] * b->normal_x[i], p.y + b->offset[i] * b->normal_y[i]};
}

/* The distance along the input line from point i to a later point j (m);
 * j at or before i wraps round the start. */
static double spacing(const band *b, int i, int j) {
    const double d = b->distance[j] - b->distance[i];
    return j > i ? d : d + b->length;
}

/* A level: every stride-th point of the line, count of them. */
typedef struct level {
    int stride, count;
} level;

static int level_point(level v, int k) { return ((k % v.count + v.count) % v.count) * v.stride; }

/* The line's second derivative at a level's point k (1/m, a vector) from
 * its neighbours at unequal spacings: its squared length times weight (the
 * point's share of the length, m) sums to the integral of curvature squared
 * along the line. before, self and after are the coefficients of the
 * positions of points k - 1, k and k + 1. */
typedef struct bend {
    double x, y, weight, before, self, after;
} bend;

static bend bend_at(const band *b, level v, int k) {
    const int i = level_point(v, k - 1), j = level_point(v, k), l = level_point(v, k + 1);
    const double h0 = spacing(b, i, j), h1 = spacing(b, j, l);
    bend out;
    out.before = 2.0 / (h0 * (h0 + h1));
    out.after = 2.0 / (h1 * (h0 + h1));
    out.self = -(out.before + out.after);
    out.weight = 0.5 * (h0 + h1);
    const kerb_vec2 p = band_point(b, i), q = band_point(b, j), r = band_point(b, l);
    out.x = out.before * p.x + out.self * q.x + out.after * r.x;
    out.y = out.before * p.y + out.self * q.y + out.after * r.y;
    return out;
}

/* Sweeps a level. Each update is the exact minimum of the curvature
 * integral over that point's offset alone, over-relaxed, then clamped to its
 * range: projected Gauss-Seidel on a convex problem, so it converges, and
 * the fixed order keeps it deterministic. */
static void sweep_level(band *b, level v) {
    for (int sweep = 0; sweep < RACING_LINE_SWEEPS; ++sweep)
        for (int k = 0; k < v.count; ++k) {
            const int i = level_point(v, k);
            const bend prev = bend_at(b, v, k - 1), here = bend_at(b, v, k), next = bend_at(b, v, k + 1);
            const double nx = b->normal_x[i], ny = b->normal_y[i];
            const double gradient = prev.weight * prev.after * (nx * prev.x + ny * prev.y) +
                                    here.weight * here.self * (nx * here.x + ny * here.y) +
                                    next.weight * next.before * (nx * next.x + ny * next.y);
            const double stiffness = prev.weight * prev.after * prev.after + here.weight * here.self * here.self +
                                     next.weight * next.before * next.before;
            b->offset[i] = clamp_offset(b, i, b->offset[i] - RACING_LINE_RELAXATION * gradient / stiffness);
        }
}

/* Fills the offsets between a level's points, linearly in distance, for the
 * next finer level to start from. */
static void interpolate_level(band *b, level v) {
    for (int k = 0; k < v.count; ++k) {
        const int i = level_point(v, k), l = level_point(v, k + 1), end = l == 0 ? b->n : l;
        const double h = spacing(b, i, l);
        for (int j = i + 1; j < end; ++j) {
            const double u = spacing(b, i, j) / h;
            b->offset[j] = clamp_offset(b, j, b->offset[i] + u * (b->offset[l] - b->offset[i]));
        }
    }
}

kerb_result kerb_track_racing_line(const kerb_track *track, const kerb_car_model *model, double margin,
                                   kerb_track *out) {
    if (!track || !out) return KERB_ERROR_NULL_ARGUMENT;
    if (!track->line.valid || (model && !kerb_model_ok(model))) return KERB_ERROR_UNINITIALIZED;
    if (!isfinite(margin) || margin < 0.0) return KERB_ERROR_INVALID_INPUT;
    if (out != track) memcpy(out, track, sizeof *out);
    kerb_track_line *line = &out->line;
    const int n = line->point_count, sectors = line->sector_count;
    /* Where each sector starts: a segment of the input line and the share of it. */
    int sector_segment[KERB_TRACK_MAX_SECTORS];
    double sector_share[KERB_TRACK_MAX_SECTORS];
    for (int s = 0; s < sectors; ++s) {
        kerb_vec2 unused;
        const int seg = kerb_track_line_point_at(line, line->sector_start[s], &unused, NULL, NULL);
        sector_segment[s] = seg < 0 ? 0 : seg;
        sector_share[s] =
            (line->sector_start[s] - line->distance[sector_segment[s]]) / line->arc_length[sector_segment[s]];
    }
    band b;
    b.points = line->points;
    b.distance = line->distance;
    b.length = line->length;
    b.normal_x = line->curvature;
    b.normal_y = line->half_turn;
    b.offset = line->arc_length;
    b.clearance = margin + (model ? 0.5 * model->def.body.width : 0.0);
    b.n = n;
    for (int i = 0; i < n; ++i) {
        const double h = line->heading[i];
        b.normal_x[i] = -sin(h);
        b.normal_y[i] = cos(h);
        b.offset[i] = clamp_offset(&b, i, 0.0);
    }
    for (int stride = RACING_LINE_COARSEST_STRIDE; stride >= 1; stride /= 2) {
        const level v = {stride, (n + stride - 1) / stride};
        if (v.count < RACING_LINE_MIN_LEVEL_POINTS && stride > 1) continue;
        sweep_level(&b, v);
        if (stride > 1) interpolate_level(&b, v);
    }
    for (int i = 0; i < n; ++i) {
        kerb_track_line_point *p = &line->points[i];
        const double o = b.offset[i];
        p->position = band_point(&b, i);
        p->width_left = kerb_max(p->width_left - o, 0.0);
        p->width_right = kerb_max(p->width_right + o, 0.0);
    }
    /* The new distances first, with one sector, then the sectors where they were. */
    line->sector_count = 1;
    line->sector_start[0] = 0.0;
    const kerb_result r = kerb_track_line_update(line);
    if (r != KERB_OK) return r;
    for (int s = 1; s < sectors; ++s)
        line->sector_start[s] =
            line->distance[sector_segment[s]] + sector_share[s] * line->arc_length[sector_segment[s]];
    line->sector_count = sectors;
    return kerb_track_line_update(line);
}
