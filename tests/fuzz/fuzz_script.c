/* SPDX-License-Identifier: MIT */
/* Fuzz target: the input-script parser (kerb_input_script_parse). A script
 * it accepts has strictly increasing, finite times and in-range controls; a
 * rejected one leaves the script untouched and nothing allocated. */
#include <math.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    kerb_input_script script;
    kerb_io_error err;
    memset(&script, 0, sizeof script);
    memset(&err, 0x5a, sizeof err);
    const kerb_io_result r = kerb_input_script_parse((const char *)data, size, "fuzz.csv", &script, &err);
    FUZZ_CHECK(r == KERB_IO_OK || r == KERB_IO_ERROR_PARSE || r == KERB_IO_ERROR_MEMORY);
    if (r != KERB_IO_OK) {
        fuzz_check_error(&err, r);
        FUZZ_CHECK(script.rows == NULL && script.row_count == 0);
        return 0;
    }
    FUZZ_CHECK(script.row_count == 0 || script.rows != NULL);
    for (size_t i = 0; i < script.row_count; ++i) {
        const kerb_input_row *row = &script.rows[i];
        FUZZ_CHECK(isfinite(row->t) && row->t >= 0.0);
        if (i > 0) FUZZ_CHECK(row->t > script.rows[i - 1].t);
        FUZZ_CHECK(row->input.throttle >= 0.0 && row->input.throttle <= 1.0);
        FUZZ_CHECK(row->input.brake >= 0.0 && row->input.brake <= 1.0);
        FUZZ_CHECK(row->input.handbrake >= 0.0 && row->input.handbrake <= 1.0);
        FUZZ_CHECK(row->input.steer >= -1.0 && row->input.steer <= 1.0);
        FUZZ_CHECK(row->input.gear == KERB_GEAR_AUTOMATIC ||
                   (row->input.gear >= KERB_GEAR_REVERSE && row->input.gear <= KERB_MAX_GEARS));
    }
    const double end = kerb_input_script_end_time(&script);
    FUZZ_CHECK(isfinite(end) && end >= 0.0);
    kerb_car_input in;
    static const double probes[5] = {-1.0, 0.0, 0.5, 1e9, -0.0};
    for (int i = 0; i < 5; ++i) {
        const long idx = kerb_input_script_sample(&script, probes[i], &in);
        FUZZ_CHECK(idx >= -1 && idx < (long)script.row_count);
    }
    if (script.row_count > 0) {
        const long idx = kerb_input_script_sample(&script, end, &in);
        FUZZ_CHECK(idx == (long)script.row_count - 1);
    }
    kerb_input_script_free(&script);
    FUZZ_CHECK(script.rows == NULL && script.row_count == 0);
    return 0;
}
