/* SPDX-License-Identifier: MIT */
/* Load: static axle loads, longitudinal and lateral weight transfer, and the
 * suspension lag that delays them (seed 1.9). */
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

void kerb_load_wheels(const kerb_car_model *m, kerb_vec2 acceleration, double load[KERB_WHEEL_COUNT]) {
    const kerb_body_def *b = &m->def.body;
    const double transfer_long = kerb_load_longitudinal_transfer(b->mass, acceleration.x, b->cg_height, m->wheelbase);
    /* Transfers are bounded so that no axle or wheel carries less than
     * nothing: a lifted wheel hands its load to the other, and the four
     * loads always add up to the car's weight. */
    const double weight = m->static_axle_load_front + m->static_axle_load_rear;
    const double axle_front = kerb_clamp(m->static_axle_load_front - transfer_long, 0.0, weight);
    const double axle_rear = weight - axle_front;
    const double roll = b->mass * acceleration.y * b->cg_height;
    const double lat_front =
        kerb_clamp(roll * b->roll_stiffness_front_share / b->track_front, -0.5 * axle_front, 0.5 * axle_front);
    const double lat_rear =
        kerb_clamp(roll * (1.0 - b->roll_stiffness_front_share) / b->track_rear, -0.5 * axle_rear, 0.5 * axle_rear);
    /* A left (positive) acceleration loads the right-hand wheels. */
    load[KERB_WHEEL_FRONT_LEFT] = 0.5 * axle_front - lat_front;
    load[KERB_WHEEL_FRONT_RIGHT] = 0.5 * axle_front + lat_front;
    load[KERB_WHEEL_REAR_LEFT] = 0.5 * axle_rear - lat_rear;
    load[KERB_WHEEL_REAR_RIGHT] = 0.5 * axle_rear + lat_rear;
    for (int i = 0; i < KERB_WHEEL_COUNT; ++i) load[i] = kerb_max(load[i], 0.0);
}

kerb_vec2 kerb_load_filter_acceleration(const kerb_car_model *m, kerb_vec2 filtered, kerb_vec2 acceleration, double h) {
    const double blend = kerb_min(1.0, h / m->def.body.load_transfer_time);
    filtered.x += blend * (acceleration.x - filtered.x);
    filtered.y += blend * (acceleration.y - filtered.y);
    return filtered;
}
