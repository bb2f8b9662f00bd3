/* SPDX-License-Identifier: MIT */
/* Load: static axle loads and longitudinal weight transfer (seed 1.9). */
#include "kerb_internal.h"

void kerb_load_static_axles(double mass, double gravity, double cg_to_front, double cg_to_rear, double *front,
                            double *rear) {
    const double wheelbase = cg_to_front + cg_to_rear;
    const double weight = mass * gravity;
    /* Moments about each axle: the nearer the CG to an axle, the more it carries. */
    if (front) *front = weight * cg_to_rear / wheelbase;
    if (rear) *rear = weight * cg_to_front / wheelbase;
}

double kerb_load_longitudinal_transfer(double mass, double acceleration, double cg_height, double wheelbase) {
    return mass * acceleration * cg_height / wheelbase;
}
