/* SPDX-License-Identifier: MIT */
/* kerb-replay's pieces shared between its source files. */
#ifndef KERB_REPLAY_H
#define KERB_REPLAY_H

#include <stddef.h>
#include <stdio.h>

#include "kerb/kerb_track.h"

/* What the plot and the page need from one step. */
typedef struct replay_sample {
    double t;     /* (s) */
    double x, y;  /* centre of mass (m) */
    double speed; /* (m/s) */
    double rpm;
    int gear;
    double slip_ratio[KERB_WHEEL_COUNT];
    int contacts; /* hits the Box2D world reported in the step that ended here */
    /* Filled by replay_html_sample() (html.h), read by the page only. */
    double heading;                           /* (rad) */
    double throttle, brake, steer, handbrake; /* the step's inputs, as clamped by the car */
    double wheel_steer[KERB_WHEEL_COUNT];     /* road-wheel angle (rad), positive left */
    double wheel_rotation[KERB_WHEEL_COUNT];  /* (rad), wrapped to [0, 2 pi) */
    double wheel_spin[KERB_WHEEL_COUNT];      /* (rad/s) */
    double slip_angle[KERB_WHEEL_COUNT];      /* (rad) */
} replay_sample;

/* Writes an SVG picture: the track (walls, zones by surface) with the path
 * coloured by speed, and telemetry charts over time with ticks, laps (the
 * path crossing the line across the first grid slot), contacts and gear
 * shifts marked. driven[i] marks the driven wheels. Returns 0 on success,
 * -1 if writing failed. */
int replay_svg_write(FILE *f, const kerb_track *track, const replay_sample *samples, size_t count,
                     const int driven[KERB_WHEEL_COUNT], const char *title);

#endif
