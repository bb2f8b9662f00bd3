/* SPDX-License-Identifier: MIT */
/* kerb-replay's SVG plot: plain text, no libraries. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "replay.h"

#define WIDTH 1000.0
#define MAP_HEIGHT 640.0
#define CHART_HEIGHT 150.0
#define MARGIN 50.0
#define MAX_PLOT_POINTS 2000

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

static void chart(FILE *out, double top, const char *label, const char *unit, const replay_sample *s, size_t n,
                  int series, const char *const colours[], double (*value)(const replay_sample *, int),
                  int series_count) {
    const double left = MARGIN + 20.0, right = WIDTH - 20.0;
    const double h = CHART_HEIGHT - 40.0;
    double lo = 0.0, hi = 0.0;
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < series_count; ++k) {
            if (!((series >> k) & 1)) continue;
            const double v = value(&s[i], k);
            if (v < lo) lo = v;
            if (v > hi) hi = v;
        }
    if (hi - lo < 1e-9) hi = lo + 1.0;
    const double t0 = n ? s[0].t : 0.0, t1 = n ? s[n - 1].t : 1.0;
    const double tspan = t1 - t0 > 1e-9 ? t1 - t0 : 1.0;
    fprintf(out, "<g font-family=\"sans-serif\" font-size=\"11\">\n");
    fprintf(out,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#fafafa\" "
            "stroke=\"#ccc\"/>\n",
            left, top, right - left, h);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">%s (%s)</text>\n", left, top - 5.0, label, unit);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.4g</text>\n", left - 4.0, top + 10.0, hi);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.4g</text>\n", left - 4.0, top + h, lo);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">t = %.3g s</text>\n", right, top + h + 14.0, t1);
    if (lo < 0.0 && hi > 0.0) {
        const double zy = top + h * (hi - 0.0) / (hi - lo);
        fprintf(out,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#bbb\" "
                "stroke-dasharray=\"4 3\"/>\n",
                left, zy, right, zy);
    }
    const size_t stride = n > MAX_PLOT_POINTS ? (n + MAX_PLOT_POINTS - 1) / MAX_PLOT_POINTS : 1;
    for (int k = 0; k < series_count; ++k) {
        if (!((series >> k) & 1)) continue;
        fprintf(out, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.2\" points=\"", colours[k]);
        for (size_t i = 0; i < n; i += stride) {
            const double px = left + (right - left) * (s[i].t - t0) / tspan;
            const double py = top + h * (hi - value(&s[i], k)) / (hi - lo);
            fprintf(out, "%.1f,%.1f ", px, py);
        }
        fprintf(out, "\"/>\n");
    }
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
static double v_slip(const replay_sample *s, int k) {
    const double v = s->slip_ratio[k];
    return v > 1.0 ? 1.0 : (v < -1.0 ? -1.0 : v);
}

int replay_svg_write(FILE *out, const kerb_track *track, const replay_sample *s, size_t n,
                     const int driven[KERB_WHEEL_COUNT], const char *title) {
    /* World bounds: the track's points and the path. */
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
    const double map_w = WIDTH - 2.0 * MARGIN - 120.0, map_h = MAP_HEIGHT - 2.0 * MARGIN;
    double scale = map_w / (maxx - minx > 1.0 ? maxx - minx : 1.0);
    const double scale_y = map_h / (maxy - miny > 1.0 ? maxy - miny : 1.0);
    if (scale_y < scale) scale = scale_y;
    if (scale * span > 1e6 || !(scale > 0.0)) scale = map_w / span;
    frame f;
    f.x0 = minx;
    f.y0 = maxy;
    f.scale = scale;
    f.left = MARGIN + (map_w - (maxx - minx) * scale) / 2.0;
    f.top = MARGIN + (map_h - (maxy - miny) * scale) / 2.0;

    const double height = MAP_HEIGHT + 4.0 * CHART_HEIGHT + 20.0;
    fprintf(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    fprintf(out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
            "viewBox=\"0 0 %.0f %.0f\">\n",
            WIDTH, height, WIDTH, height);
    fprintf(out, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    fprintf(out,
            "<text x=\"%.1f\" y=\"28\" font-family=\"sans-serif\" font-size=\"16\" "
            "font-weight=\"bold\">",
            MARGIN);
    for (const char *c = title; c && *c; ++c) {
        if (*c == '<')
            fputs("&lt;", out);
        else if (*c == '>')
            fputs("&gt;", out);
        else if (*c == '&')
            fputs("&amp;", out);
        else
            fputc(*c, out);
    }
    fprintf(out, "</text>\n");

    /* Map: background of the default surface, zones, walls, path. */
    fprintf(out,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\" "
            "stroke=\"#888\"/>\n",
            MARGIN, MARGIN, map_w, map_h, track ? surface_fill(track->default_surface) : "#f4f4f4");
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
    const double vmax = top_speed > 1.0 ? top_speed : 1.0;
    const size_t stride = n > MAX_PLOT_POINTS ? (n + MAX_PLOT_POINTS - 1) / MAX_PLOT_POINTS : 1;
    fprintf(out, "<g stroke-width=\"2.5\" stroke-linecap=\"round\">\n");
    for (size_t i = 0; i + stride < n + stride && i + 1 < n; i += stride) {
        const size_t j = i + stride < n ? i + stride : n - 1;
        char colour[8];
        speed_colour(s[i].speed / vmax, colour);
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\"/>\n", fx(&f, s[i].x),
                fy(&f, s[i].y), fx(&f, s[j].x), fy(&f, s[j].y), colour);
    }
    fprintf(out, "</g>\n");
    if (n > 0) {
        fprintf(out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"4\" fill=\"black\"/>\n", fx(&f, s[0].x), fy(&f, s[0].y));
        fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"7\" height=\"7\" fill=\"black\"/>\n",
                fx(&f, s[n - 1].x) - 3.5, fy(&f, s[n - 1].y) - 3.5);
    }

    /* Legend: speed colours, surfaces, scale bar. */
    const double lx = WIDTH - MARGIN - 100.0;
    fprintf(out, "<g font-family=\"sans-serif\" font-size=\"11\">\n");
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">speed (km/h)</text>\n", lx, MARGIN + 12.0);
    for (int k = 0; k <= 10; ++k) {
        char colour[8];
        speed_colour((double)(10 - k) / 10.0, colour);
        fprintf(out, "<rect x=\"%.1f\" y=\"%.1f\" width=\"16\" height=\"14\" fill=\"%s\"/>\n", lx,
                MARGIN + 20.0 + 14.0 * k, colour);
        if (k % 2 == 0)
            fprintf(out, "<text x=\"%.1f\" y=\"%.1f\">%.0f</text>\n", lx + 22.0, MARGIN + 31.0 + 14.0 * k,
                    vmax * 3.6 * (double)(10 - k) / 10.0);
    }
    double y = MARGIN + 200.0;
    if (track) {
        fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">surface</text>\n", lx, y);
        for (int t = 0; t < KERB_SURFACE_COUNT; ++t) {
            y += 16.0;
            fprintf(out,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"16\" height=\"12\" fill=\"%s\" "
                    "stroke=\"#666\"/>\n",
                    lx, y - 10.0, surface_fill((kerb_surface_type)t));
            fprintf(out, "<text x=\"%.1f\" y=\"%.1f\">%s</text>\n", lx + 22.0, y,
                    kerb_surface_name((kerb_surface_type)t));
        }
        y += 16.0;
        fprintf(out,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#222\" "
                "stroke-width=\"2\"/><text x=\"%.1f\" y=\"%.1f\">wall</text>\n",
                lx, y - 4.0, lx + 16.0, y - 4.0, lx + 22.0, y);
    }
    y += 30.0;
    double bar = 1.0;
    while (bar * 10.0 * scale < 90.0) bar *= 10.0;
    if (bar * 5.0 * scale < 90.0)
        bar *= 5.0;
    else if (bar * 2.0 * scale < 90.0)
        bar *= 2.0;
    fprintf(out,
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\" "
            "stroke-width=\"2\"/><text x=\"%.1f\" y=\"%.1f\">%g m</text>\n",
            lx, y, lx + bar * scale, y, lx, y + 14.0, bar);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\">&#9679; start  &#9632; end</text>\n", lx, y + 34.0);
    fprintf(out, "</g>\n");

    /* Telemetry. */
    static const char *const one[] = {"#1f5fbf"};
    static const char *const wheels[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
    double top = MAP_HEIGHT + 20.0;
    chart(out, top, "speed", "km/h", s, n, 1, one, v_speed, 1);
    top += CHART_HEIGHT;
    chart(out, top, "engine speed", "rpm", s, n, 1, one, v_rpm, 1);
    top += CHART_HEIGHT;
    chart(out, top, "gear", "-1 reverse, 0 neutral", s, n, 1, one, v_gear, 1);
    top += CHART_HEIGHT;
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
    chart(out, top, label, "clipped to -1..1", s, n, mask, wheels, v_slip, KERB_WHEEL_COUNT);
    fprintf(out, "</svg>\n");
    return ferror(out) ? -1 : 0;
}
