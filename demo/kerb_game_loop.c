/* SPDX-License-Identifier: MIT */
/*
 * kerb-game-loop - a complete game loop around kerb, without a window.
 *
 * The "display" delivers frames at uneven intervals (a 60 Hz screen with
 * jitter, a stretch at 144 Hz, a slow stretch at 30 Hz and one long hitch,
 * all from a fixed-seed generator so every run is the same). Physics runs at
 * a fixed rate through kerb_stepper; a simple driver reads its "controls"
 * once per frame; every frame "draws" the car interpolated between the last
 * two physics states, and a few of those frames are printed. Each step's
 * input is recorded as an input script, so
 *
 *     kerb-replay --car assets/cars/corvette_c5.ini --inputs OUT.csv \
 *                 --hz 60 --duration <steps / hz>
 *
 * reproduces the run and prints the same checksum.
 *
 * Usage: kerb-game-loop OUT.csv [--hz N] [--seconds S]
 *   OUT.csv     where to write the recorded inputs
 *   --hz N      physics steps per second (default 60)
 *   --seconds S wall-clock time to run the loop for (default 20)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kerb/kerb.h"
#include "kerb/kerb_loop.h"

#include "output.h"

#define PI 3.14159265358979323846

/* ---- A pretend display clock ------------------------------------------- */

/* xorshift64*: small, fast and the same everywhere. */
typedef struct prng {
    uint64_t state;
} prng;

static uint64_t prng_next(prng *p) {
    p->state ^= p->state >> 12;
    p->state ^= p->state << 25;
    p->state ^= p->state >> 27;
    return p->state * 2685821657736338717ull;
}

/* Uniform in [-1, 1). */
static double prng_signed(prng *p) { return (double)(prng_next(p) >> 11) * (2.0 / 9007199254740992.0) - 1.0; }

/* Length of the next frame (ns), as a real clock would report it: whole
 * nanoseconds, so the stepper's total is exact. */
static int64_t next_frame_ns(prng *p, double wall, int *hitched) {
    double period;
    if (wall > 9.0 && !*hitched) {
        *hitched = 1;
        return INT64_C(750000000); /* a hitch: loading, a debugger, a dragged window */
    }
    if (wall < 6.0)
        period = 1.0 / 60.0 + 0.0015 * prng_signed(p); /* 60 Hz vsync with jitter */
    else if (wall < 12.0)
        period = 1.0 / 144.0 + 0.0004 * prng_signed(p); /* a 144 Hz screen */
    else
        period = 1.0 / 30.0 + 0.004 * prng_signed(p); /* a busy scene at 30 fps */
    return (int64_t)floor(period * 1e9 + 0.5);
}

/* ---- A simple driver --------------------------------------------------- */

/* Controls as the game would read them at the start of a frame, from the
 * car's simulated time (s) and state. */
static kerb_car_input driver(const kerb_car *car) {
    const double t = car->time;
    kerb_car_input in = kerb_default_input();
    if (t < 5.0) {
        in.throttle = t < 0.3 ? 0.6 : 1.0; /* launch, then flat out */
    } else if (t < 11.0) {
        /* A slalom at part throttle. */
        in.throttle = 0.55;
        in.steer = 0.7 * sin((t - 5.0) * 1.6);
    } else if (t < 12.5) {
        in.brake = 0.8; /* brake hard for a corner */
        in.steer = 0.2;
    } else if (t < 13.2) {
        in.steer = 1.0; /* handbrake turn */
        in.handbrake = 1.0;
        in.throttle = 0.3;
    } else {
        /* Power out gently, catching the slide: steer against the yaw. */
        double steer = -0.4 * car->body.yaw_rate;
        if (steer > 1.0) steer = 1.0;
        if (steer < -1.0) steer = -1.0;
        in.throttle = 0.4;
        in.steer = steer;
    }
    return in;
}

/* ---- The loop ---------------------------------------------------------- */

static const char *const usage_text = "usage: kerb-game-loop OUT.csv [--hz N] [--seconds S]\n"
                                      "       kerb-game-loop --help\n"
                                      "\n"
                                      "Runs a fixed-step game loop around the Corvette C5 preset, without a\n"
                                      "window, and records each step's input as an input script.\n"
                                      "\n"
                                      "  OUT.csv      where to write the recorded inputs (written whole or not\n"
                                      "               at all; never over a link or a device)\n"
                                      "  --hz N       physics steps per second (default 60)\n"
                                      "  --seconds S  wall-clock time to run the loop for (default 20)\n";

static void usage(void) { fputs(usage_text, stderr); }

int main(int argc, char **argv) {
    const char *out_path = NULL;
    int hz = 60;
    double seconds = 20.0;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(usage_text, stdout);
            return 0;
        } else if (strcmp(argv[i], "--hz") == 0 && i + 1 < argc) {
            hz = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
            seconds = atof(argv[++i]);
        } else if (argv[i][0] != '-' && !out_path) {
            out_path = argv[i];
        } else {
            usage();
            return 2;
        }
    }
    if (!out_path || !(seconds > 0.0)) {
        usage();
        return 2;
    }

    kerb_car_model model;
    kerb_error error;
    const kerb_car_def def = kerb_corvette_c5_def();
    if (kerb_car_model_init(&model, &def, &error) != KERB_OK) {
        fprintf(stderr, "car: %s: %s\n", error.field, error.message);
        return 1;
    }
    kerb_car car;
    const kerb_vec2 start = {0.0, 0.0};
    kerb_car_init(&car, &model, start, 0.0);

    /* At most 8 steps per frame: a long hitch costs at most 8 steps of work,
     * and the rest of it is dropped. */
    kerb_stepper stepper;
    if (kerb_stepper_init_hz(&stepper, hz, 8) != KERB_OK) {
        fprintf(stderr, "bad --hz %d\n", hz);
        return 2;
    }

    kerb_demo_outputs_clean_on_signal();
    kerb_demo_output output;
    if (!kerb_demo_output_open(&output, "kerb-game-loop", out_path)) return 1;
    FILE *out = output.f;
    kerb_input_recorder recorder;
    if (kerb_input_recorder_init(&recorder, (double)hz, NULL, 0, out, 1) != KERB_RECORD_OK) {
        fprintf(stderr, "%s: cannot write\n", out_path);
        kerb_demo_output_discard(&output);
        return 1;
    }

    printf("kerb game loop: %d Hz physics, %.1f s of frames, Corvette C5\n", hz, seconds);
    printf("%8s %8s %6s %5s %9s %9s %8s %7s %4s %6s %7s\n", "wall_s", "sim_s", "steps", "alpha", "x_m", "y_m",
           "head_deg", "km/h", "gear", "rpm", "fl_rot");

    prng clock = {0x243f6a8885a308d3ull};
    kerb_car prev = car;
    int64_t wall_ns = 0, frames = 0;
    int hitched = 0;
    double next_print = 0.0;
    const int64_t end_ns = (int64_t)floor(seconds * 1e9 + 0.5);
    while (wall_ns < end_ns) {
        const int64_t frame_ns = next_frame_ns(&clock, (double)wall_ns * 1e-9, &hitched);
        wall_ns += frame_ns;
        ++frames;

        kerb_stepper_frame frame;
        kerb_stepper_advance_ns(&stepper, frame_ns, &frame);

        /* Controls are read once per frame and hold for all its steps. */
        const kerb_car_input input = driver(&car);
        for (int i = 0; i < frame.steps; ++i) {
            prev = car;
            kerb_result r = kerb_car_step(&car, &input, stepper.dt);
            if (r != KERB_OK) {
                fprintf(stderr, "step: %s\n", kerb_result_string(r));
                kerb_demo_output_discard(&output);
                return 1;
            }
            kerb_record_result rr = kerb_input_recorder_record(&recorder, &input);
            if (rr != KERB_RECORD_OK) {
                fprintf(stderr, "record: %s\n", kerb_record_result_string(rr));
                kerb_demo_output_discard(&output);
                return 1;
            }
        }
        if (frame.dropped_steps > 0)
            printf("  frame %lld took %.3f s: ran %d steps, dropped %lld (%.3f s)\n", (long long)frames,
                   (double)frame_ns * 1e-9, frame.steps, (long long)frame.dropped_steps, frame.dropped_seconds);

        /* "Draw": the pose between the state before and after the last step. */
        kerb_car_pose pose;
        kerb_car_pose_lerp(&prev, &car, frame.alpha, &pose);
        const double wall = (double)wall_ns * 1e-9;
        if (wall >= next_print) {
            const double sim = kerb_lerp(prev.time, car.time, frame.alpha);
            printf("%8.3f %8.3f %6d %5.3f %9.3f %9.3f %8.2f %7.2f %4d %6.0f %7.3f\n", wall, sim, frame.steps,
                   frame.alpha, pose.position.x, pose.position.y, pose.heading * 180.0 / PI, kerb_car_speed(&car) * 3.6,
                   car.gear, car.engine_rpm, pose.wheel_rotation[KERB_WHEEL_FRONT_LEFT]);
            next_print += 1.0;
        }
    }

    if (kerb_input_recorder_finish(&recorder) != KERB_RECORD_OK) {
        fprintf(stderr, "%s: write failed\n", out_path);
        kerb_demo_output_discard(&output);
        return 1;
    }
    if (!kerb_demo_output_commit(&output, "kerb-game-loop")) return 1;

    printf("frames %lld, wall %.9f s, simulated %.9f s, dropped %.9f s (%lld steps)\n", (long long)frames,
           (double)wall_ns * 1e-9, kerb_stepper_time(&stepper), kerb_stepper_dropped_time(&stepper),
           (long long)stepper.dropped_steps);
    printf("recorded %lld steps in %lld rows to %s\n", (long long)recorder.steps, (long long)recorder.rows, out_path);
    printf("steps %lld hz %d duration %.17g\n", (long long)stepper.total_steps, hz,
           kerb_input_recorder_duration(&recorder));
    printf("checksum 0x%016llx\n", (unsigned long long)kerb_car_checksum(&car));
    return 0;
}
