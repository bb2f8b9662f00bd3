/* SPDX-License-Identifier: MIT */
/* kerb-replay's SVG plot: plain text, no libraries. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "replay.h"

#define WIDTH 1000.0
#define MARGIN 50.0
#define MAP_MIN_HEIGHT 240.0
#define MAP_MAX_HEIGHT 640.0
#define LEGEND_HEIGHT 74.0
#define CHART_HEIGHT 150.0
#define MAX_PLOT_POINTS 2000
/* Characters of the 16 px title that fit a line across the plot, and lines. */
#define TITLE_LINE_CHARS 100
#define TITLE_LINES 3
/* The lap line runs across the first grid slot's heading, this far (m) to
 * either side; the map draws this much of it. */
#define LAP_LINE_HALF_WIDTH 30.0
#define LAP_LINE_DRAWN_HALF_WIDTH 8.0
/* Share of the driven wheels' slip samples the slip chart's scale holds: a
 * single lock-up does not flatten the rest. */
#define SLIP_SCALE_PERCENTILE 0.95

static const char *surface_fill(kerb_surface_type t) {
    switch (t) {
    case KERB_SURFACE_ASPHALT:
        return "#9a9a9a";
    case KERB_SURFACE_KERB:
        return "#d04040";
    case KERB_SURFACE_GRASS:
        return "#8fc27a";
    case KERB_SURFACE_GRAVEL:
        return "#d9c89a";
    case KERB_SURFACE_ICE:
        return "#d8f0ff";
    default:
        return "#ffffff";
    }
}

/* Blue (slow) through green and yellow to red (fast), for 0 <= u <= 1. */
static void speed_colour(double u, char out[8]) {
    if (!(u >= 0.0)) u = 0.0;
    if (u > 1.0) u = 1.0;
    double r, g, b;
    if (u < 0.33) {
        const double k = u / 0.33;
        r = 0.1;
        g = 0.3 + 0.6 * k;
        b = 0.9 - 0.6 * k;
    } else if (u < 0.66) {
        const double k = (u - 0.33) / 0.33;
        r = 0.1 + 0.85 * k;
        g = 0.9;
        b = 0.3 - 0.2 * k;
    } else {
        const double k = (u - 0.66) / 0.34;
        r = 0.95;
        g = 0.9 - 0.8 * k;
        b = 0.1;
    }
    snprintf(out, 8, "#%02x%02x%02x", (unsigned)(r * 255.0), (unsigned)(g * 255.0), (unsigned)(b * 255.0));
}

typedef struct frame {
    double x0, y0, scale, top, left;
} frame;

static double fx(const frame *f, double x) { return f->left + (x - f->x0) * f->scale; }
static double fy(const frame *f, double y) { return f->top + (f->y0 - y) * f->scale; }

static void put_escaped(FILE *out, const char *c, size_t n) {
    for (size_t i = 0; i < n && c[i]; ++i) {
        if (c[i] == '<')
            fputs("&lt;", out);
        else if (c[i] == '>')
            fputs("&gt;", out);
        else if (c[i] == '&')
            fputs("&amp;", out);
        else
            fputc(c[i], out);
    }
}

/* The title in lines of at most TITLE_LINE_CHARS, broken at spaces; what
 * does not fit in TITLE_LINES ends in an ellipsis. Returns the lines used;
 * with out NULL it only counts them. */
static int title_write(FILE *out, const char *title, double top) {
    int lines = 0;
    const char *c = title ? title : "";
    while (*c && lines < TITLE_LINES) {
        const size_t n = strlen(c);
        const int last = lines == TITLE_LINES - 1;
        size_t shown = n, advance = n;
        if (n > TITLE_LINE_CHARS) {
            shown = advance = last ? TITLE_LINE_CHARS - 1 : TITLE_LINE_CHARS;
            if (!last) { /* break at the last space that leaves the line at least half full */
                size_t space = TITLE_LINE_CHARS;
                while (space > TITLE_LINE_CHARS / 2 && c[space] != ' ') --space;
                if (c[space] == ' ') {
                    shown = space;
                    advance = space + 1;
                }
            }
        }
        if (out) {
            fprintf(out,
                    "<text x=\"%.1f\" y=\"%.1f\" font-family=\"sans-serif\" font-size=\"16\" "
                    "font-weight=\"bold\">",
                    MARGIN, top + 20.0 * lines);
            put_escaped(out, c, shown);
            if (last && shown < n) fputs("&#8230;", out);
            fputs("</text>\n", out);
        }
        c += advance;
        ++lines;
    }
    return lines ? lines : 1;
}

/* Laps, contacts and shifts, each at a sample index. */
typedef struct event {
    size_t k;
    double t;    /* (s), for laps the crossing itself */
    double x, y; /* (m) */
    double lap;  /* lap time (s), laps only */
    int gear;    /* the new gear, shifts only */
} event;

typedef struct events {
    event *laps, *contacts, *shifts;
    size_t lap_count, contact_count, shift_count;
    int have_line;
    kerb_vec2 line_a, line_b; /* the drawn lap line's ends (m) */
} events;

static void events_find(events *e, const kerb_track *track, const replay_sample *s, size_t n) {
    memset(e, 0, sizeof *e);
    e->laps = malloc((n ? n : 1) * sizeof *e->laps);
    e->contacts = malloc((n ? n : 1) * sizeof *e->contacts);
    e->shifts = malloc((n ? n : 1) * sizeof *e->shifts);
    if (!e->laps || !e->contacts || !e->shifts) return;
    double ux = 1.0, uy = 0.0, px = 0.0, py = 0.0;
    if (track && track->grid_count > 0) {
        e->have_line = 1;
        ux = cos(track->grid[0].heading);
        uy = sin(track->grid[0].heading);
        px = track->grid[0].position.x;
        py = track->grid[0].position.y;
        e->line_a = (kerb_vec2){px - uy * LAP_LINE_DRAWN_HALF_WIDTH, py + ux * LAP_LINE_DRAWN_HALF_WIDTH};
        e->line_b = (kerb_vec2){px + uy * LAP_LINE_DRAWN_HALF_WIDTH, py - ux * LAP_LINE_DRAWN_HALF_WIDTH};
    }
    double last_lap = n ? s[0].t : 0.0;
    for (size_t k = 1; k < n; ++k) {
        if (e->have_line) {
            /* Along the slot's heading, before and after the line. */
            const double a0 = (s[k - 1].x - px) * ux + (s[k - 1].y - py) * uy;
            const double a1 = (s[k].x - px) * ux + (s[k].y - py) * uy;
            const double across = -(s[k].x - px) * uy + (s[k].y - py) * ux;
            if (a0 < 0.0 && a1 >= 0.0 && fabs(across) < LAP_LINE_HALF_WIDTH) {
                const double u = a0 / (a0 - a1);
                event *ev = &e->laps[e->lap_count++];
                ev->k = k;
                ev->t = s[k - 1].t + u * (s[k].t - s[k - 1].t);
                ev->x = s[k].x;
                ev->y = s[k].y;
                ev->lap = ev->t - last_lap;
                last_lap = ev->t;
            }
        }
        if (s[k].contacts > 0 && s[k - 1].contacts == 0) {
            event *ev = &e->contacts[e->contact_count++];
            ev->k = k;
            ev->t = s[k].t;
            ev->x = s[k].x;
            ev->y = s[k].y;
        }
        if (s[k].gear != s[k - 1].gear) {
            event *ev = &e->shifts[e->shift_count++];
            ev->k = k;
            ev->t = s[k].t;
            ev->x = s[k].x;
            ev->y = s[k].y;
            ev->gear = s[k].gear;
        }
    }
}

static void events_free(events *e) {
    free(e->laps);
    free(e->contacts);
    free(e->shifts);
}

/* A round step for about `target` ticks across span: 1, 2 or 5 times a
 * power of ten. */
static double tick_step(double span, double target) {
    const double raw = span / target;
    const double p = pow(10.0, floor(log10(raw)));
    const double m = raw / p;
    return (m < 1.5 ? 1.0 : (m < 3.5 ? 2.0 : (m < 7.5 ? 5.0 : 10.0))) * p;
}

static int compare_doubles(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct chart_spec {
    const char *label, *unit;
    int series; /* bit k: draw series k */
    int series_count;
    const char *const *colours;
    double (*value)(const replay_sample *, int);
    double clip;     /* > 0: the scale is -clip..clip and values are held to it */
    int show_shifts; /* mark gear shifts along the top */
    int time_label;  /* name the time axis */
} chart_spec;

static void chart(FILE *out, double top, const chart_spec *c, const replay_sample *s, size_t n, const events *e) {
    const double left = MARGIN + 20.0, right = WIDTH - 20.0;
    const double h = CHART_HEIGHT - 46.0;
    double lo = 0.0, hi = 0.0;
    if (c->clip > 0.0) {
        lo = -c->clip;
        hi = c->clip;
    } else {
        for (size_t i = 0; i < n; ++i)
            for (int k = 0; k < c->series_count; ++k) {
                if (!((c->series >> k) & 1)) continue;
                const double v = c->value(&s[i], k);
                if (v < lo) lo = v;
                if (v > hi) hi = v;
            }
    }
    if (hi - lo < 1e-9) hi = lo + 1.0;
    const double t0 = n ? s[0].t : 0.0, t1 = n ? s[n - 1].t : 1.0;
    const double tspan = t1 - t0 > 1e-9 ? t1 - t0 : 1.0;
#define TX(t) (left + (right - left) * ((t)-t0) / tspan)
    fprintf(out, "<g font-family=\"sans-serif\" font-size=\"11\">\n");
    fprintf(out,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#fafafa\" "
            "stroke=\"#ccc\"/>\n",
            left, top, right - left, h);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">%s (%s)</text>\n", left, top - 5.0, c->label,
            c->unit);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.4g</text>\n", left - 4.0, top + 10.0, hi);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.4g</text>\n", left - 4.0, top + h, lo);
    /* Time ticks. */
    const double step = tick_step(tspan, 10.0);
    for (double t = ceil(t0 / step - 1e-9) * step; t <= t1 + 1e-9; t += step) {
        const double x = TX(t);
        fprintf(out, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#e4e4e4\"/>\n", x, top, x,
                top + h);
        fprintf(out, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#888\"/>\n", x, top + h, x,
                top + h + 4.0);
        fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", x, top + h + 15.0, t + 0.0);
    }
    if (c->time_label)
        fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">time (s)</text>\n", right, top + h + 28.0);
    if (lo < 0.0 && hi > 0.0) {
        const double zy = top + h * (hi - 0.0) / (hi - lo);
        fprintf(out,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#bbb\" "
                "stroke-dasharray=\"4 3\"/>\n",
                left, zy, right, zy);
    }
    /* Laps and contacts across the chart, shifts along its top. */
    for (size_t i = 0; i < e->lap_count; ++i)
        fprintf(out,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#222\" "
                "stroke-dasharray=\"6 3\"/>\n",
                TX(e->laps[i].t), top, TX(e->laps[i].t), top + h);
    for (size_t i = 0; i < e->contact_count; ++i)
        fprintf(out,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#e0201a\" stroke-width=\"1.5\"/>\n",
                TX(e->contacts[i].t), top, TX(e->contacts[i].t), top + h);
    if (c->show_shifts)
        for (size_t i = 0; i < e->shift_count; ++i) {
            const double x = TX(e->shifts[i].t);
            fprintf(out, "<path d=\"M%.1f %.1fl-3.5 -6h7z\" fill=\"#555\"/>\n", x, top);
        }
    const size_t stride = n > MAX_PLOT_POINTS ? (n + MAX_PLOT_POINTS - 1) / MAX_PLOT_POINTS : 1;
    for (int k = 0; k < c->series_count; ++k) {
        if (!((c->series >> k) & 1)) continue;
        fprintf(out, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.2\" points=\"", c->colours[k]);
        for (size_t i = 0; i < n; i += stride) {
            double v = c->value(&s[i], k);
            if (c->clip > 0.0) v = v > hi ? hi : (v < lo ? lo : v);
            const double py = top + h * (hi - v) / (hi - lo);
            fprintf(out, "%.1f,%.1f ", TX(s[i].t), py);
        }
        fprintf(out, "\"/>\n");
    }
#undef TX
    fprintf(out, "</g>\n");
}

static double v_speed(const replay_sample *s, int k) {
    (void)k;
    return s->speed * 3.6;
}
static double v_rpm(const replay_sample *s, int k) {
    (void)k;
    return s->rpm;
}
static double v_gear(const replay_sample *s, int k) {
    (void)k;
    return (double)s->gear;
}
static double v_slip(const replay_sample *s, int k) { return s->slip_ratio[k]; }

/* The slip chart's half range: the SLIP_SCALE_PERCENTILE share of the
 * driven wheels' |slip ratio| with a tenth more room, at least 0.05 and at
 * most 1. */
static double slip_scale(const replay_sample *s, size_t n, int mask) {
    size_t count = 0;
    for (int k = 0; k < KERB_WHEEL_COUNT; ++k)
        if ((mask >> k) & 1) count += n;
    double *v = malloc((count ? count : 1) * sizeof *v);
    if (!v || count == 0) {
        free(v);
        return 1.0;
    }
    size_t m = 0;
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < KERB_WHEEL_COUNT; ++k)
            if ((mask >> k) & 1) v[m++] = fabs(s[i].slip_ratio[k]);
    qsort(v, m, sizeof *v, compare_doubles);
    double q = v[(size_t)(SLIP_SCALE_PERCENTILE * (double)(m - 1))] * 1.1;
    free(v);
    if (!(q >= 0.05)) q = 0.05;
    return q > 1.0 ? 1.0 : q;
}

int replay_svg_write(FILE *out, const kerb_track *track, const replay_sample *s, size_t n,
                     const int driven[KERB_WHEEL_COUNT], const char *title) {
    events e;
    events_find(&e, track, s, n);
    if (!e.laps || !e.contacts || !e.shifts) {
        events_free(&e);
        return -1;
    }
    /* World bounds: the track's points and the path, with a little room. */
    double minx = 1e300, maxx = -1e300, miny = 1e300, maxy = -1e300;
    if (track)
        for (int i = 0; i < track->point_count; ++i) {
            const kerb_vec2 p = track->points[i];
            if (p.x < minx) minx = p.x;
            if (p.x > maxx) maxx = p.x;
            if (p.y < miny) miny = p.y;
            if (p.y > maxy) maxy = p.y;
        }
    double top_speed = 0.0;
    for (size_t i = 0; i < n; ++i) {
        if (s[i].x < minx) minx = s[i].x;
        if (s[i].x > maxx) maxx = s[i].x;
        if (s[i].y < miny) miny = s[i].y;
        if (s[i].y > maxy) maxy = s[i].y;
        if (s[i].speed > top_speed) top_speed = s[i].speed;
    }
    if (!(maxx >= minx)) minx = maxx = miny = maxy = 0.0;
    double span = maxx - minx > maxy - miny ? maxx - minx : maxy - miny;
    if (span < 10.0) span = 10.0;
    const double pad = 0.02 * span;
    minx -= pad;
    maxx += pad;
    miny -= pad;
    maxy += pad;
    /* The map takes the plot's width and the height the bounds' shape asks,
     * within limits; what is left over is split either side. */
    const double map_w = WIDTH - 2.0 * MARGIN;
    const double wx = maxx - minx > 1.0 ? maxx - minx : 1.0, wy = maxy - miny > 1.0 ? maxy - miny : 1.0;
    double map_h = map_w * wy / wx;
    if (!(map_h >= MAP_MIN_HEIGHT)) map_h = MAP_MIN_HEIGHT;
    if (map_h > MAP_MAX_HEIGHT) map_h = MAP_MAX_HEIGHT;
    double scale = map_w / wx;
    if (map_h / wy < scale) scale = map_h / wy;

    const double title_h = 20.0 * title_write(NULL, title, 0.0);
    frame f;
    f.x0 = minx;
    f.y0 = maxy;
    f.scale = scale;
    f.left = MARGIN + (map_w - wx * scale) / 2.0;
    const double map_top = 24.0 + title_h;
    f.top = map_top + (map_h - wy * scale) / 2.0;
    const double legend_top = map_top + map_h + 10.0;
    const double charts_top = legend_top + LEGEND_HEIGHT + 20.0;
    const double height = charts_top + 4.0 * CHART_HEIGHT + 10.0;

    fprintf(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    fprintf(out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
            "viewBox=\"0 0 %.0f %.0f\">\n",
            WIDTH, height, WIDTH, height);
    fprintf(out, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    title_write(out, title, 28.0);

    /* Map: background of the default surface, zones, walls, path, marks. */
    fprintf(out,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\" "
            "stroke=\"#888\"/>\n",
            MARGIN, map_top, map_w, map_h, track ? surface_fill(track->default_surface) : "#f4f4f4");
    if (track) {
        for (int z = 0; z < track->zone_count; ++z) {
            const kerb_track_zone *zone = &track->zones[z];
            fprintf(out, "<polygon fill=\"%s\" stroke=\"%s\" stroke-width=\"0.3\" points=\"",
                    surface_fill(zone->surface), surface_fill(zone->surface));
            for (int i = 0; i < zone->span.count; ++i) {
                const kerb_vec2 p = track->points[zone->span.first + i];
                fprintf(out, "%.2f,%.2f ", fx(&f, p.x), fy(&f, p.y));
            }
            fprintf(out, "\"/>\n");
        }
        for (int w = 0; w < track->wall_count; ++w) {
            const kerb_track_wall *wall = &track->walls[w];
            fprintf(out, "<%s fill=\"none\" stroke=\"#222\" stroke-width=\"2\" points=\"",
                    wall->closed ? "polygon" : "polyline");
            for (int i = 0; i < wall->span.count; ++i) {
                const kerb_vec2 p = track->points[wall->span.first + i];
                fprintf(out, "%.2f,%.2f ", fx(&f, p.x), fy(&f, p.y));
            }
            fprintf(out, "\"/>\n");
        }
        for (int g = 0; g < track->grid_count; ++g)
            fprintf(out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3\" fill=\"white\" stroke=\"black\"/>\n",
                    fx(&f, track->grid[g].position.x), fy(&f, track->grid[g].position.y));
    }
    if (e.have_line)
        fprintf(out,
                "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"white\" stroke-width=\"3\" "
                "stroke-dasharray=\"4 4\"/>\n",
                fx(&f, e.line_a.x), fy(&f, e.line_a.y), fx(&f, e.line_b.x), fy(&f, e.line_b.y));
    const double vmax = top_speed > 1.0 ? top_speed : 1.0;
    const size_t stride = n > MAX_PLOT_POINTS ? (n + MAX_PLOT_POINTS - 1) / MAX_PLOT_POINTS : 1;
    fprintf(out, "<g stroke-width=\"2.5\" stroke-linecap=\"round\">\n");
    for (size_t i = 0; i + 1 < n; i += stride) {
        const size_t j = i + stride < n ? i + stride : n - 1;
        char colour[8];
        speed_colour(s[i].speed / vmax, colour);
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\"/>\n", fx(&f, s[i].x),
                fy(&f, s[i].y), fx(&f, s[j].x), fy(&f, s[j].y), colour);
    }
    fprintf(out, "</g>\n");
    fprintf(out, "<g font-family=\"sans-serif\" font-size=\"10\" text-anchor=\"middle\">\n");
    for (size_t i = 0; i < e.shift_count; ++i) {
        const double x = fx(&f, e.shifts[i].x), y = fy(&f, e.shifts[i].y);
        fprintf(out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"6\" fill=\"white\" stroke=\"#555\"/>", x, y);
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\">%d</text>\n", x, y + 3.5, e.shifts[i].gear);
    }
    for (size_t i = 0; i < e.contact_count; ++i) {
        const double x = fx(&f, e.contacts[i].x), y = fy(&f, e.contacts[i].y);
        fprintf(out, "<path d=\"M%.1f %.1fl8 8m0 -8l-8 8\" stroke=\"#e0201a\" stroke-width=\"2.5\"/>\n", x - 4.0,
                y - 4.0);
    }
    fprintf(out, "</g>\n");
    if (n > 0) {
        fprintf(out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"4\" fill=\"black\"/>\n", fx(&f, s[0].x), fy(&f, s[0].y));
        fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"7\" height=\"7\" fill=\"black\"/>\n",
                fx(&f, s[n - 1].x) - 3.5, fy(&f, s[n - 1].y) - 3.5);
    }

    /* Legend, in a strip under the map: speed colours, surfaces, marks,
     * scale bar, lap times. */
    fprintf(out, "<g font-family=\"sans-serif\" font-size=\"11\">\n");
    double lx = MARGIN, ly = legend_top + 12.0;
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">speed (km/h)</text>\n", lx, ly);
    for (int k = 0; k <= 10; ++k) {
        char colour[8];
        speed_colour((double)k / 10.0, colour);
        fprintf(out, "<rect x=\"%.1f\" y=\"%.1f\" width=\"18\" height=\"10\" fill=\"%s\"/>\n", lx + 18.0 * k, ly + 6.0,
                colour);
        if (k % 5 == 0)
            fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%.0f</text>\n", lx + 18.0 * k + 9.0,
                    ly + 29.0, vmax * 3.6 * (double)k / 10.0);
    }
    lx += 230.0;
    if (track) {
        fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">surface</text>\n", lx, ly);
        for (int t = 0; t < KERB_SURFACE_COUNT; ++t) {
            const double x = lx + 62.0 * (t % 3), y = ly + 16.0 + 16.0 * (t / 3);
            fprintf(out,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"14\" height=\"10\" fill=\"%s\" "
                    "stroke=\"#666\"/><text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
                    x, y - 9.0, surface_fill((kerb_surface_type)t), x + 18.0, y,
                    kerb_surface_name((kerb_surface_type)t));
        }
        fprintf(out,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#222\" "
                "stroke-width=\"2\"/><text x=\"%.1f\" y=\"%.1f\">wall</text>\n",
                lx + 124.0, ly + 28.0, lx + 138.0, ly + 28.0, lx + 142.0, ly + 32.0);
        lx += 200.0;
    }
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">marks</text>\n", lx, ly);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\">&#9679; start  &#9632; end  &#9675; shift to gear</text>\n", lx,
            ly + 16.0);
    fprintf(out,
            "<text x=\"%.1f\" y=\"%.1f\"><tspan fill=\"#e0201a\" font-weight=\"bold\">&#215;</tspan> contact (%lu)  "
            "- - lap line, across the first grid slot</text>\n",
            lx, ly + 32.0, (unsigned long)e.contact_count);
    double bar = 1.0;
    while (bar * 10.0 * scale < 90.0) bar *= 10.0;
    if (bar * 5.0 * scale < 90.0)
        bar *= 5.0;
    else if (bar * 2.0 * scale < 90.0)
        bar *= 2.0;
    const double bx = WIDTH - MARGIN - 100.0;
    fprintf(out,
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\" "
            "stroke-width=\"2\"/><text x=\"%.1f\" y=\"%.1f\">%g m</text>\n",
            bx, ly + 10.0, bx + bar * scale, ly + 10.0, bx, ly + 24.0, bar);
    if (e.lap_count > 0) {
        fprintf(out, "<text x=\"%.1f\" y=\"%.1f\">laps:", MARGIN, ly + 52.0);
        for (size_t i = 0; i < e.lap_count && i < 12; ++i)
            fprintf(out, "  %lu: %.2f s", (unsigned long)(i + 1), e.laps[i].lap);
        fprintf(out, "%s</text>\n", e.lap_count > 12 ? "  ..." : "");
    }
    fprintf(out, "</g>\n");

    /* Telemetry. */
    static const char *const one[] = {"#1f5fbf"};
    static const char *const wheels[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
    int mask = 0;
    for (int k = 0; k < KERB_WHEEL_COUNT; ++k)
        if (driven[k]) mask |= 1 << k;
    char label[96] = "slip ratio of driven wheels:";
    static const char *const names[] = {" fl", " fr", " rl", " rr"};
    static const char *const colour_names[] = {"blue", "orange", "green", "red"};
    for (int k = 0; k < KERB_WHEEL_COUNT; ++k)
        if (driven[k]) {
            strncat(label, names[k], sizeof label - strlen(label) - 1);
            strncat(label, " ", sizeof label - strlen(label) - 1);
            strncat(label, colour_names[k], sizeof label - strlen(label) - 1);
        }
    const double clip = slip_scale(s, n, mask);
    char slip_unit[96];
    snprintf(slip_unit, sizeof slip_unit, "scale holds %.0f %% of samples, the rest at its edge",
             100.0 * SLIP_SCALE_PERCENTILE);
    const chart_spec charts[4] = {
        {"speed", "km/h", 1, 1, one, v_speed, 0.0, 0, 0},
        {"engine speed", "rpm; shifts marked on top", 1, 1, one, v_rpm, 0.0, 1, 0},
        {"gear", "-1 reverse, 0 neutral", 1, 1, one, v_gear, 0.0, 0, 0},
        {label, slip_unit, mask, KERB_WHEEL_COUNT, wheels, v_slip, clip, 0, 1},
    };
    for (int i = 0; i < 4; ++i) chart(out, charts_top + CHART_HEIGHT * i, &charts[i], s, n, &e);
    fprintf(out, "</svg>\n");
    events_free(&e);
    return ferror(out) ? -1 : 0;
}
