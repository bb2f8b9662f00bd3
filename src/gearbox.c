/* SPDX-License-Identifier: MIT */
/* Gearbox and final drive: ratios, rpm from wheel spin, automatic choice (seed 1.1, 2.1). */
#include "kerb_internal.h"

double kerb_gearbox_ratio(const kerb_gearbox_def *gearbox, int gear) { return kerb_gear_ratio(gearbox, gear); }

double kerb_rpm_from_wheel_spin(double wheel_spin, double gear_ratio, double final_drive_ratio) {
    return wheel_spin * gear_ratio * final_drive_ratio * KERB_RPM_PER_RAD_S;
}

double kerb_drive_force(double engine_torque, double gear_ratio, double final_drive_ratio, double efficiency,
                        double wheel_radius) {
    return engine_torque * gear_ratio * final_drive_ratio * efficiency / wheel_radius;
}

int kerb_gearbox_automatic_gear(const kerb_gearbox_def *gearbox, int gear, double rpm) {
    if (gear < 1) return 1;
    if (gear > gearbox->gear_count) return gearbox->gear_count;
    if (rpm > gearbox->upshift_rpm && gear < gearbox->gear_count) return gear + 1;
    if (rpm < gearbox->downshift_rpm && gear > 1) {
        /* Only shift down if the lower gear will not immediately want to shift
         * back up: this margin is the hysteresis that stops hunting. */
        const double lower_rpm = rpm * gearbox->gear_ratios[gear - 2] / gearbox->gear_ratios[gear - 1];
        if (lower_rpm < gearbox->upshift_rpm - gearbox->auto_hysteresis_rpm) return gear - 1;
    }
    return gear;
}
