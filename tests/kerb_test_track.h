/* SPDX-License-Identifier: MIT */
/* Tracks with a line for the race tests: a circle and a stadium (two
 * straights joined by half circles), built point by point. */
#ifndef KERB_TEST_TRACK_H
#define KERB_TEST_TRACK_H

#include "kerb_test.h"
#include "kerb/kerb_track.h"

/* A line of n points on a circle of radius r about centre, anticlockwise
 * from the circle's lowest point (heading 0 there), widths w either side. */
static inline void kt_circle_line(kerb_track *t, kerb_vec2 centre, double r, int n, double w) {
    memset(&t->line, 0, sizeof t->line);
    for (int i = 0; i < n; ++i) {
        const double a = -KT_PI / 2.0 + 2.0 * KT_PI * i / n;
        kerb_track_line_point *p = &t->line.points[i];
        p->position.x = centre.x + r * cos(a);
        p->position.y = centre.y + r * sin(a);
        p->width_left = p->width_right = w;
    }
    t->line.point_count = n;
    assert_int_equal(kerb_track_line_update(&t->line), KERB_OK);
}

/* A stadium: the start straight along y = 0 from x = 0 to `straight` (m),
 * driven east, half circles of radius r at each end, points every `step`
 * metres on the straights and every `step` metres of arc on the bends,
 * widths w either side, and the given sector starts (m). */
static inline void kt_stadium_line(kerb_track *t, double straight, double r, double step, double w,
                                   const double *sectors, int sector_count) {
    memset(&t->line, 0, sizeof t->line);
    int n = 0;
    const int along = (int)ceil(straight / step), around = (int)ceil(KT_PI * r / step);
    for (int side = 0; side < 2; ++side) {
        for (int i = 0; i < along; ++i) {
            const double x = straight * i / along;
            t->line.points[n].position.x = side == 0 ? x : straight - x;
            t->line.points[n].position.y = side == 0 ? 0.0 : 2.0 * r;
            ++n;
        }
        for (int i = 0; i < around; ++i) {
            const double a = -KT_PI / 2.0 + KT_PI * i / around + (side == 0 ? 0.0 : KT_PI);
            t->line.points[n].position.x = (side == 0 ? straight : 0.0) + r * cos(a);
            t->line.points[n].position.y = r + r * sin(a);
            ++n;
        }
    }
    for (int i = 0; i < n; ++i) t->line.points[i].width_left = t->line.points[i].width_right = w;
    t->line.point_count = n;
    for (int s = 0; s < sector_count; ++s) t->line.sector_start[s] = sectors[s];
    t->line.sector_count = sector_count;
    assert_int_equal(kerb_track_line_update(&t->line), KERB_OK);
}

#endif
