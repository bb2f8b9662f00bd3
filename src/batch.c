/* SPDX-License-Identifier: MIT */
/* Many cars at once: the single-car calls in order. One copy of the step
 * serves both, so the batch calls give the same bits by construction. */
#include "kerb_internal.h"

kerb_result kerb_cars_step(kerb_car *const cars[], const kerb_car_input inputs[], const kerb_surface_contact surfaces[],
                           int count, double dt, kerb_result results[]) {
    if (count < 0) return KERB_ERROR_INVALID_INPUT;
    if (count > 0 && (!cars || !inputs)) return KERB_ERROR_NULL_ARGUMENT;
    kerb_result first = KERB_OK;
    for (int i = 0; i < count; ++i) {
        const kerb_result r = kerb_car_step_on(cars[i], &inputs[i], surfaces ? &surfaces[i] : NULL, dt);
        if (results) results[i] = r;
        if (first == KERB_OK) first = r;
    }
    return first;
}

kerb_result kerb_cars_compute_forces(kerb_car *const cars[], const kerb_body_state bodies[],
                                     const kerb_car_input inputs[], const kerb_surface_contact surfaces[], int count,
                                     double dt, kerb_car_forces out[], kerb_result results[]) {
    if (count < 0) return KERB_ERROR_INVALID_INPUT;
    if (count > 0 && (!cars || !bodies || !inputs || !out)) return KERB_ERROR_NULL_ARGUMENT;
    kerb_result first = KERB_OK;
    for (int i = 0; i < count; ++i) {
        const kerb_result r =
            kerb_car_compute_forces(cars[i], &bodies[i], &inputs[i], surfaces ? &surfaces[i] : NULL, dt, &out[i]);
        if (results) results[i] = r;
        if (first == KERB_OK) first = r;
    }
    return first;
}
