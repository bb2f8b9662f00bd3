/* SPDX-License-Identifier: MIT */
/* Fuzz target: the car-file parser (kerb_io_car_parse). A def it accepts
 * must validate, build a model and drive a few steps; a file it rejects must
 * leave the outputs untouched. */
#include <math.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    kerb_car_def def, def_before;
    kerb_io_published pub, pub_before;
    kerb_io_error err;
    memset(&def, 0x5a, sizeof def);
    memset(&pub, 0x5a, sizeof pub);
    memset(&err, 0x5a, sizeof err);
    def_before = def;
    pub_before = pub;
    const kerb_io_result r = kerb_io_car_parse((const char *)data, size, "fuzz.ini", &def, &pub, &err);
    FUZZ_CHECK(r == KERB_IO_OK || r == KERB_IO_ERROR_PARSE || r == KERB_IO_ERROR_MEMORY);
    if (r != KERB_IO_OK) {
        fuzz_check_error(&err, r);
        FUZZ_CHECK(memcmp(&def, &def_before, sizeof def) == 0);
        FUZZ_CHECK(memcmp(&pub, &pub_before, sizeof pub) == 0);
        return 0;
    }
    FUZZ_CHECK(memchr(pub.source, '\0', sizeof pub.source) != NULL);
    FUZZ_CHECK(kerb_car_def_validate(&def, NULL) == KERB_OK);
    kerb_car_model model;
    FUZZ_CHECK(kerb_car_model_init(&model, &def, NULL) == KERB_OK);
    /* Validation accepts any max_substep > 0, and kerb_car_step() runs
     * ceil(dt / max_substep) sub-steps: a file with max_substep = 1e-9 makes
     * one 60 Hz step take seconds (tests/data/fuzz/car/tiny_max_substep.ini).
     * Only drive defs with a sane sub-step count. */
    if (1.0 / 60.0 / def.max_substep > 1000.0) return 0;
    kerb_car car;
    const kerb_vec2 origin = {0.0, 0.0};
    FUZZ_CHECK(kerb_car_init(&car, &model, origin, 0.0) == KERB_OK);
    kerb_car_input in = kerb_default_input();
    in.throttle = 1.0;
    in.steer = 0.5;
    for (int k = 0; k < 20; ++k) {
        if (k == 10) in.brake = 1.0;
        const kerb_result s = kerb_car_step(&car, &in, 1.0 / 60.0);
        /* An extreme but valid def may blow up; kerb must then refuse the
         * step, not return a non-finite state. */
        FUZZ_CHECK(s == KERB_OK || s == KERB_ERROR_INVALID_STATE);
        FUZZ_CHECK(isfinite(car.body.position.x) && isfinite(car.body.velocity.y));
    }
    return 0;
}
