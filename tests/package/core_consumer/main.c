/* SPDX-License-Identifier: MIT */
/* A C program that uses the installed kerb: drives the C5 for a second. */
#include <stdio.h>

#include <kerb/kerb.h>

int main(void) {
    kerb_car_def def = kerb_corvette_c5_def();
    kerb_car_model model;
    kerb_error error;
    if (kerb_car_model_init(&model, &def, &error) != KERB_OK) {
        fprintf(stderr, "%s: %s\n", error.field, error.message);
        return 1;
    }
    kerb_car car;
    kerb_vec2 start = {0.0, 0.0};
    kerb_car_init(&car, &model, start, 0.0);
    kerb_car_input input = kerb_default_input();
    input.throttle = 1.0;
    for (int i = 0; i < 60; ++i) kerb_car_step(&car, &input, 1.0 / 60.0);
    printf("kerb %s: %.2f m/s after 1 s\n", kerb_version_string(), kerb_car_speed(&car));
    return kerb_car_speed(&car) > 1.0 ? 0 : 1;
}
