/* SPDX-License-Identifier: MIT */
/* The body: kerb's own rigid-body integrator (seed 1.5-1.7, 2.5). */
#include "kerb_internal.h"

void kerb_body_integrate(kerb_body_state *body, double mass, double yaw_inertia, kerb_vec2 force, double torque,
                         double h) {
    /* Semi-implicit (symplectic) Euler: velocities first, then positions with
     * the new velocities. Stable for the oscillatory yaw and slip modes. */
    body->velocity.x += h * force.x / mass;
    body->velocity.y += h * force.y / mass;
    body->yaw_rate += h * torque / yaw_inertia;
    body->position.x += h * body->velocity.x;
    body->position.y += h * body->velocity.y;
    body->heading += h * body->yaw_rate;
    /* Keep heading in (-pi, pi] so that precision does not decay on long runs. */
    if (body->heading > KERB_PI || body->heading <= -KERB_PI) body->heading = kerb_wrap_angle(body->heading);
}

double kerb_wrap_angle(double angle) {
    /* remainder() is exact: the result is angle - 2 pi n, rounded once. */
    double y = remainder(angle, 2.0 * KERB_PI);
    if (y <= -KERB_PI) y += 2.0 * KERB_PI;
    return y;
}
