/* SPDX-License-Identifier: MIT */
/* kerb-replay's HTML viewer: one self-contained page that animates a replay. */
#ifndef KERB_REPLAY_HTML_H
#define KERB_REPLAY_HTML_H

#include <stddef.h>
#include <stdio.h>

#include "kerb/kerb.h"
#include "kerb/kerb_track.h"
#include "replay.h"

/* One car's run for the page. */
typedef struct replay_html_car {
    const char *name;             /* shown beside the car and in the camera list */
    const kerb_car_model *model;  /* body size, wheel places, tyre radii and peaks */
    const replay_sample *samples; /* one per step, sample k at t = k / hz */
    size_t count;                 /* number of samples (>= 1) */
} replay_html_car;

/* Fills the fields of *s that only the page reads (heading, inputs, each
 * wheel's steer, rotation, spin and slip angle) from the car after a step
 * and the input it was stepped with. */
void replay_html_sample(replay_sample *s, const kerb_car *car, const kerb_car_input *input);

/* Writes the page: the track (may be NULL) and car_count (>= 1) cars, all
 * sampled at hz (steps per second, > 0). Numbers are quantised (1 cm,
 * 1 mrad, 0.01 m/s, 1 rpm, 1 % of an input) and delta-coded. Returns 0 on
 * success, -1 if an argument is bad or writing failed. */
int replay_html_write(FILE *f, const kerb_track *track, const replay_html_car *cars, int car_count, double hz,
                      const char *title);

#endif
