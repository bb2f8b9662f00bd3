/* SPDX-License-Identifier: MIT */
/* kerb-replay's HTML viewer: one self-contained page that animates a replay. */
#ifndef KERB_REPLAY_HTML_H
#define KERB_REPLAY_HTML_H

#include <stddef.h>
#include <stdio.h>

#include "kerb/kerb.h"
#include "kerb/kerb_track.h"
#include "replay.h"

/* A lap timer's state from a time on: each change of its laps, sectors or
 * lap validity makes one, from the crossing's interpolated time (or the
 * step's time when no crossing caused it). */
typedef struct replay_lap_event {
    double t; /* (s) */
    kerb_lap_timer timer;
} replay_lap_event;

/* One car's lap timer through a run, and its changes. */
typedef struct replay_laps {
    const kerb_track *track; /* NULL: the track has no line, nothing timed */
    kerb_lap_timer timer;
    replay_lap_event *events; /* the first at the start: no lap running */
    size_t count, capacity;
} replay_laps;

/* Starts timing a car at its start position at a time (s), when the track
 * has a valid line (else laps->track stays NULL and the updates do
 * nothing). Returns 0, or -1 for bad arguments or no memory. */
int replay_laps_start(replay_laps *laps, const kerb_track *track, const kerb_car *car, double time);

/* Advances the timer after the car's step that ended at a time (s) and
 * keeps the change, if any. Returns 0, or -1 if the timer refused the
 * update or there is no memory for the change. */
int replay_laps_update(replay_laps *laps, const kerb_car *car, double time);

/* Frees the changes kept. */
void replay_laps_free(replay_laps *laps);

/* One car's run for the page. */
typedef struct replay_html_car {
    const char *name;             /* shown beside the car and in the camera list */
    const kerb_car_model *model;  /* body size, wheel places, tyre radii and peaks */
    const replay_sample *samples; /* one per step, sample k at t = k / hz */
    size_t count;                 /* number of samples (>= 1) */
    const replay_laps *laps;      /* its laps and sectors (NULL or untimed: none shown) */
} replay_html_car;

/* Fills the fields of *s that only the page reads (heading, inputs, each
 * wheel's steer, rotation, spin and slip angle) from the car after a step
 * and the input it was stepped with. */
void replay_html_sample(replay_sample *s, const kerb_car *car, const kerb_car_input *input);

/* Writes the page: the track (may be NULL; its line, sector starts and
 * start/finish drawn when it has one) and car_count (>= 1) cars, all
 * sampled at hz (steps per second, > 0), with their lap timers' changes.
 * Numbers are quantised (1 cm, 1 mrad, 0.01 m/s, 1 rpm, 1 % of an input)
 * and delta-coded. Returns 0 on success, -1 if an argument is bad or
 * writing failed. */
int replay_html_write(FILE *f, const kerb_track *track, const replay_html_car *cars, int car_count, double hz,
                      const char *title);

#endif
