/* SPDX-License-Identifier: MIT */
/* The track's line: arcs between its points, and progress along it. */
#include <math.h>

#include "kerb/kerb_track.h"
#include "kerb_math.h"

#define KERB_LINE_PI 3.14159265358979323846
/* Consecutive line points closer than this are refused (m). */
#define KERB_LINE_MIN_CHORD 1e-3

static int next_index(int i, int n) { return i + 1 < n ? i + 1 : 0; }

/* Curvature of the circle through a, b and c (1/m, positive turning left);
 * 0 where they fold back onto themselves. */
static double circle_curvature(kerb_vec2 a, kerb_vec2 b, kerb_vec2 c) {
    const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y, wx = c.x - a.x, wy = c.y - a.y;
    const double product = sqrt(ux * ux + uy * uy) * sqrt(vx * vx + vy * vy) * sqrt(wx * wx + wy * wy);
    if (!(product > 0.0)) return 0.0;
    return 2.0 * (ux * vy - uy * vx) / product;
}

/* asin(x) / x, with its series near 0 where the quotient loses digits. */
static double asin_over_x(double x, double asin_x) {
    if (fabs(x) < 1e-3) {
        const double z = x * x;
        return 1.0 + z * (1.0 / 6.0 + z * (3.0 / 40.0 + z * (5.0 / 112.0)));
    }
    return asin_x / x;
}

static double wrap_angle(double a) {
    while (a > KERB_LINE_PI) a -= 2.0 * KERB_LINE_PI;
    while (a <= -KERB_LINE_PI) a += 2.0 * KERB_LINE_PI;
    return a;
}

kerb_result kerb_track_line_update(kerb_track_line *line) {
    if (!line) return KERB_ERROR_NULL_ARGUMENT;
    line->valid = 0;
    const int n = line->point_count;
    if (n < 3 || n > KERB_TRACK_MAX_LINE_POINTS) return KERB_ERROR_INVALID_STATE;
    for (int i = 0; i < n; ++i) {
        const kerb_track_line_point *p = &line->points[i], *q = &line->points[next_index(i, n)];
        if (!isfinite(p->position.x) || !isfinite(p->position.y) || !isfinite(p->width_left) ||
            !isfinite(p->width_right) || p->width_left < 0.0 || p->width_right < 0.0)
            return KERB_ERROR_INVALID_STATE;
        const double dx = q->position.x - p->position.x, dy = q->position.y - p->position.y;
        if (!(sqrt(dx * dx + dy * dy) >= KERB_LINE_MIN_CHORD)) return KERB_ERROR_INVALID_STATE;
    }
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
        const int prev = i == 0 ? n - 1 : i - 1, j = next_index(i, n), after = next_index(j, n);
        const kerb_vec2 a = line->points[prev].position, b = line->points[i].position, c = line->points[j].position,
                        d = line->points[after].position;
        const double kappa = 0.5 * (circle_curvature(a, b, c) + circle_curvature(b, c, d));
        const double dx = c.x - b.x, dy = c.y - b.y, chord = sqrt(dx * dx + dy * dy);
        /* An arc over the chord turns at most half a circle. */
        double x = 0.5 * kappa * chord;
        if (x > 1.0) x = 1.0;
        if (x < -1.0) x = -1.0;
        const double half_turn = kerb_atan2(x, sqrt(1.0 - x * x));
        line->curvature[i] = 2.0 * x / chord;
        line->half_turn[i] = half_turn;
        line->arc_length[i] = chord * asin_over_x(x, half_turn);
        line->heading[i] = wrap_angle(kerb_atan2(dy, dx) - half_turn);
        line->distance[i] = total;
        total += line->arc_length[i];
    }
    line->length = total;
    if (line->sector_count == 0) {
        line->sector_count = 1;
        line->sector_start[0] = 0.0;
    }
    if (line->sector_count < 0 || line->sector_count > KERB_TRACK_MAX_SECTORS || line->sector_start[0] != 0.0)
        return KERB_ERROR_INVALID_STATE;
    for (int s = 1; s < line->sector_count; ++s)
        if (!(line->sector_start[s] > line->sector_start[s - 1]) || !(line->sector_start[s] < total))
            return KERB_ERROR_INVALID_STATE;
    line->valid = 1;
    return KERB_OK;
}

int kerb_track_sector_at(const kerb_track_line *line, double distance) {
    if (!line) return 0;
    int sector = 0;
    for (int s = 1; s < line->sector_count && s < KERB_TRACK_MAX_SECTORS; ++s)
        if (distance >= line->sector_start[s]) sector = s;
    return sector;
}

/* The nearest point of segment i to p: its distance along the segment (m),
 * the signed offset (m, positive left) and the squared distance (m^2). The
 * arc is handled in its chord's frame through quantities that stay finite
 * as the curvature goes to zero, so a straight needs no special case. */
typedef struct segment_hit {
    double along, offset, distance_sq;
} segment_hit;

static segment_hit project_on_segment(const kerb_track_line *line, int i, kerb_vec2 p) {
    const int n = line->point_count, j = next_index(i, n);
    const kerb_vec2 a = line->points[i].position, b = line->points[j].position;
    const double dx = b.x - a.x, dy = b.y - a.y, chord = sqrt(dx * dx + dy * dy);
    const double ex = dx / chord, ey = dy / chord, vx = p.x - a.x, vy = p.y - a.y;
    const double k = line->curvature[i], ak = fabs(k), length = line->arc_length[i];
    /* Along the chord from its midpoint, and to the left of it. */
    const double u = ex * vx + ey * vy - 0.5 * chord, w = ex * vy - ey * vx;
    const double x = 0.5 * k * chord, cos_half = sqrt(1.0 - x * x);
    /* (u, cos_half/|k| - sign(k) w) is p from the arc's centre, here times |k|. */
    const double big_u = u * ak, big_w = cos_half - k * w;
    const double rho_k = sqrt(big_u * big_u + big_w * big_w);
    /* Radius minus p's distance from the centre, written without the radius. */
    const double offset = (k * (0.25 * chord * chord - u * u - w * w) + 2.0 * w * cos_half) / (1.0 + rho_k);
    double from_mid;
    if (big_w > 0.0) {
        const double t = big_u / big_w;
        if (fabs(t) < 1e-4) {
            const double z = t * t;
            from_mid = u / big_w * (1.0 - z * (1.0 / 3.0 - z * 0.2));
        } else
            from_mid = kerb_atan(t) / ak;
    } else
        from_mid = kerb_atan2(big_u, big_w) / ak;
    segment_hit hit;
    hit.along = 0.5 * length + from_mid;
    if (hit.along >= 0.0 && hit.along <= length) {
        hit.offset = offset;
        hit.distance_sq = offset * offset;
        return hit;
    }
    /* Past an end: the end point is the nearest. */
    const kerb_vec2 end = hit.along < 0.0 ? a : b;
    hit.along = hit.along < 0.0 ? 0.0 : length;
    const double qx = p.x - end.x, qy = p.y - end.y;
    hit.distance_sq = qx * qx + qy * qy;
    hit.offset = copysign(sqrt(hit.distance_sq), offset);
    return hit;
}

/* Whether segment i cannot come nearer p than best_distance (m): an arc of
 * at most half a circle lies within half its chord, and so within half its
 * length, of the chord's middle. */
static int segment_too_far(const kerb_track_line *line, int i, kerb_vec2 p, double best_distance) {
    const kerb_vec2 a = line->points[i].position, b = line->points[next_index(i, line->point_count)].position;
    const double mx = 0.5 * (a.x + b.x) - p.x, my = 0.5 * (a.y + b.y) - p.y;
    /* Slack for rounding, so a segment that might tie is never skipped. */
    const double reach = 0.5 * line->arc_length[i] + best_distance + 1e-9;
    return mx * mx + my * my > reach * reach;
}

kerb_result kerb_track_progress(const kerb_track *track, kerb_vec2 point, int *hint, kerb_line_progress *out) {
    if (!track || !hint || !out) return KERB_ERROR_NULL_ARGUMENT;
    const kerb_track_line *line = &track->line;
    if (!line->valid || line->point_count < 3 || line->point_count > KERB_TRACK_MAX_LINE_POINTS)
        return KERB_ERROR_UNINITIALIZED;
    if (!isfinite(point.x) || !isfinite(point.y)) return KERB_ERROR_INVALID_INPUT;
    const int n = line->point_count;
    int best = -1;
    segment_hit best_hit = {0.0, 0.0, 0.0};
    double best_distance = 0.0;
    if (*hint >= 0 && *hint < n) {
        /* Outward from the hint, which wins ties. */
        const int count = n < 2 * KERB_TRACK_PROGRESS_WINDOW + 1 ? n : 2 * KERB_TRACK_PROGRESS_WINDOW + 1;
        for (int c = 0; c < count; ++c) {
            const int step = (c + 1) / 2, signed_step = c % 2 ? step : -step;
            int i = (*hint + signed_step) % n;
            if (i < 0) i += n;
            if (best >= 0 && segment_too_far(line, i, point, best_distance)) continue;
            const segment_hit hit = project_on_segment(line, i, point);
            if (best < 0 || hit.distance_sq < best_hit.distance_sq) {
                best = i;
                best_hit = hit;
                best_distance = sqrt(hit.distance_sq);
            }
        }
    } else
        for (int i = 0; i < n; ++i) {
            if (best >= 0 && segment_too_far(line, i, point, best_distance)) continue;
            const segment_hit hit = project_on_segment(line, i, point);
            if (best < 0 || hit.distance_sq < best_hit.distance_sq) {
                best = i;
                best_hit = hit;
                best_distance = sqrt(hit.distance_sq);
            }
        }
    const int j = next_index(best, n);
    const double share = line->arc_length[best] > 0.0 ? best_hit.along / line->arc_length[best] : 0.0;
    const kerb_track_line_point *a = &line->points[best], *b = &line->points[j];
    kerb_line_progress p;
    p.distance = line->distance[best] + best_hit.along;
    if (p.distance >= line->length) p.distance -= line->length;
    p.offset = best_hit.offset;
    p.heading = wrap_angle(line->heading[best] + line->curvature[best] * best_hit.along);
    p.curvature = line->curvature[best];
    p.width_left = a->width_left + (b->width_left - a->width_left) * share;
    p.width_right = a->width_right + (b->width_right - a->width_right) * share;
    p.on_track = p.offset <= p.width_left && -p.offset <= p.width_right;
    p.segment = best;
    p.sector = kerb_track_sector_at(line, p.distance);
    *out = p;
    *hint = best;
    return KERB_OK;
}

int kerb_track_line_point_at(const kerb_track_line *line, double distance, kerb_vec2 *point, double *heading,
                             double *curvature) {
    if (!line || !point || !line->valid || !isfinite(distance) || line->point_count < 3 ||
        line->point_count > KERB_TRACK_MAX_LINE_POINTS)
        return -1;
    double d = fmod(distance, line->length);
    if (d < 0.0) d += line->length;
    if (d >= line->length) d = 0.0;
    /* The last segment starting at or before d. */
    int lo = 0, hi = line->point_count - 1;
    while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (line->distance[mid] <= d)
            lo = mid;
        else
            hi = mid - 1;
    }
    const double s = d - line->distance[lo], k = line->curvature[lo], turn = k * s;
    /* The arc from the segment's start, in its start tangent's frame. */
    double forward, left;
    if (fabs(turn) < 1e-4) {
        const double z = turn * turn;
        forward = s * (1.0 - z / 6.0);
        left = 0.5 * s * turn * (1.0 - z / 12.0);
    } else {
        double sn, cs, sh, ch;
        kerb_sincos(turn, &sn, &cs);
        kerb_sincos(0.5 * turn, &sh, &ch);
        forward = sn / k;
        left = 2.0 * sh * sh / k;
    }
    double sn, cs;
    kerb_sincos(line->heading[lo], &sn, &cs);
    const kerb_vec2 a = line->points[lo].position;
    point->x = a.x + cs * forward - sn * left;
    point->y = a.y + sn * forward + cs * left;
    if (heading) *heading = wrap_angle(line->heading[lo] + turn);
    if (curvature) *curvature = k;
    return lo;
}
