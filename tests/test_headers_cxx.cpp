/* SPDX-License-Identifier: MIT */
// kerb's C headers compile as C++ and link from C++ code.
#include "kerb/kerb.h"
#include "kerb/kerb_report.h"
#include "kerb/kerb_track.h"

int main() {
    kerb_car_def def = kerb_default_car_def();
    return kerb_car_def_validate(&def, nullptr) == KERB_OK ? 0 : 1;
}
