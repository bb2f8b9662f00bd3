/* SPDX-License-Identifier: MIT */
/* The lane functions at 8 doubles a vector, for AVX-512 (x86-64-v4). */
#define KERB_LANES_FILE /* kerb_internal.h: keeps the vectorizers */
#include "kerb_batch.h"

#if KERB_HAVE_LANES
#define KERB_LANES 8
#include "car_lanes.c"
#include "driveline_lanes.c"
#endif
