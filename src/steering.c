/* SPDX-License-Identifier: MIT */
/* Steering: lock, speed sensitivity, Ackermann; low-speed turning geometry (seed 2.4). */
#include "kerb_internal.h"

double kerb_steering_lock(const kerb_steering_def *steering, double speed) {
    return steering->max_angle / (1.0 + steering->speed_sensitivity * fabs(speed));
}

void kerb_steering_ackermann(const kerb_steering_def *steering, double wheelbase, double track, double angle,
                             double *left, double *right) {
    double l = angle, r = angle;
    if (angle != 0.0 && steering->ackermann > 0.0) {
        /* Both wheels point at one turn centre on the rear axle line:
         * tan(inner) = L / (R - t/2), tan(outer) = L / (R + t/2), R = L / tan(angle). */
        const double radius = wheelbase / kerb_tan(fabs(angle));
        /* atan2 keeps the inner angle sensible even when the turn centre
         * falls inside the track (extreme lock on a short car). */
        const double inner = kerb_min(kerb_atan2(wheelbase, radius - 0.5 * track), 1.5);
        const double outer = kerb_atan(wheelbase / (radius + 0.5 * track));
        const double a = steering->ackermann;
        const double in = (1.0 - a) * fabs(angle) + a * inner;
        const double out = (1.0 - a) * fabs(angle) + a * outer;
        if (angle > 0.0) { /* turning left: the left wheel is inside */
            l = in;
            r = out;
        } else {
            l = -out;
            r = -in;
        }
    }
    if (left) *left = l;
    if (right) *right = r;
}

double kerb_cornering_radius(double wheelbase, double steer_angle) {
    double s, c;
    kerb_sincos(steer_angle, &s, &c);
    return s == 0.0 ? INFINITY : wheelbase / s;
}

double kerb_cornering_yaw_rate(double speed, double wheelbase, double steer_angle) {
    double s, c;
    kerb_sincos(steer_angle, &s, &c);
    return speed * s / wheelbase;
}

double kerb_steering_step(const kerb_car_model *m, double angle_now, const double front_now[2], double steer,
                          double speed, double h, double wheel_angle[KERB_WHEEL_COUNT]) {
    const kerb_steering_def *s = &m->def.steering;
    /* Rate-limited toward the speed-dependent lock (seed 2.4). */
    const double target = steer * kerb_steering_lock(s, speed);
    const double max_change = s->rate * h;
    const double angle = angle_now + kerb_clamp(target - angle_now, -max_change, max_change);
    wheel_angle[KERB_WHEEL_FRONT_LEFT] = front_now[0];
    wheel_angle[KERB_WHEEL_FRONT_RIGHT] = front_now[1];
    wheel_angle[KERB_WHEEL_REAR_LEFT] = wheel_angle[KERB_WHEEL_REAR_RIGHT] = 0.0;
    /* The Ackermann split costs three trigonometric calls: only redo it when
     * the steering moved (a new car's wheels start straight, as its angle). */
    if (angle != angle_now)
        kerb_steering_ackermann(s, m->wheelbase, m->def.body.track_front, angle, &wheel_angle[KERB_WHEEL_FRONT_LEFT],
                                &wheel_angle[KERB_WHEEL_FRONT_RIGHT]);
    return angle;
}
