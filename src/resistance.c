/* SPDX-License-Identifier: MIT */
/* Resistance: aerodynamic drag and rolling resistance (seed 1.2, 1.3). */
#include "kerb_internal.h"

double kerb_drag_constant(double drag_coefficient, double frontal_area, double air_density) {
    return 0.5 * drag_coefficient * frontal_area * air_density;
}

kerb_vec2 kerb_drag_force(double drag_constant, kerb_vec2 velocity) {
    const double speed = kerb_v2_length(velocity);
    return kerb_v2_scale(velocity, -drag_constant * speed);
}

kerb_vec2 kerb_rolling_resistance_force(double rolling_resistance, kerb_vec2 velocity) {
    return kerb_v2_scale(velocity, -rolling_resistance);
}

kerb_vec2 kerb_rolling_constant_force(double coefficient, double weight, kerb_vec2 velocity) {
    const double speed = kerb_v2_length(velocity);
    if (speed <= 0.0) return kerb_v2(0.0, 0.0); /* at rest it holds nothing: no direction */
    return kerb_v2_scale(velocity, -coefficient * weight / speed);
}

kerb_vec2 kerb_resistance_on_car(const kerb_car_model *m, kerb_vec2 v_local, double rolling_scale, double h) {
    const kerb_body_def *b = &m->def.body;
    const kerb_resistance_def *r = &m->def.resistance;
    kerb_vec2 f = kerb_v2_add(kerb_drag_force(m->drag_constant, v_local),
                              kerb_v2_add(kerb_rolling_resistance_force(r->rolling_resistance * rolling_scale, v_local),
                                          kerb_rolling_constant_force(r->rolling_coefficient * rolling_scale,
                                                                      b->mass * b->gravity, v_local)));
    /* Applied at the centre of mass: it may stop the car within the step,
     * never push it backwards. */
    const double mag = kerb_v2_length(f), speed = kerb_v2_length(v_local);
    if (mag * h > b->mass * speed && mag > 0.0) f = kerb_v2_scale(f, b->mass * speed / (mag * h));
    return f;
}
