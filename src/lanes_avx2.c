/* SPDX-License-Identifier: MIT */
/* The lane functions at 4 doubles a vector, for AVX2 (x86-64-v3). */
#define KERB_LANES_FILE /* kerb_internal.h: keeps the vectorizers */
#include "kerb_batch.h"

#if KERB_HAVE_LANES
#define KERB_LANES 4
#include "car_lanes.c"
#include "driveline_lanes.c"
#endif
