/* SPDX-License-Identifier: MIT */
/* A C program that uses the installed kerb_io: reads a car file (the path
 * is its argument) and drives that car for a second. */
#include <stdio.h>

#include <kerb/kerb.h>
#include <kerb/kerb_io.h>

int main(int argc, char **argv) {
    if (argc != 2) return 2;
    kerb_car_def def;
    kerb_io_error error;
    if (kerb_io_car_load(argv[1], &def, NULL, &error) != KERB_IO_OK) {
        char text[512];
        fprintf(stderr, "%s\n", kerb_io_error_format(&error, text, sizeof text));
        return 1;
    }
    kerb_car_model model;
    kerb_car car;
    kerb_vec2 start = {0.0, 0.0};
    if (kerb_car_model_init(&model, &def, NULL) != KERB_OK) return 1;
    if (kerb_car_init(&car, &model, start, 0.0) != KERB_OK) return 1;
    kerb_car_input input = kerb_default_input();
    input.throttle = 1.0;
    for (int i = 0; i < 60; ++i)
        if (kerb_car_step(&car, &input, 1.0 / 60.0) != KERB_OK) return 1;
    printf("kerb %s: %s at %.2f m/s after 1 s\n", kerb_version_string(), argv[1], kerb_car_speed(&car));
    return kerb_car_speed(&car) > 1.0 ? 0 : 1;
}
