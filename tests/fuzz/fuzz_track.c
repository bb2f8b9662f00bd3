/* SPDX-License-Identifier: MIT */
/* Fuzz target: the track-file parser (kerb_io_track_parse). A track it
 * accepts has every span inside its points and finite coordinates, and the
 * surface lookup works on it; a rejected file leaves the track untouched. */
#include <math.h>

#include "fuzz_common.h"

static kerb_track track, before;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    kerb_io_error err;
    memset(&track, 0x5a, sizeof track);
    memset(&err, 0x5a, sizeof err);
    before = track;
    const kerb_io_result r = kerb_io_track_parse((const char *)data, size, "fuzz.ini", &track, &err);
    FUZZ_CHECK(r == KERB_IO_OK || r == KERB_IO_ERROR_PARSE || r == KERB_IO_ERROR_MEMORY);
    if (r != KERB_IO_OK) {
        fuzz_check_error(&err, r);
        FUZZ_CHECK(memcmp(&track, &before, sizeof track) == 0);
        return 0;
    }
    FUZZ_CHECK(track.point_count >= 0 && track.point_count <= KERB_TRACK_MAX_POINTS);
    FUZZ_CHECK(track.wall_count >= 0 && track.wall_count <= KERB_TRACK_MAX_WALLS);
    FUZZ_CHECK(track.zone_count >= 0 && track.zone_count <= KERB_TRACK_MAX_ZONES);
    FUZZ_CHECK(track.grid_count >= 0 && track.grid_count <= KERB_TRACK_MAX_GRID);
    FUZZ_CHECK((int)track.default_surface >= 0 && track.default_surface < KERB_SURFACE_COUNT);
    FUZZ_CHECK(memchr(track.name, '\0', sizeof track.name) != NULL);
    for (int i = 0; i < track.point_count; ++i) FUZZ_CHECK(isfinite(track.points[i].x) && isfinite(track.points[i].y));
    for (int i = 0; i < track.wall_count; ++i) {
        const kerb_track_span s = track.walls[i].span;
        FUZZ_CHECK(s.first >= 0 && s.count >= 2 && s.first + s.count <= track.point_count);
    }
    for (int i = 0; i < track.zone_count; ++i) {
        const kerb_track_span s = track.zones[i].span;
        FUZZ_CHECK(s.first >= 0 && s.count >= 3 && s.first + s.count <= track.point_count);
        FUZZ_CHECK((int)track.zones[i].surface >= 0 && track.zones[i].surface < KERB_SURFACE_COUNT);
    }
    for (int i = 0; i < track.grid_count; ++i)
        FUZZ_CHECK(isfinite(track.grid[i].position.x) && isfinite(track.grid[i].position.y) &&
                   isfinite(track.grid[i].heading));
    const kerb_vec2 probe = track.grid_count > 0 ? track.grid[0].position : track.points[0];
    const kerb_surface_type t = kerb_track_surface_at(&track, probe);
    FUZZ_CHECK((int)t >= 0 && t < KERB_SURFACE_COUNT);
    return 0;
}
