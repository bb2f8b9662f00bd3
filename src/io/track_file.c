/* SPDX-License-Identifier: MIT */
/* Track files: an INI file of walls, surface zones, start slots and a line. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"

typedef enum section_kind { SEC_NONE, SEC_TRACK, SEC_WALL, SEC_ZONE, SEC_GRID, SEC_LINE } section_kind;

/* What an indented line continues. */
typedef enum list_kind { LIST_NONE, LIST_POINTS, LIST_SLOTS, LIST_LINE_POINTS, LIST_SECTORS } list_kind;

typedef struct track_parse {
    kerb_track track;
    section_kind section;
    int section_line;
    /* Per current [wall]/[zone]: lines of its keys (0 = not given). */
    int points_line, closed_line, surface_line;
    int name_line, default_line, track_line, slots_line;
    int points_first;  /* index of the section's first point */
    list_kind in_list; /* the list the previous key line began, which indented lines continue */
    /* [line]: lines of the section and its keys, and of its last point. */
    int line_section_line, line_points_line, sectors_line, last_line_point_line;
    int slot_degrees;
    kerb_io_error *error;
    const char *file;
} track_parse;

static int surface_from_name(const char *s, kerb_surface_type *out) {
    for (int i = 0; i < KERB_SURFACE_COUNT; ++i)
        if (strcmp(s, kerb_surface_name((kerb_surface_type)i)) == 0) {
            *out = (kerb_surface_type)i;
            return 1;
        }
    return 0;
}

/* Checks that the section just ended is complete. */
static int finish_section(kerb_io_ini *ini, track_parse *p) {
    kerb_track *t = &p->track;
    const char *what = p->section == SEC_WALL ? "wall" : "zone";
    char key[64];
    if (p->section == SEC_WALL || p->section == SEC_ZONE) {
        snprintf(key, sizeof key, "%s.points", what);
        if (!p->points_line) {
            kerb_io_fail(ini->error, ini->file, p->section_line, key, "required key is missing");
            return 0;
        }
        const int n = t->point_count - p->points_first;
        const int need = p->section == SEC_WALL ? 2 : 3;
        if (n < need) {
            kerb_io_fail(ini->error, ini->file, p->points_line, key, "a %s needs at least %d points, this one has %d",
                         what, need, n);
            return 0;
        }
    }
    if (p->section == SEC_WALL) {
        if (!p->closed_line) {
            kerb_io_fail(ini->error, ini->file, p->section_line, "wall.closed", "required key is missing");
            return 0;
        }
        kerb_track_wall *w = &t->walls[t->wall_count - 1];
        w->span.first = p->points_first;
        w->span.count = t->point_count - p->points_first;
    }
    if (p->section == SEC_ZONE) {
        if (!p->surface_line) {
            kerb_io_fail(ini->error, ini->file, p->section_line, "zone.surface", "required key is missing");
            return 0;
        }
        kerb_track_zone *z = &t->zones[t->zone_count - 1];
        z->span.first = p->points_first;
        z->span.count = t->point_count - p->points_first;
    }
    return 1;
}

static int on_section(kerb_io_ini *ini, const char *name) {
    track_parse *p = ini->user;
    if (!finish_section(ini, p)) return 0;
    kerb_track *t = &p->track;
    p->in_list = LIST_NONE;
    p->points_line = p->closed_line = p->surface_line = 0;
    p->points_first = t->point_count;
    p->section_line = ini->line;
    if (strcmp(name, "track") == 0) {
        if (p->track_line) {
            kerb_io_fail(ini->error, ini->file, ini->line, name, "[track] given twice (first on line %d)",
                         p->track_line);
            return 0;
        }
        p->track_line = ini->line;
        p->section = SEC_TRACK;
    } else if (strcmp(name, "wall") == 0) {
        if (t->wall_count >= KERB_TRACK_MAX_WALLS) {
            kerb_io_fail(ini->error, ini->file, ini->line, name, "more than %d walls", KERB_TRACK_MAX_WALLS);
            return 0;
        }
        memset(&t->walls[t->wall_count++], 0, sizeof t->walls[0]);
        p->section = SEC_WALL;
    } else if (strcmp(name, "zone") == 0) {
        if (t->zone_count >= KERB_TRACK_MAX_ZONES) {
            kerb_io_fail(ini->error, ini->file, ini->line, name, "more than %d zones", KERB_TRACK_MAX_ZONES);
            return 0;
        }
        memset(&t->zones[t->zone_count++], 0, sizeof t->zones[0]);
        p->section = SEC_ZONE;
    } else if (strcmp(name, "grid") == 0) {
        p->section = SEC_GRID;
    } else if (strcmp(name, "line") == 0) {
        if (p->line_section_line) {
            kerb_io_fail(ini->error, ini->file, ini->line, name, "[line] given twice (first on line %d)",
                         p->line_section_line);
            return 0;
        }
        p->line_section_line = ini->line;
        p->section = SEC_LINE;
    } else {
        kerb_io_fail(ini->error, ini->file, ini->line, name,
                     "unknown section [%s] (expected track, wall, zone, grid or line)", name);
        return 0;
    }
    return 1;
}

/* One tuple of a "a b c, a b c, ..." list: `arity` numbers, a point (2), a
 * grid slot (3) or a point of the line with its widths (4). */
typedef struct tuple_list {
    track_parse *p;
    int arity;
} tuple_list;

/* Appends a point of the line (x, y, width left, width right), refusing a
 * negative width and a point on top of the previous one. */
static int add_line_point(kerb_io_ini *ini, track_parse *p, const char *qkey, const double v[4]) {
    kerb_track_line *line = &p->track.line;
    if (line->point_count >= KERB_TRACK_MAX_LINE_POINTS) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "more than %d points in the line",
                     KERB_TRACK_MAX_LINE_POINTS);
        return 0;
    }
    if (v[2] < 0.0 || v[3] < 0.0) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "point %d: a width is negative (%g, %g m)",
                     line->point_count + 1, v[2], v[3]);
        return 0;
    }
    if (line->point_count > 0) {
        const kerb_vec2 q = line->points[line->point_count - 1].position;
        if (hypot(v[0] - q.x, v[1] - q.y) < 1e-3) {
            kerb_io_fail(ini->error, ini->file, ini->line, qkey, "point %d is within 1 mm of the one before (%g %g)",
                         line->point_count + 1, v[0], v[1]);
            return 0;
        }
    }
    kerb_track_line_point *point = &line->points[line->point_count++];
    point->position.x = v[0];
    point->position.y = v[1];
    point->width_left = v[2];
    point->width_right = v[3];
    p->last_line_point_line = ini->line;
    return 1;
}

/* One sector start of line.sectors (m): the first 0, then increasing. */
static int sector_item(kerb_io_ini *ini, const char *qkey, const char *text, void *ctx) {
    kerb_track_line *line = &((track_parse *)ctx)->track.line;
    double d;
    if (!kerb_io_parse_double(text, &d)) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "'%s' is not a distance (m)", text);
        return 0;
    }
    if (line->sector_count >= KERB_TRACK_MAX_SECTORS) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "more than %d sectors", KERB_TRACK_MAX_SECTORS);
        return 0;
    }
    if (line->sector_count == 0 && d != 0.0) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey,
                     "the first sector starts at the start/finish, 0 m (not %g)", d);
        return 0;
    }
    if (line->sector_count > 0 && !(d > line->sector_start[line->sector_count - 1])) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "sector %d starts at %g m, not after sector %d (%g m)",
                     line->sector_count + 1, d, line->sector_count, line->sector_start[line->sector_count - 1]);
        return 0;
    }
    line->sector_start[line->sector_count++] = d;
    return 1;
}

/* Checks the whole line once read and fills its derived fields. */
static int finish_line(kerb_io_ini *ini, track_parse *p) {
    kerb_track_line *line = &p->track.line;
    if (!p->line_section_line) return 1;
    if (!p->line_points_line) {
        kerb_io_fail(ini->error, ini->file, p->line_section_line, "line.points", "required key is missing");
        return 0;
    }
    if (line->point_count < 3) {
        kerb_io_fail(ini->error, ini->file, p->line_points_line, "line.points",
                     "a line needs at least 3 points, this one has %d", line->point_count);
        return 0;
    }
    const kerb_vec2 first = line->points[0].position, last = line->points[line->point_count - 1].position;
    if (hypot(first.x - last.x, first.y - last.y) < 1e-3) {
        kerb_io_fail(ini->error, ini->file, p->last_line_point_line, "line.points",
                     "the last point is within 1 mm of the first (the line closes by itself: leave it out)");
        return 0;
    }
    /* The length first, with one sector, to name a sector past it. */
    const int sectors = line->sector_count;
    line->sector_count = 1;
    line->sector_start[0] = 0.0;
    if (kerb_track_line_update(line) != KERB_OK) {
        kerb_io_fail(ini->error, ini->file, p->line_points_line, "line.points", "the line is not usable");
        return 0;
    }
    line->sector_count = sectors;
    if (sectors > 0 && !(line->sector_start[sectors - 1] < line->length)) {
        kerb_io_fail(ini->error, ini->file, p->sectors_line, "line.sectors",
                     "sector %d starts at %g m, past the line's length (%.3f m)", sectors,
                     line->sector_start[sectors - 1], line->length);
        line->valid = 0;
        return 0;
    }
    if (kerb_track_line_update(line) != KERB_OK) {
        kerb_io_fail(ini->error, ini->file, p->sectors_line, "line.sectors", "the sectors are not usable");
        return 0;
    }
    return 1;
}

static int tuple_item(kerb_io_ini *ini, const char *qkey, const char *text, void *ctx) {
    const tuple_list *list = ctx;
    const int arity = list->arity;
    kerb_track *t = &list->p->track;
    char buf[128];
    snprintf(buf, sizeof buf, "%s", text);
    double v[4];
    int got = 0;
    char *cursor = buf;
    while (*cursor) {
        while (*cursor == ' ' || *cursor == '\t') ++cursor;
        if (!*cursor) break;
        char *end = cursor;
        while (*end && *end != ' ' && *end != '\t') ++end;
        const char saved = *end;
        *end = '\0';
        if (got >= arity || !kerb_io_parse_double(cursor, &v[got])) {
            *end = saved;
            got = -1;
            break;
        }
        ++got;
        *end = saved;
        cursor = end;
    }
    if (got != arity) {
        static const char *const shapes[] = {"a point 'x y' (two numbers, metres)",
                                             "a slot 'x y heading' (three numbers)",
                                             "a line point 'x y width_left width_right' (four numbers, metres)"};
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "'%s' is not %s", buf, shapes[arity - 2]);
        return 0;
    }
    /* Box2D keeps positions in float: past KERB_MAX_POSITION it loses centimetres. */
    if (fabs(v[0]) > KERB_MAX_POSITION || fabs(v[1]) > KERB_MAX_POSITION) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey,
                     "'%s' lies past KERB_MAX_POSITION (|x| and |y| at most %g m)", buf, KERB_MAX_POSITION);
        return 0;
    }
    if (arity == 4 && (v[2] > KERB_MAX_POSITION || v[3] > KERB_MAX_POSITION)) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "'%s': a width is past KERB_MAX_POSITION (%g m)", buf,
                     KERB_MAX_POSITION);
        return 0;
    }
    if (arity == 4) return add_line_point(ini, list->p, qkey, v);
    if (arity == 2) {
        if (t->point_count >= KERB_TRACK_MAX_POINTS) {
            kerb_io_fail(ini->error, ini->file, ini->line, qkey, "more than %d points in the whole track",
                         KERB_TRACK_MAX_POINTS);
            return 0;
        }
        t->points[t->point_count].x = v[0];
        t->points[t->point_count].y = v[1];
        t->point_count++;
        return 1;
    }
    if (t->grid_count >= KERB_TRACK_MAX_GRID) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "more than %d slots", KERB_TRACK_MAX_GRID);
        return 0;
    }
    kerb_track_slot *slot = &t->grid[t->grid_count++];
    slot->position.x = v[0];
    slot->position.y = v[1];
    slot->heading = list->p->slot_degrees ? v[2] * KERB_IO_PI / 180.0 : v[2];
    return 1;
}

/* Parses "a b c, a b c, ..." into tuples of `arity` numbers. */
static int parse_tuples(kerb_io_ini *ini, track_parse *p, const char *qkey, const char *value, int arity) {
    tuple_list list = {p, arity};
    return kerb_io_parse_list(ini, qkey, value, tuple_item, &list);
}

static int once(kerb_io_ini *ini, int *line_slot, const char *qkey) {
    if (*line_slot) {
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "given twice (first on line %d)", *line_slot);
        return 0;
    }
    *line_slot = ini->line;
    return 1;
}

static int on_value(kerb_io_ini *ini, const char *section, const char *key, const char *value) {
    track_parse *p = ini->user;
    kerb_track *t = &p->track;
    char qkey[64];
    snprintf(qkey, sizeof qkey, "%s%s%s", section, section[0] ? "." : "", key);
    if (kerb_io_ini_is_continuation(ini, key)) {
        switch (p->in_list) {
        case LIST_POINTS:
            return parse_tuples(ini, p, qkey, value, 2);
        case LIST_SLOTS:
            return parse_tuples(ini, p, qkey, value, 3);
        case LIST_LINE_POINTS:
            return parse_tuples(ini, p, qkey, value, 4);
        case LIST_SECTORS:
            return kerb_io_parse_list(ini, qkey, value, sector_item, p);
        case LIST_NONE:
            break;
        }
        kerb_io_fail(ini->error, ini->file, ini->line, qkey,
                     "indented line: only points, slots and sectors continue on indented lines");
        return 0;
    }
    p->in_list = LIST_NONE;
    switch (p->section) {
    case SEC_NONE:
        kerb_io_fail(ini->error, ini->file, ini->line, qkey, "key before any section");
        return 0;
    case SEC_TRACK:
        if (strcmp(key, "name") == 0) {
            if (!once(ini, &p->name_line, qkey)) return 0;
            snprintf(t->name, sizeof t->name, "%s", value);
            return 1;
        }
        if (strcmp(key, "default_surface") == 0) {
            if (!once(ini, &p->default_line, qkey)) return 0;
            if (!surface_from_name(value, &t->default_surface)) {
                kerb_io_fail(ini->error, ini->file, ini->line, qkey,
                             "'%s' is not a surface (asphalt, kerb, grass, gravel, ice)", value);
                return 0;
            }
            return 1;
        }
        break;
    case SEC_WALL:
        if (strcmp(key, "closed") == 0) {
            if (!once(ini, &p->closed_line, qkey)) return 0;
            int closed;
            if (strcmp(value, "yes") == 0 || strcmp(value, "true") == 0 || strcmp(value, "1") == 0)
                closed = 1;
            else if (strcmp(value, "no") == 0 || strcmp(value, "false") == 0 || strcmp(value, "0") == 0)
                closed = 0;
            else {
                kerb_io_fail(ini->error, ini->file, ini->line, qkey, "'%s' is not yes or no", value);
                return 0;
            }
            t->walls[t->wall_count - 1].closed = closed;
            return 1;
        }
        /* A wall's points are read like a zone's. */
        /* fall through */
    case SEC_ZONE:
        if (strcmp(key, "points") == 0) {
            if (!once(ini, &p->points_line, qkey)) return 0;
            p->in_list = LIST_POINTS;
            return parse_tuples(ini, p, qkey, value, 2);
        }
        if (p->section == SEC_ZONE && strcmp(key, "surface") == 0) {
            if (!once(ini, &p->surface_line, qkey)) return 0;
            if (!surface_from_name(value, &t->zones[t->zone_count - 1].surface)) {
                kerb_io_fail(ini->error, ini->file, ini->line, qkey,
                             "'%s' is not a surface (asphalt, kerb, grass, gravel, ice)", value);
                return 0;
            }
            return 1;
        }
        break;
    case SEC_GRID:
        if (strcmp(key, "slots") == 0 || strcmp(key, "slots_deg") == 0) {
            if (!once(ini, &p->slots_line, "grid.slots")) return 0;
            p->slot_degrees = strcmp(key, "slots_deg") == 0;
            p->in_list = LIST_SLOTS;
            return parse_tuples(ini, p, qkey, value, 3);
        }
        break;
    case SEC_LINE:
        if (strcmp(key, "points") == 0) {
            if (!once(ini, &p->line_points_line, qkey)) return 0;
            p->in_list = LIST_LINE_POINTS;
            return parse_tuples(ini, p, qkey, value, 4);
        }
        if (strcmp(key, "sectors") == 0) {
            if (!once(ini, &p->sectors_line, qkey)) return 0;
            p->in_list = LIST_SECTORS;
            return kerb_io_parse_list(ini, qkey, value, sector_item, p);
        }
        break;
    }
    kerb_io_fail(ini->error, ini->file, ini->line, qkey, "unknown key in [%s]", section);
    return 0;
}

kerb_io_result kerb_io_track_parse(const char *text, size_t length, const char *name, kerb_track *track,
                                   kerb_io_error *error) {
    kerb_io_error err;
    const char *file = NULL;
    void *state = NULL;
    const kerb_io_result begun =
        kerb_io_parse_begin(name, text && track, sizeof(track_parse), &err, &file, &state, error);
    if (begun != KERB_IO_OK) return begun;
    track_parse *p = state;
    kerb_io_ini ini;
    kerb_io_ini_init(&ini, text, length, file, &err, p, on_section, on_value);
    kerb_io_result res = kerb_io_ini_run(&ini);
    if (res == KERB_IO_OK) {
        ini.line = 0;
        if (!finish_section(&ini, p)) res = KERB_IO_ERROR_PARSE;
    }
    if (res == KERB_IO_OK) {
        if (!p->track_line)
            res = kerb_io_fail(&err, file, 0, "track", "the [track] section is missing");
        else if (!p->name_line)
            res = kerb_io_fail(&err, file, p->track_line, "track.name", "required key is missing");
        else if (!p->default_line)
            res = kerb_io_fail(&err, file, p->track_line, "track.default_surface", "required key is missing");
        else if (!finish_line(&ini, p))
            res = KERB_IO_ERROR_PARSE;
    }
    if (res == KERB_IO_OK) {
        kerb_track_update_bounds(&p->track);
        *track = p->track;
    } else if (error)
        *error = err;
    free(p);
    return res;
}

kerb_io_result kerb_io_track_load(const char *path, kerb_track *track, kerb_io_error *error) {
    char *text = NULL;
    size_t length = 0;
    kerb_io_result res = kerb_io_read_file(path, &text, &length, error);
    if (res != KERB_IO_OK) return res;
    res = kerb_io_track_parse(text, length, path, track, error);
    free(text);
    return res;
}
