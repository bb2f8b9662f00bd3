/* SPDX-License-Identifier: MIT */
/* Brakes: pedal torque with front/rear bias, handbrake on the rear (seed 1.8).
 * The torque is a friction torque: the wheel solve (driveline.c) never lets it
 * reverse a wheel, which is how "brake force is zero at zero speed" holds. */
#include "kerb_internal.h"

void kerb_brakes_wheel_torques(const kerb_brakes_def *brakes, double pedal, double handbrake,
                               double torque[KERB_WHEEL_COUNT]) {
    const double total = kerb_clamp(pedal, 0.0, 1.0) * brakes->max_torque_nm;
    const double front = 0.5 * total * brakes->front_bias;
    const double rear =
        0.5 * total * (1.0 - brakes->front_bias) + kerb_clamp(handbrake, 0.0, 1.0) * brakes->handbrake_torque_nm;
    torque[KERB_WHEEL_FRONT_LEFT] = front;
    torque[KERB_WHEEL_FRONT_RIGHT] = front;
    torque[KERB_WHEEL_REAR_LEFT] = rear;
    torque[KERB_WHEEL_REAR_RIGHT] = rear;
}
