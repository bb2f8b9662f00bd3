/* SPDX-License-Identifier: MIT */
/* Assists: ABS, traction control and stability assist, each with a strength
 * from 0 (off) to 1 (full): the seed's difficulty set through physics. */
#include "kerb_internal.h"

double kerb_assist_grip_torque(double peak_force, double radius, double inertia, double accel, int past_peak) {
    /* Aim a little below the peak: past it the force falls and the wheel runs
     * away (spins or locks), and at low speed the peak is a narrow target. A
     * wheel already past its peak gets less, so that it comes back onto it. */
    const double torque = 0.97 * (peak_force * radius + inertia * accel / radius);
    return past_peak ? 0.6 * torque : torque;
}

double kerb_assist_torque_factor(double strength, double torque, double grip_torque) {
    if (strength <= 0.0 || torque <= grip_torque || torque <= 0.0) return 1.0;
    return 1.0 - strength + strength * grip_torque / torque;
}

double kerb_assist_stability_torque(const kerb_car_model *model, double strength, double v_long, double yaw_rate,
                                    double steer_angle, double friction, double h) {
    if (strength <= 0.0 || fabs(v_long) < 2.0) return 0.0;
    /* Target: the yaw rate of the kinematic path, v tan(delta) / L for the
     * rear axle's speed (the seed's omega = v / R, 2.4), limited to what the
     * tyres can hold on this surface (|r| <= mu g / v). */
    const double g = model->def.body.gravity;
    const double limit = friction * g / fabs(v_long);
    const double target = kerb_clamp(v_long * kerb_tan(steer_angle) / model->wheelbase, -limit, limit);
    /* Removes `strength` of the yaw-rate error per 0.15 s, never more than
     * all of it in one step (which would make it an unstable controller). */
    const double rate = kerb_min(strength / 0.15, 1.0 / h);
    return -model->def.body.yaw_inertia * rate * (yaw_rate - target);
}
