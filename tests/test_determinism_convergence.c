/* SPDX-License-Identifier: MIT */
/*
 * Convergence in the step rate: the bundled lap (Corvette C5 on the Kerb
 * Ring, standalone integrator with the track's surfaces under each wheel)
 * is driven for 30 s at 60, 120 and 240 Hz and at 1000 Hz, the reference.
 * At 60 Hz the final position must lie within 1 m and the heading within
 * 0.05 rad of the 1000 Hz run. Every figure is printed; for information the
 * same runs are repeated with max_substep = dt (one internal sub-step per
 * step, i.e. without kerb's sub-stepping).
 *
 *   test_determinism_convergence CAR.ini SCRIPT.csv TRACK.ini
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kerb/kerb.h"
#include "kerb/kerb_io.h"
#include "kerb/kerb_track.h"

#define SECONDS 30.0
#define POSITION_TOLERANCE 1.0 /* m */
#define HEADING_TOLERANCE 0.05 /* rad */

static kerb_track track;

typedef struct run_result {
    kerb_body_state body;
    double distance;
    double top_speed;
    int ok;
} run_result;

static double wrap_angle(double a) {
    while (a > 3.14159265358979323846) a -= 2.0 * 3.14159265358979323846;
    while (a <= -3.14159265358979323846) a += 2.0 * 3.14159265358979323846;
    return a;
}

static run_result run(const kerb_car_def *base, const kerb_input_script *script, int hz, int substep_is_dt) {
    run_result out;
    memset(&out, 0, sizeof out);
    kerb_car_def def = *base;
    const double dt = 1.0 / hz;
    if (substep_is_dt) def.max_substep = dt;
    kerb_car_model model;
    kerb_error err;
    if (kerb_car_model_init(&model, &def, &err) != KERB_OK) {
        printf("model: %s %s\n", err.field, err.message);
        return out;
    }
    kerb_car car;
    const kerb_vec2 start = track.grid_count > 0 ? track.grid[0].position : (kerb_vec2){0.0, 0.0};
    kerb_car_init(&car, &model, start, track.grid_count > 0 ? track.grid[0].heading : 0.0);
    const long steps = (long)(SECONDS * hz + 0.5);
    kerb_car_input in;
    kerb_surface_contact contact;
    for (long k = 0; k < steps; ++k) {
        kerb_input_script_sample(script, (double)k / hz, &in);
        kerb_track_surface_contact(&track, &car, &contact, NULL);
        const kerb_vec2 before = car.body.position;
        const kerb_result r = kerb_car_step_on(&car, &in, &contact, dt);
        if (r != KERB_OK) {
            printf("%d Hz: step %ld: %s\n", hz, k, kerb_result_string(r));
            return out;
        }
        out.distance += hypot(car.body.position.x - before.x, car.body.position.y - before.y);
        const double v = kerb_car_speed(&car);
        if (v > out.top_speed) out.top_speed = v;
    }
    out.body = car.body;
    out.ok = 1;
    return out;
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: %s CAR.ini SCRIPT.csv TRACK.ini\n", argv[0]);
        return 2;
    }
    kerb_car_def def;
    kerb_input_script script;
    kerb_io_error err;
    char buf[600];
    memset(&script, 0, sizeof script);
    if (kerb_io_car_load(argv[1], &def, NULL, &err) != KERB_IO_OK ||
        kerb_input_script_load(argv[2], &script, &err) != KERB_IO_OK ||
        kerb_io_track_load(argv[3], &track, &err) != KERB_IO_OK) {
        fprintf(stderr, "%s\n", kerb_io_error_format(&err, buf, sizeof buf));
        return 1;
    }
    static const int rates[4] = {60, 120, 240, 1000};
    int failed = 0;
    for (int mode = 0; mode < 2; ++mode) {
        if (mode == 0)
            printf("max_substep as in the car file (%.9g s = 1/%.4g s), 30 s of the lap:\n", def.max_substep,
                   1.0 / def.max_substep);
        else
            printf("for information, max_substep = dt (no sub-stepping):\n");
        run_result res[4];
        for (int i = 0; i < 4; ++i) res[i] = run(&def, &script, rates[i], mode);
        if (!res[3].ok) {
            failed = 1;
            continue;
        }
        const run_result *ref = &res[3];
        printf("  1000 Hz: x %.4f m, y %.4f m, heading %.5f rad, speed %.3f m/s, distance %.2f m\n",
               ref->body.position.x, ref->body.position.y, ref->body.heading,
               hypot(ref->body.velocity.x, ref->body.velocity.y), ref->distance);
        for (int i = 0; i < 3; ++i) {
            if (!res[i].ok) {
                if (mode == 0) failed = 1;
                continue;
            }
            const run_result *r = &res[i];
            const double dpos =
                hypot(r->body.position.x - ref->body.position.x, r->body.position.y - ref->body.position.y);
            const double dhead = fabs(wrap_angle(r->body.heading - ref->body.heading));
            const double dspeed =
                hypot(r->body.velocity.x, r->body.velocity.y) - hypot(ref->body.velocity.x, ref->body.velocity.y);
            const int gated = mode == 0 && rates[i] == 60;
            const int pass = dpos <= POSITION_TOLERANCE && dhead <= HEADING_TOLERANCE;
            printf("  %4d Hz: x %.4f m, y %.4f m, heading %.5f rad; vs 1000 Hz: position %.4f m, "
                   "heading %.5f rad, speed %+.4f m/s, distance %+.3f m%s\n",
                   rates[i], r->body.position.x, r->body.position.y, r->body.heading, dpos, dhead, dspeed,
                   r->distance - ref->distance,
                   gated ? (pass ? "  [within 1 m / 0.05 rad: ok]" : "  [within 1 m / 0.05 rad: FAILED]") : "");
            if (gated && !pass) failed = 1;
        }
    }
    kerb_input_script_free(&script);
    printf("%s\n", failed ? "convergence FAILED" : "convergence ok");
    return failed ? 1 : 0;
}
