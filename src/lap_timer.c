/* SPDX-License-Identifier: MIT */
/* Lap and sector timing on the track's line, and race order. */
#include <math.h>

#include "kerb/kerb_track.h"

kerb_lap_timer_def kerb_default_lap_timer_def(void) {
    kerb_lap_timer_def def;
    def.track_limits = 1;
    def.crossing_margin = 10.0;
    return def;
}

static int line_ok(const kerb_track *track) {
    return track->line.valid && track->line.point_count >= 3 && track->line.point_count <= KERB_TRACK_MAX_LINE_POINTS &&
           track->line.sector_count >= 1 && track->line.sector_count <= KERB_TRACK_MAX_SECTORS &&
           track->line.length > 0.0;
}

kerb_result kerb_lap_timer_init(kerb_lap_timer *timer, const kerb_lap_timer_def *def, const kerb_track *track,
                                kerb_vec2 position, double time) {
    if (!timer || !track) return KERB_ERROR_NULL_ARGUMENT;
    if (!line_ok(track)) return KERB_ERROR_UNINITIALIZED;
    const kerb_lap_timer_def d = def ? *def : kerb_default_lap_timer_def();
    if (!isfinite(time) || !(d.crossing_margin >= 0.0)) return KERB_ERROR_INVALID_INPUT;
    int hint = -1;
    kerb_line_progress p;
    const kerb_result r = kerb_track_progress(track, position, &hint, &p);
    if (r != KERB_OK) return r;
    kerb_lap_timer t = {0};
    t.def = d;
    t.hint = hint;
    t.distance = p.distance;
    t.offset = p.offset;
    t.time = time;
    t.current_lap_valid = 1;
    *timer = t;
    return KERB_OK;
}

/* A forward crossing of sector k's start at time at. */
static void cross_forward(kerb_lap_timer *t, int k, int sectors, double at) {
    if (k != t->next_sector) return;
    if (k == 0) {
        if (t->lap_running) {
            t->crossed_at[sectors] = at; /* the lap's end, for the last split */
            t->last_lap = at - t->crossed_at[0];
            t->last_lap_valid = t->current_lap_valid;
            for (int s = 0; s < sectors; ++s) t->last_sectors[s] = t->crossed_at[s + 1] - t->crossed_at[s];
            if (t->last_lap_valid) {
                if (t->best_lap == 0.0 || t->last_lap < t->best_lap) t->best_lap = t->last_lap;
                for (int s = 0; s < sectors; ++s)
                    if (t->best_sectors[s] == 0.0 || t->last_sectors[s] < t->best_sectors[s])
                        t->best_sectors[s] = t->last_sectors[s];
            }
            t->laps++;
            t->last_line_time = at;
        }
        t->lap_running = 1;
        t->current_lap_valid = 1;
    }
    t->crossed_at[k] = at;
    t->next_sector = k + 1 < sectors ? k + 1 : 0;
}

/* A backward crossing of sector k's start: only the last one passed is
 * taken back; back over the start/finish, the lap is not running. */
static void cross_backward(kerb_lap_timer *t, int k, int sectors) {
    if (!t->lap_running) return;
    const int last_passed = t->next_sector == 0 ? sectors - 1 : t->next_sector - 1;
    if (k != last_passed) return;
    t->next_sector = k;
    if (k == 0) t->lap_running = 0;
}

kerb_result kerb_lap_timer_update(kerb_lap_timer *timer, const kerb_track *track, const kerb_line_progress *progress,
                                  int all_wheels_off, double time) {
    if (!timer || !track || !progress) return KERB_ERROR_NULL_ARGUMENT;
    if (!line_ok(track)) return KERB_ERROR_UNINITIALIZED;
    if (!isfinite(time) || time < timer->time || !isfinite(progress->distance) || !isfinite(progress->offset))
        return KERB_ERROR_INVALID_INPUT;
    const kerb_track_line *line = &track->line;
    const int sectors = line->sector_count;
    const double length = line->length, dt = time - timer->time;
    double ds = progress->distance - timer->distance;
    if (ds > 0.5 * length) ds -= length;
    if (ds < -0.5 * length) ds += length;
    /* The sector starts passed in this step, in the order they were met:
     * how far along the step each lies (m). */
    double ahead[KERB_TRACK_MAX_SECTORS];
    int which[KERB_TRACK_MAX_SECTORS], count = 0;
    for (int k = 0; k < sectors && ds != 0.0; ++k) {
        double a;
        if (ds > 0.0) {
            a = line->sector_start[k] - timer->distance; /* in (0, length] ahead */
            if (a <= 0.0) a += length;
            if (!(a <= ds)) continue;
        } else {
            a = timer->distance - line->sector_start[k]; /* in [0, length) behind */
            if (a < 0.0) a += length;
            if (!(a < -ds)) continue;
        }
        int at = count++;
        while (at > 0 && ahead[at - 1] > a) {
            ahead[at] = ahead[at - 1];
            which[at] = which[at - 1];
            --at;
        }
        ahead[at] = a;
        which[at] = k;
    }
    for (int c = 0; c < count; ++c) {
        const double share = ahead[c] / fabs(ds);
        const double offset = timer->offset + (progress->offset - timer->offset) * share;
        const double margin = timer->def.crossing_margin;
        if (offset > progress->width_left + margin || -offset > progress->width_right + margin) continue;
        if (ds > 0.0)
            cross_forward(timer, which[c], sectors, timer->time + dt * share);
        else
            cross_backward(timer, which[c], sectors);
    }
    if (all_wheels_off) {
        timer->off_track_time += dt;
        if (timer->def.track_limits && timer->lap_running) timer->current_lap_valid = 0;
    }
    timer->wheels_off = all_wheels_off != 0;
    timer->distance = progress->distance;
    timer->offset = progress->offset;
    timer->hint = progress->segment;
    timer->time = time;
    return KERB_OK;
}

kerb_result kerb_lap_timer_update_car(kerb_lap_timer *timer, const kerb_track *track, const kerb_car *car, double time,
                                      kerb_line_progress *progress) {
    if (!timer || !track || !car) return KERB_ERROR_NULL_ARGUMENT;
    int hint = timer->hint;
    kerb_line_progress p;
    kerb_result r = kerb_track_progress(track, car->body.position, &hint, &p);
    if (r != KERB_OK) return r;
    int off = 1;
    for (int w = 0; w < KERB_WHEEL_COUNT && off; ++w) {
        int wheel_hint = hint;
        kerb_line_progress q;
        r = kerb_track_progress(track, kerb_car_wheel_position(car, w), &wheel_hint, &q);
        if (r != KERB_OK) return r;
        if (q.on_track) off = 0;
    }
    r = kerb_lap_timer_update(timer, track, &p, off, time);
    if (r == KERB_OK && progress) *progress = p;
    return r;
}

double kerb_lap_timer_current_lap(const kerb_lap_timer *timer) {
    if (!timer || !timer->lap_running) return 0.0;
    return timer->time - timer->crossed_at[0];
}

double kerb_lap_timer_race_distance(const kerb_lap_timer *timer, const kerb_track *track) {
    if (!timer || !track) return 0.0;
    const double length = track->line.length;
    return (double)timer->laps * length + (timer->lap_running ? timer->distance : timer->distance - length);
}

/* Whether timer a is ahead of timer b. */
static int ahead_of(const kerb_lap_timer *a, const kerb_lap_timer *b, const kerb_track *track) {
    if (a->laps != b->laps) return a->laps > b->laps;
    const double da = kerb_lap_timer_race_distance(a, track), db = kerb_lap_timer_race_distance(b, track);
    if (da != db) return da > db;
    return a->last_line_time < b->last_line_time;
}

kerb_result kerb_race_order(const kerb_lap_timer *timers, int count, const kerb_track *track, int *order) {
    if (!track || (count > 0 && (!timers || !order))) return KERB_ERROR_NULL_ARGUMENT;
    if (count < 0) return KERB_ERROR_INVALID_INPUT;
    /* Insertion sort: stable, so equal cars keep their index order. */
    for (int i = 0; i < count; ++i) {
        int at = i;
        while (at > 0 && ahead_of(&timers[i], &timers[order[at - 1]], track)) {
            order[at] = order[at - 1];
            --at;
        }
        order[at] = i;
    }
    return KERB_OK;
}
