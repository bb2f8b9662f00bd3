/* SPDX-License-Identifier: MIT */
/*
 * kerb-lap-driver: records an input script by letting kerb's driver
 * (kerb_driver.h) drive a car one lap around a track from the pole slot,
 * then brake to a stop past the line:
 *
 *   kerb-lap-driver --car assets/cars/corvette_c5.ini \
 *       --track assets/tracks/kerb_ring.ini --out lap.csv
 *
 * (assets/inputs/lap_kerb_ring.csv was recorded by its predecessor, with a
 * handbrake flick into the hairpin; its checksum is pinned, so it stays.)
 *
 * It steps the car exactly as kerb-replay does by default at 60 Hz (Box2D
 * when built with it, else kerb's own integrator with the track's surfaces)
 * and drives with the values as printed in the script, so replaying the
 * script at 60 Hz retraces the recorded lap bit for bit.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kerb/kerb.h"
#include "kerb/kerb_driver.h"
#include "kerb/kerb_io.h"
#include "kerb/kerb_track.h"
#ifdef KERB_REPLAY_HAVE_BOX2D
#include "kerb/kerb_box2d.h"
#endif
#include "assets.h"
#include "output.h"

#define HZ 60

/* The last part of a path, for the script's comment. */
static const char *file_name(const char *path) {
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* Rounds to the script's printed precision and reads it back, so the
 * recording drives with exactly what the file will say. */
static double printed(double v, char *buf, size_t size) {
    snprintf(buf, size, "%.4f", v);
    if (strcmp(buf, "-0.0000") == 0) snprintf(buf, size, "0.0000");
    return strtod(buf, NULL);
}

static const char *const usage_text =
    "usage: kerb-lap-driver [--car FILE] [--track FILE] [--skill S] [--seed N] --out FILE\n"
    "       kerb-lap-driver --help\n"
    "\n"
    "Lets kerb's driver (kerb_driver.h) drive a lap of a track from the pole\n"
    "slot and stop past the line, and records the inputs as an input script\n"
    "that kerb-replay retraces at 60 Hz. Files given by name are also looked\n"
    "up in the bundled assets.\n"
    "\n"
    "  --car FILE         car file (default corvette_c5.ini)\n"
    "  --track FILE       track file with a [line] (default kerb_ring.ini)\n"
    "  --skill S          the driver's skill, 0 to 1 (default 1)\n"
    "  --seed N           the driver's seed, 0 to 2^64-1 (default 0: on the line)\n"
    "  --out FILE         where to write the input script (written whole or not\n"
    "                     at all, never over an input, a link or a device)\n";

int main(int argc, char **argv) {
    const char *car_path = "corvette_c5.ini", *track_path = "kerb_ring.ini", *out_path = NULL;
    const char *skill_text = "1", *seed_text = "0";
    for (int i = 1; i < argc; ++i) {
        const char **target = NULL;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(usage_text, stdout);
            return 0;
        } else if (strcmp(argv[i], "--car") == 0)
            target = &car_path;
        else if (strcmp(argv[i], "--track") == 0)
            target = &track_path;
        else if (strcmp(argv[i], "--out") == 0)
            target = &out_path;
        else if (strcmp(argv[i], "--skill") == 0)
            target = &skill_text;
        else if (strcmp(argv[i], "--seed") == 0)
            target = &seed_text;
        if (!target || i + 1 >= argc) {
            fprintf(stderr, "kerb-lap-driver: %s '%s'\n%s", target ? "no value for" : "unknown option", argv[i],
                    usage_text);
            return 2;
        }
        *target = argv[++i];
    }
    char *end = NULL;
    const double skill = strtod(skill_text, &end);
    if (!end || *end || end == skill_text || !(skill >= 0.0 && skill <= 1.0)) {
        fprintf(stderr, "kerb-lap-driver: --skill %s: expected a number from 0 to 1\n", skill_text);
        return 2;
    }
    errno = 0;
    const unsigned long long seed = strtoull(seed_text, &end, 10);
    if (!end || *end || end == seed_text || errno || seed_text[0] == '-') {
        fprintf(stderr, "kerb-lap-driver: --seed %s: expected an integer 0 to 2^64-1\n", seed_text);
        return 2;
    }
    if (!out_path) {
        fprintf(stderr, "kerb-lap-driver: --out FILE is required\n%s", usage_text);
        return 2;
    }
    char car_buf[4300], track_buf[4300];
    car_path = kerb_demo_find_asset(argv[0], "cars", car_path, car_buf, sizeof car_buf);
    track_path = kerb_demo_find_asset(argv[0], "tracks", track_path, track_buf, sizeof track_buf);
    const char *const inputs[2] = {car_path, track_path};
    if (!kerb_demo_outputs_check("kerb-lap-driver", &out_path, 1, inputs, 2)) return 1;
    kerb_demo_outputs_clean_on_signal();
    kerb_car_def def;
    kerb_io_error err;
    char msg[600];
    if (kerb_io_car_load(car_path, &def, NULL, &err) != KERB_IO_OK) {
        fprintf(stderr, "%s\n", kerb_io_error_format(&err, msg, sizeof msg));
        return 1;
    }
    static kerb_track track;
    if (kerb_io_track_load(track_path, &track, &err) != KERB_IO_OK) {
        fprintf(stderr, "%s\n", kerb_io_error_format(&err, msg, sizeof msg));
        return 1;
    }
    kerb_car_model model;
    kerb_error kerr;
    if (kerb_car_model_init(&model, &def, &kerr) != KERB_OK) {
        fprintf(stderr, "%s: %s %s\n", car_path, kerr.field, kerr.message);
        return 1;
    }
    static kerb_driver driver;
    if (kerb_driver_init(&driver, &model, &track, skill, (uint64_t)seed) != KERB_OK) {
        fprintf(stderr, "%s: the track has no [line]\n", track_path);
        return 1;
    }

    kerb_vec2 start = {0.0, 0.0};
    double heading = 0.0;
    if (track.grid_count > 0) {
        start = track.grid[0].position;
        heading = track.grid[0].heading;
    }
    kerb_car car;
    kerb_car_init(&car, &model, start, heading);
#ifdef KERB_REPLAY_HAVE_BOX2D
    const kerb_b2_world_def wd = kerb_b2_default_world_def();
    kerb_b2_world *world = kerb_b2_world_create(&wd);
    if (!world || kerb_b2_world_set_track(world, &track) != KERB_OK || !kerb_b2_car_add(world, &car)) {
        fprintf(stderr, "cannot set up the Box2D world\n");
        return 1;
    }
#endif
    kerb_demo_output output;
    if (!kerb_demo_output_open(&output, "kerb-lap-driver", out_path)) return 1;
    FILE *out = output.f;
    fprintf(out,
            "# A lap of %s in %s by kerb's driver (kerb_driver.h, skill %g,\n"
            "# seed %llu), from the pole slot, then braking to a stop past the line.\n"
            "# Recorded at %d Hz by kerb-lap-driver, one row per step; an empty gear\n"
            "# cell is the automatic gearbox. Replay it at 60 Hz to retrace the lap.\n",
            file_name(track_path), file_name(car_path), skill, seed, HZ);
    fprintf(out, "t,throttle,brake,steer,handbrake,gear\n");

    const double dt = 1.0 / HZ;
    kerb_lap_timer timer;
    kerb_lap_timer_init(&timer, NULL, &track, car.body.position, 0.0);
    int finished_step = -1;
    long k = 0;
    for (k = 0; k < 200L * HZ; ++k) {
        kerb_car_input driven;
        if (kerb_driver_control(&driver, &car, NULL, 0, dt, &driven) != KERB_OK) {
            fprintf(stderr, "the driver cannot drive the car\n");
            kerb_demo_output_discard(&output);
            return 1;
        }
        double throttle = driven.throttle, brake = driven.brake, steer = driven.steer, handbrake = driven.handbrake;
        if (finished_step < 0 && timer.laps >= 1) finished_step = (int)k;
        if (finished_step >= 0) {
            /* The lap is done: straight on, braking to a stop. */
            throttle = 0.0;
            brake = 1.0;
            if (kerb_car_speed(&car) < 0.05 && k > finished_step + HZ) break;
        }
        char b1[32], b2[32], b3[32], b4[32];
        kerb_car_input in = kerb_default_input();
        in.throttle = printed(throttle, b1, sizeof b1);
        in.brake = printed(brake, b2, sizeof b2);
        in.steer = printed(steer, b3, sizeof b3);
        in.handbrake = printed(handbrake, b4, sizeof b4);
        in.gear = driven.gear;
        /* Full precision: the replay picks the row with t <= step time + 1e-9. */
        char gear[16] = "";
        if (in.gear != KERB_GEAR_AUTOMATIC) snprintf(gear, sizeof gear, "%d", in.gear);
        fprintf(out, "%.17g,%s,%s,%s,%s,%s\n", (double)k / HZ, b1, b2, b3, b4, gear);
        kerb_result r;
#ifdef KERB_REPLAY_HAVE_BOX2D
        r = kerb_b2_world_step(world, &in, dt, KERB_B2_WORLD_SUBSTEPS);
#else
        kerb_surface_contact contact;
        kerb_track_surface_contact(&track, &car, &contact, NULL);
        r = kerb_car_step_on(&car, &in, &contact, dt);
#endif
        if (r != KERB_OK) {
            fprintf(stderr, "step: %s\n", kerb_result_string(r));
            kerb_demo_output_discard(&output);
            return 1;
        }
        kerb_lap_timer_update_car(&timer, &track, &car, (double)(k + 1) / HZ, NULL);
    }
    if (!kerb_demo_output_commit(&output, "kerb-lap-driver")) return 1;
    printf("lap %s after %.2f s (lap time %.2f s from the line), stopped at %.2f s, %ld rows\n",
           finished_step >= 0 ? "done" : "NOT done", finished_step / (double)HZ, timer.last_lap, (double)k / HZ, k);
#ifdef KERB_REPLAY_HAVE_BOX2D
    kerb_b2_world_destroy(world);
#endif
    return finished_step >= 0 ? 0 : 1;
}
