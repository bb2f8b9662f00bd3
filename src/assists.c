/* Assists: ABS, traction control and stability assist, each with a strength
 * from 0 (off) to 1 (full): the seed's difficulty set through physics. */
#include "kerb_internal.h"

double kerb_assist_abs_factor(double strength, double slip_ratio, double peak_slip_ratio,
                              double speed) {
    if (strength <= 0.0 || speed < 1.0) return 1.0;
    /* Release the brake as the wheel slips past its peak; reapply as it
     * recovers. The release deepens with the excess (fully released at 1.5
     * times the peak slip) so the cycle is smooth. */
    const double excess = (-slip_ratio - peak_slip_ratio) / peak_slip_ratio;
    return 1.0 - strength * kerb_clamp(2.0 * excess, 0.0, 1.0);
}

double kerb_assist_traction_factor(double strength, double wheel_torque, double grip_torque) {
    if (strength <= 0.0 || wheel_torque <= grip_torque || wheel_torque <= 0.0) return 1.0;
    return 1.0 - strength + strength * grip_torque / wheel_torque;
}

double kerb_assist_stability_torque(const kerb_car_model *model, double strength, double v_long,
                                    double yaw_rate, double steer_angle, double friction, double h) {
    if (strength <= 0.0 || fabs(v_long) < 2.0) return 0.0;
    /* Target: the yaw rate of the kinematic path (seed 2.4), limited to what
     * the tyres can hold (|r| <= mu g / v). */
    const double g = model->def.body.gravity;
    const double limit = friction * g / fabs(v_long);
    const double target = kerb_clamp(v_long * tan(steer_angle) / model->wheelbase, -limit, limit);
    /* Removes `strength` of the yaw-rate error per 0.15 s, never more than
     * all of it in one step (which would make it an unstable controller). */
    const double rate = kerb_min(strength / 0.15, 1.0 / h);
    return -model->def.body.yaw_inertia * rate * (yaw_rate - target);
}
