/* SPDX-License-Identifier: MIT */
/* Drives a car for two seconds in a Box2D world, through the C API only. */
#include <stdio.h>

#include <kerb/kerb.h>
#include <kerb/kerb_box2d.h>

int main(void) {
    kerb_car_def def = kerb_corvette_c5_def();
    kerb_car_model model;
    kerb_car car;
    kerb_vec2 start = {0.0, 0.0};
    if (kerb_car_model_init(&model, &def, NULL) != KERB_OK) return 1;
    if (kerb_car_init(&car, &model, start, 0.0) != KERB_OK) return 1;

    kerb_b2_world_def wd = kerb_b2_default_world_def();
    kerb_b2_world *world = kerb_b2_world_create(&wd);
    if (!world || !kerb_b2_car_add(world, &car)) return 1;

    kerb_car_input in = kerb_default_input();
    in.throttle = 1.0;
    for (int i = 0; i < 120; ++i)
        if (kerb_b2_world_step(world, &in, 1.0 / 60.0, KERB_B2_WORLD_SUBSTEPS) != KERB_OK) return 1;
    kerb_b2_world_destroy(world);

    printf("kerb %s: after 2 s at full throttle x = %.2f m, speed = %.2f m/s\n", kerb_version_string(),
           car.body.position.x, kerb_car_speed(&car));
    return car.body.position.x > 5.0 ? 0 : 1;
}
