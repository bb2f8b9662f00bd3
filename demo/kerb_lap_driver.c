/* SPDX-License-Identifier: MIT */
/*
 * kerb-lap-driver: records an input script by driving a car around a track
 * with a simple closed-loop driver (pure-pursuit steering along the track's
 * line, a speed profile from the line's curvature, a handbrake flick at the
 * tightest corner). It made assets/inputs/lap_kerb_ring.csv:
 *
 *   kerb-lap-driver --car assets/cars/corvette_c5.ini \
 *       --track assets/tracks/kerb_ring.ini \
 *       --out assets/inputs/lap_kerb_ring.csv
 *
 * It steps the car exactly as kerb-replay does by default at 60 Hz (Box2D
 * when built with it, else kerb's own integrator with the track's surfaces)
 * and drives with the values as printed in the script, so replaying the
 * script at 60 Hz retraces the recorded lap bit for bit.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kerb/kerb.h"
#include "kerb/kerb_io.h"
#include "kerb/kerb_track.h"
#ifdef KERB_REPLAY_HAVE_BOX2D
#include "kerb/kerb_box2d.h"
#endif
#include "assets.h"
#include "output.h"

#define HZ 60
#define MAX_CL 4096
#define LATERAL_G 0.75 /* share of the tyres' grip the speed profile uses */
#define BRAKE_G 0.50   /* deceleration the profile plans with (g) */
#define HAIRPIN_RADIUS 30.0

static double cl_x[MAX_CL], cl_y[MAX_CL], cl_s[MAX_CL], cl_v[MAX_CL], cl_r[MAX_CL];
static int cl_n;
static double cl_length;

/* The track's line, as the polyline through its points. */
static int read_centreline(const kerb_track *track) {
    for (int i = 0; i < track->line.point_count && cl_n < MAX_CL; ++i) {
        cl_x[cl_n] = track->line.points[i].position.x;
        cl_y[cl_n] = track->line.points[i].position.y;
        ++cl_n;
    }
    if (cl_n < 3) return 0;
    /* Resample to at most 2 m spacing, so the nearest sample is close to the
     * car's projection onto the line. */
    static double rx[MAX_CL], ry[MAX_CL];
    int m = 0;
    for (int i = 0; i < cl_n && m < MAX_CL; ++i) {
        const int j = (i + 1) % cl_n;
        const double seg = hypot(cl_x[j] - cl_x[i], cl_y[j] - cl_y[i]);
        const int parts = (int)ceil(seg / 2.0);
        for (int k = 0; k < parts && m < MAX_CL; ++k) {
            rx[m] = cl_x[i] + (cl_x[j] - cl_x[i]) * k / parts;
            ry[m] = cl_y[i] + (cl_y[j] - cl_y[i]) * k / parts;
            ++m;
        }
    }
    memcpy(cl_x, rx, sizeof rx);
    memcpy(cl_y, ry, sizeof ry);
    cl_n = m;
    return 1;
}

/* Radius of the circle through three points (large on a straight). */
static double radius3(int a, int b, int c) {
    const double ax = cl_x[a], ay = cl_y[a], bx = cl_x[b], by = cl_y[b], cx = cl_x[c], cy = cl_y[c];
    const double cross = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    const double ab = hypot(bx - ax, by - ay), bc = hypot(cx - bx, cy - by), ca = hypot(ax - cx, ay - cy);
    if (fabs(cross) < 1e-9) return 1e9;
    return ab * bc * ca / (2.0 * fabs(cross));
}

static void speed_profile(double mu, double g) {
    cl_s[0] = 0.0;
    for (int i = 1; i < cl_n; ++i) cl_s[i] = cl_s[i - 1] + hypot(cl_x[i] - cl_x[i - 1], cl_y[i] - cl_y[i - 1]);
    cl_length = cl_s[cl_n - 1] + hypot(cl_x[0] - cl_x[cl_n - 1], cl_y[0] - cl_y[cl_n - 1]);
    for (int i = 0; i < cl_n; ++i) {
        cl_r[i] = radius3((i + cl_n - 4) % cl_n, i, (i + 4) % cl_n);
        cl_v[i] = sqrt(LATERAL_G * mu * g * cl_r[i]);
        if (cl_v[i] > 80.0) cl_v[i] = 80.0;
    }
    /* Backward passes: slow enough to brake for every corner ahead. */
    for (int pass = 0; pass < 2; ++pass)
        for (int k = cl_n - 1; k >= 0; --k) {
            const int i = k, j = (k + 1) % cl_n;
            const double ds = hypot(cl_x[j] - cl_x[i], cl_y[j] - cl_y[i]);
            const double v = sqrt(cl_v[j] * cl_v[j] + 2.0 * BRAKE_G * g * ds);
            if (v < cl_v[i]) cl_v[i] = v;
        }
}

/* Nearest centreline segment to p, searched near the previous one. */
static int nearest(double x, double y, int from) {
    int best = from;
    double bd = 1e300;
    for (int k = -10; k <= 40; ++k) {
        const int i = ((from + k) % cl_n + cl_n) % cl_n;
        const double d = hypot(cl_x[i] - x, cl_y[i] - y);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}

/* Point `ahead` metres along the centreline after sample i. */
static void point_ahead(int i, double ahead, double *x, double *y) {
    int a = i;
    for (;;) {
        const int b = (a + 1) % cl_n;
        const double seg = hypot(cl_x[b] - cl_x[a], cl_y[b] - cl_y[a]);
        if (ahead <= seg || seg <= 0.0) {
            const double u = seg > 0.0 ? ahead / seg : 0.0;
            *x = cl_x[a] + (cl_x[b] - cl_x[a]) * u;
            *y = cl_y[a] + (cl_y[b] - cl_y[a]) * u;
            return;
        }
        ahead -= seg;
        a = b;
    }
}

/* Rounds to the script's printed precision and reads it back, so the
 * recording drives with exactly what the file will say. */
static double printed(double v, char *buf, size_t size) {
    snprintf(buf, size, "%.4f", v);
    if (strcmp(buf, "-0.0000") == 0) snprintf(buf, size, "0.0000");
    return strtod(buf, NULL);
}

static double clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

static const char *const usage_text = "usage: kerb-lap-driver [--car FILE] [--track FILE] --out FILE\n"
                                      "       kerb-lap-driver --help\n"
                                      "\n"
                                      "Drives a lap along a track's line with a simple speed profile and\n"
                                      "records the inputs as an input script (how inputs/lap_kerb_ring.csv was\n"
                                      "made). Files given by name are also looked up in the bundled assets.\n"
                                      "\n"
                                      "  --car FILE         car file (default corvette_c5.ini)\n"
                                      "  --track FILE       track file with a [line] (default kerb_ring.ini)\n"
                                      "  --out FILE         where to write the input script (written whole or not\n"
                                      "                     at all, never over an input, a link or a device)\n";

int main(int argc, char **argv) {
    const char *car_path = "corvette_c5.ini", *track_path = "kerb_ring.ini", *out_path = NULL;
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
        if (!target || i + 1 >= argc) {
            fprintf(stderr, "kerb-lap-driver: %s '%s'\n%s", target ? "no value for" : "unknown option", argv[i],
                    usage_text);
            return 2;
        }
        *target = argv[++i];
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
    if (!read_centreline(&track)) {
        fprintf(stderr, "%s: the track has no [line]\n", track_path);
        return 1;
    }
    kerb_car_model model;
    kerb_error kerr;
    if (kerb_car_model_init(&model, &def, &kerr) != KERB_OK) {
        fprintf(stderr, "%s: %s %s\n", car_path, kerr.field, kerr.message);
        return 1;
    }
    speed_profile(def.rear_tyre.friction, def.body.gravity);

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
            "# A full lap of the Kerb Ring (assets/tracks/kerb_ring.ini) in the Corvette\n"
            "# C5, from the pole slot, anticlockwise, with a handbrake flick into the\n"
            "# hairpin, then braking to a stop past the line. Recorded at %d Hz by\n"
            "# kerb-lap-driver (demo/kerb_lap_driver.c), one row per step, automatic\n"
            "# gearbox (empty gear cells). Replay it at 60 Hz to retrace the lap.\n",
            HZ);
    fprintf(out, "t,throttle,brake,steer,handbrake,gear\n");

    const double dt = 1.0 / HZ;
    const double lock = def.steering.max_angle;
    const double wheelbase = model.wheelbase;
    int idx = nearest(start.x, start.y, 0);
    double travelled = 0.0, last_s = cl_s[idx];
    double last_throttle = 0.0;
    int handbrake_steps = 0, hairpin_done = 0, finished_step = -1;
    long k = 0;
    for (k = 0; k < 200L * HZ; ++k) {
        idx = nearest(car.body.position.x, car.body.position.y, idx);
        double ds = cl_s[idx] - last_s;
        if (ds < -cl_length / 2) ds += cl_length;
        travelled += ds;
        last_s = cl_s[idx];
        const double v = kerb_car_speed(&car);

        /* Pure pursuit. */
        double tx, ty;
        point_ahead(idx, 5.0 + 0.35 * v, &tx, &ty);
        const double c = cos(car.body.heading), s = sin(car.body.heading);
        const double lx = c * (tx - car.body.position.x) + s * (ty - car.body.position.y);
        const double ly = -s * (tx - car.body.position.x) + c * (ty - car.body.position.y);
        const double ld2 = lx * lx + ly * ly;
        const double curvature = ld2 > 1e-6 ? 2.0 * ly / ld2 : 0.0;
        double steer = atan(curvature * wheelbase) / lock;
        steer -= 0.08 * (car.body.yaw_rate - v * curvature) * (v > 5.0 ? 1.0 : 0.0);
        steer = clamp(steer, -1.0, 1.0);

        /* Speed: aim at the profile a little ahead. */
        int look = idx;
        for (int n = 0; n < 5; ++n) look = (look + 1) % cl_n;
        double target = cl_v[look] < cl_v[idx] ? cl_v[look] : cl_v[idx];
        double throttle = 0.0, brake = 0.0, handbrake = 0.0;
        if (finished_step >= 0) {
            target = 0.0;
        }
        const double e = target - v;
        if (e > 0.0)
            throttle = clamp(0.35 * e, 0.0, 1.0);
        else
            brake = clamp(-0.5 * e, 0.0, 1.0);
        /* Feed the throttle in, and back off as the driven wheels near their
         * peak slip: a lap driven on the stable side of the peak replays the
         * same at any step rate (past it, wheelspin starts or not on a hair). */
        double spin = 0.0;
        for (int w = 0; w < KERB_WHEEL_COUNT; ++w) {
            const int driven = w < 2 ? model.axle_drive_share[0] > 0.0 : model.axle_drive_share[1] > 0.0;
            if (driven && car.wheels[w].slip_ratio > spin) spin = car.wheels[w].slip_ratio;
        }
        const double spin_limit = 0.6 * model.peak_slip_ratio[model.axle_drive_share[1] > 0.0 ? 1 : 0];
        if (spin > spin_limit)
            throttle = clamp(last_throttle - 4.0 * dt, 0.0, throttle);
        else
            throttle = clamp(throttle, 0.0, last_throttle + 1.2 * dt);
        last_throttle = throttle;

        /* Handbrake flick on entry to the hairpin. */
        if (!hairpin_done && finished_step < 0 && cl_r[look] < HAIRPIN_RADIUS && travelled > 0.5 * cl_length &&
            v < 16.0) {
            hairpin_done = 1;
            handbrake_steps = (int)(0.15 * HZ);
        }
        if (handbrake_steps > 0) {
            --handbrake_steps;
            handbrake = 1.0;
            throttle = 0.0;
            brake = 0.0;
        }
        if (travelled >= cl_length && finished_step < 0) finished_step = (int)k;
        if (finished_step >= 0 && v < 0.05 && k > finished_step + HZ) break;

        char b1[32], b2[32], b3[32], b4[32];
        kerb_car_input in = kerb_default_input();
        in.throttle = printed(throttle, b1, sizeof b1);
        in.brake = printed(brake, b2, sizeof b2);
        in.steer = printed(steer, b3, sizeof b3);
        in.handbrake = printed(handbrake, b4, sizeof b4);
        in.gear = KERB_GEAR_AUTOMATIC;
        /* Full precision: the replay picks the row with t <= step time + 1e-9. */
        fprintf(out, "%.17g,%s,%s,%s,%s,\n", (double)k / HZ, b1, b2, b3, b4);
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
    }
    if (!kerb_demo_output_commit(&output, "kerb-lap-driver")) return 1;
    printf("lap %s after %.2f s, stopped at %.2f s, %ld rows\n", finished_step >= 0 ? "done" : "NOT done",
           finished_step / (double)HZ, (double)k / HZ, k);
#ifdef KERB_REPLAY_HAVE_BOX2D
    kerb_b2_world_destroy(world);
#endif
    return finished_step >= 0 ? 0 : 1;
}
