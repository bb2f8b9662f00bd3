/* SPDX-License-Identifier: MIT */
/* kerb-replay's HTML viewer: the page (demo/viewer.html, built into the
 * program) with the replay's data in place of its marker. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kerb/kerb_loop.h"

#include "html.h"

/* Defined in the file the build generates from viewer.html. */
extern const unsigned char replay_viewer_html[];
extern const size_t replay_viewer_html_size;

#define DATA_MARKER "@KERB_REPLAY_DATA@"
#define TWO_PI 6.283185307179586
/* Below this speed (m/s) of the car and of the tread a wheel leaves no mark:
 * slip angles of a car at rest say nothing. */
#define SKID_MIN_SPEED 1.0

/* Car colours, one per car in order (repeating after the last). */
static const char *const car_colours[] = {"#d7263d", "#1b6ef3", "#f4a300", "#8e44ad", "#00a6a6", "#ff5fa2",
                                          "#ffe119", "#6b3e26", "#f5f5f5", "#111111", "#4f9d2d", "#f58231"};

static double clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

void replay_html_sample(replay_sample *s, const kerb_car *car, const kerb_car_input *input) {
    s->heading = car->body.heading;
    s->throttle = clamp(input->throttle, 0.0, 1.0);
    s->brake = clamp(input->brake, 0.0, 1.0);
    s->steer = clamp(input->steer, -1.0, 1.0);
    s->handbrake = clamp(input->handbrake, 0.0, 1.0);
    for (int w = 0; w < KERB_WHEEL_COUNT; ++w) {
        s->wheel_steer[w] = car->wheels[w].steer_angle;
        s->wheel_rotation[w] = car->wheels[w].rotation;
        s->wheel_spin[w] = car->wheels[w].spin;
        s->slip_angle[w] = car->wheels[w].slip_angle;
    }
}

/* How far past its peak a tyre is: 0 gripping, 1 to 3 sliding more and
 * more. The slips are normalised by the axle's peaks and added as a vector,
 * as kerb's combined-slip curve does; past a length of 1 the force falls. */
static int skid_level(const kerb_car_model *m, const replay_sample *s, int w) {
    const int axle = w < 2 ? 0 : 1;
    const double radius = axle ? m->def.rear_tyre.radius : m->def.front_tyre.radius;
    if (s->speed < SKID_MIN_SPEED && fabs(s->wheel_spin[w] * radius) < SKID_MIN_SPEED) return 0;
    const double across = fabs(s->slip_angle[w]) < 1.5 ? tan(s->slip_angle[w]) / tan(m->peak_slip_angle[axle]) : 1e3;
    const double along = s->slip_ratio[w] / m->peak_slip_ratio[axle];
    const double n = sqrt(along * along + across * across);
    if (!(n > 1.0)) return 0;
    return n <= 1.5 ? 1 : (n <= 3.0 ? 2 : 3);
}

/* ---- laps ----------------------------------------------------------------- */

static int laps_keep(replay_laps *laps, double t) {
    if (laps->count == laps->capacity) {
        const size_t capacity = laps->capacity ? 2 * laps->capacity : 16;
        replay_lap_event *grown = realloc(laps->events, capacity * sizeof *grown);
        if (!grown) return -1;
        laps->events = grown;
        laps->capacity = capacity;
    }
    laps->events[laps->count].t = t;
    laps->events[laps->count].timer = laps->timer;
    ++laps->count;
    return 0;
}

int replay_laps_start(replay_laps *laps, const kerb_track *track, const kerb_car *car, double time) {
    if (!laps || !car) return -1;
    memset(laps, 0, sizeof *laps);
    if (!track || !track->line.valid) return 0;
    if (kerb_lap_timer_init(&laps->timer, NULL, track, car->body.position, time) != KERB_OK) return -1;
    laps->track = track;
    return laps_keep(laps, time);
}

int replay_laps_update(replay_laps *laps, const kerb_car *car, double time) {
    if (!laps || !car) return -1;
    if (!laps->track) return 0;
    const kerb_lap_timer before = laps->timer;
    if (kerb_lap_timer_update_car(&laps->timer, laps->track, car, time, NULL) != KERB_OK) return -1;
    const kerb_lap_timer *after = &laps->timer;
    /* The change holds from the latest crossing in the step; a lap taken
     * back or broken by the track limits, from the step's end. */
    double from = -1.0;
    for (int k = 0; k <= laps->track->line.sector_count; ++k)
        if (after->crossed_at[k] != before.crossed_at[k] && after->crossed_at[k] > from) from = after->crossed_at[k];
    const int changed = from >= 0.0 || after->laps != before.laps || after->next_sector != before.next_sector ||
                        after->lap_running != before.lap_running ||
                        after->current_lap_valid != before.current_lap_valid;
    if (!changed) return 0;
    return laps_keep(laps, from >= 0.0 ? from : time);
}

void replay_laps_free(replay_laps *laps) {
    if (!laps) return;
    free(laps->events);
    laps->events = NULL;
    laps->count = laps->capacity = 0;
}

static void json_string(FILE *f, const char *s) {
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)(s ? s : ""); *c; ++c) {
        if (*c == '"' || *c == '\\')
            fprintf(f, "\\%c", *c);
        else if (*c < 0x20 || *c == '<' || *c == '>' || *c == '&')
            fprintf(f, "\\u%04x", *c); /* also keeps "</script>" out of the page */
        else
            fputc(*c, f);
    }
    fputc('"', f);
}

/* One channel: values[k] / scale rounded to integers, differenced `order`
 * times (a smooth position's second differences are single digits), as
 * {"s":scale,"o":order,"d":[...]}. q is scratch of n longs. */
static void channel(FILE *f, const char *name, const double *values, size_t n, double scale, int order, long *q) {
    for (size_t k = 0; k < n; ++k) q[k] = lround(clamp(values[k] / scale, -1e15, 1e15));
    for (int o = 0; o < order; ++o)
        for (size_t k = n; k-- > 1;) q[k] -= q[k - 1];
    fprintf(f, ",\"%s\":{\"s\":%g,\"o\":%d,\"d\":[", name, scale, order);
    for (size_t k = 0; k < n; ++k) fprintf(f, k ? ",%ld" : "%ld", q[k]);
    fputs("]}", f);
}

static void points(FILE *f, const kerb_track *track, kerb_track_span span) {
    fputs("\"p\":[", f);
    for (int i = 0; i < span.count; ++i) {
        const kerb_vec2 p = track->points[span.first + i];
        fprintf(f, i ? ",%.2f,%.2f" : "%.2f,%.2f", p.x, p.y);
    }
    fputc(']', f);
}

static void track_json(FILE *f, const kerb_track *track) {
    if (!track) {
        fputs("null", f);
        return;
    }
    fputs("{\"name\":", f);
    json_string(f, track->name);
    fputs(",\"default\":", f);
    json_string(f, kerb_surface_name(track->default_surface));
    fputs(",\"zones\":[", f);
    for (int z = 0; z < track->zone_count; ++z) {
        fputs(z ? ",{\"s\":" : "{\"s\":", f);
        json_string(f, kerb_surface_name(track->zones[z].surface));
        fputc(',', f);
        points(f, track, track->zones[z].span);
        fputc('}', f);
    }
    fputs("],\"walls\":[", f);
    for (int w = 0; w < track->wall_count; ++w) {
        fprintf(f, "%s{\"c\":%d,", w ? "," : "", track->walls[w].closed ? 1 : 0);
        points(f, track, track->walls[w].span);
        fputc('}', f);
    }
    if (track->line.valid) {
        /* The line's points, and where each sector starts: its point,
         * heading and the track's width either side there. */
        const kerb_track_line *line = &track->line;
        fputs("],\"line\":{\"p\":[", f);
        for (int i = 0; i < line->point_count; ++i)
            fprintf(f, i ? ",%.2f,%.2f" : "%.2f,%.2f", line->points[i].position.x, line->points[i].position.y);
        fprintf(f, "],\"length\":%.3f,\"sectors\":[", line->length);
        for (int k = 0; k < line->sector_count; ++k) {
            kerb_vec2 at = line->points[0].position;
            double heading = line->heading[0];
            kerb_line_progress p;
            int hint = kerb_track_line_point_at(line, line->sector_start[k], &at, &heading, NULL);
            p.width_left = line->points[0].width_left;
            p.width_right = line->points[0].width_right;
            if (hint >= 0) kerb_track_progress(track, at, &hint, &p);
            fprintf(f, "%s[%.3f,%.3f,%.3f,%.4f,%.3f,%.3f]", k ? "," : "", line->sector_start[k], at.x, at.y, heading,
                    p.width_left, p.width_right);
        }
        fputs("]}", f);
        fputs(",\"grid\":[", f);
    } else
        fputs("],\"grid\":[", f);
    for (int g = 0; g < track->grid_count; ++g)
        fprintf(f, "%s[%.3f,%.3f,%.4f]", g ? "," : "", track->grid[g].position.x, track->grid[g].position.y,
                track->grid[g].heading);
    fputs("]}", f);
}

static void times_json(FILE *f, const char *name, const double *times, int count) {
    fprintf(f, ",\"%s\":[", name);
    for (int k = 0; k < count; ++k) fprintf(f, k ? ",%.17g" : "%.17g", times[k]);
    fputc(']', f);
}

/* The lap timer's changes, each with what the page shows from then on: the
 * running lap's number and crossings of its sectors' starts, the last lap
 * and its splits, the best lap and best splits (0: none yet). */
static void laps_json(FILE *f, const replay_laps *laps) {
    if (!laps || !laps->track) return;
    const int sectors = laps->track->line.sector_count;
    fprintf(f, ",\"laps\":{\"sectors\":%d,\"e\":[", sectors);
    for (size_t i = 0; i < laps->count; ++i) {
        const replay_lap_event *e = &laps->events[i];
        const kerb_lap_timer *t = &e->timer;
        fprintf(f, "%s{\"t\":%.17g,\"run\":%d,\"lap\":%d,\"next\":%d,\"valid\":%d", i ? "," : "", e->t, t->lap_running,
                t->laps + 1, t->next_sector, t->current_lap_valid);
        times_json(f, "at", t->crossed_at, sectors);
        fprintf(f, ",\"last\":%.17g,\"lastValid\":%d", t->last_lap, t->last_lap_valid);
        times_json(f, "lastSplits", t->last_sectors, sectors);
        fprintf(f, ",\"best\":%.17g", t->best_lap);
        times_json(f, "bestSplits", t->best_sectors, sectors);
        fputc('}', f);
    }
    fputs("]}", f);
}

static void car_json(FILE *f, const replay_html_car *car, int index, double hz, double *v, long *q) {
    const kerb_car_model *m = car->model;
    const replay_sample *s = car->samples;
    const size_t n = car->count;
    fputs("{\"name\":", f);
    json_string(f, car->name);
    fprintf(f, ",\"colour\":\"%s\"", car_colours[(size_t)index % (sizeof car_colours / sizeof car_colours[0])]);
    fprintf(f, ",\"length\":%.3f,\"width\":%.3f,\"wheels\":[", m->def.body.length, m->def.body.width);
    for (int w = 0; w < KERB_WHEEL_COUNT; ++w)
        fprintf(f, "%s[%.4f,%.4f,%.4f]", w ? "," : "", m->wheel_offset[w].x, m->wheel_offset[w].y,
                w < 2 ? m->def.front_tyre.radius : m->def.rear_tyre.radius);
    fprintf(f, "],\"n\":%lu", (unsigned long)n);

#define CHANNEL(name, expr, scale, order)                                                                              \
    do {                                                                                                               \
        for (size_t k = 0; k < n; ++k) v[k] = (expr);                                                                  \
        channel(f, name, v, n, scale, order, q);                                                                       \
    } while (0)
    CHANNEL("x", s[k].x, 0.01, 2);
    CHANNEL("y", s[k].y, 0.01, 2);
    /* Heading and wheel rotation unwrapped the way kerb_loop.h interpolates
     * them, so that the page lerps plain numbers. */
    v[0] = s[0].heading;
    for (size_t k = 1; k < n; ++k)
        v[k] = v[k - 1] + (kerb_lerp_angle(s[k - 1].heading, s[k].heading, 1.0) - s[k - 1].heading);
    channel(f, "h", v, n, 0.001, 2, q);
    CHANNEL("v", s[k].speed, 0.01, 1);
    CHANNEL("rpm", s[k].rpm, 1.0, 1);
    CHANNEL("gear", (double)s[k].gear, 1.0, 1);
    CHANNEL("thr", s[k].throttle, 0.01, 1);
    CHANNEL("brk", s[k].brake, 0.01, 1);
    CHANNEL("str", s[k].steer, 0.01, 1);
    CHANNEL("hb", s[k].handbrake, 0.01, 1);
    static const char *const steer_names[KERB_WHEEL_COUNT] = {"ws0", "ws1", "ws2", "ws3"};
    static const char *const turn_names[KERB_WHEEL_COUNT] = {"wr0", "wr1", "wr2", "wr3"};
    for (int w = 0; w < KERB_WHEEL_COUNT; ++w) {
        CHANNEL(steer_names[w], s[k].wheel_steer[w], 0.001, 1);
        v[0] = s[0].wheel_rotation[w];
        for (size_t k = 1; k < n; ++k) {
            const double a = s[k - 1].wheel_rotation[w];
            double turn = kerb_lerp_angle(a, s[k].wheel_rotation[w], 1.0) - a;
            turn += TWO_PI * floor((0.5 * (s[k - 1].wheel_spin[w] + s[k].wheel_spin[w]) / hz - turn) / TWO_PI + 0.5);
            v[k] = v[k - 1] + turn;
        }
        channel(f, turn_names[w], v, n, 0.01, 2, q);
    }
#undef CHANNEL
    /* Four digits a sample, one per wheel: its skid level. */
    fputs(",\"skid\":\"", f);
    for (size_t k = 0; k < n; ++k)
        for (int w = 0; w < KERB_WHEEL_COUNT; ++w) fputc('0' + skid_level(m, &s[k], w), f);
    fputc('"', f);
    laps_json(f, car->laps);
    fputc('}', f);
}

int replay_html_write(FILE *f, const kerb_track *track, const replay_html_car *cars, int car_count, double hz,
                      const char *title) {
    if (!f || !cars || car_count < 1 || !(hz > 0.0)) return -1;
    size_t most = 0;
    for (int c = 0; c < car_count; ++c) {
        if (!cars[c].model || !cars[c].samples || cars[c].count < 1) return -1;
        if (cars[c].count > most) most = cars[c].count;
    }
    const char *page = (const char *)replay_viewer_html;
    const size_t size = replay_viewer_html_size;
    const size_t marker_length = strlen(DATA_MARKER);
    size_t at = 0;
    while (at + marker_length <= size && memcmp(page + at, DATA_MARKER, marker_length) != 0) ++at;
    if (at + marker_length > size) return -1;

    double *v = malloc(most * sizeof *v);
    long *q = malloc(most * sizeof *q);
    if (!v || !q) {
        free(v);
        free(q);
        return -1;
    }
    fwrite(page, 1, at, f);
    fputs("{\"title\":", f);
    json_string(f, title);
    fprintf(f, ",\"hz\":%.17g,\"track\":", hz);
    track_json(f, track);
    fputs(",\"cars\":[", f);
    for (int c = 0; c < car_count; ++c) {
        if (c) fputc(',', f);
        car_json(f, &cars[c], c, hz, v, q);
    }
    fputs("]}", f);
    fwrite(page + at + marker_length, 1, size - at - marker_length, f);
    free(v);
    free(q);
    return ferror(f) ? -1 : 0;
}
