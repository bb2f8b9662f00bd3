/* SPDX-License-Identifier: MIT */
#include "kerb/kerb.h"

#define KERB_STR2(x) #x
#define KERB_STR(x) KERB_STR2(x)

const char *kerb_version_string(void) {
    return KERB_STR(KERB_VERSION_MAJOR) "." KERB_STR(KERB_VERSION_MINOR) "." KERB_STR(KERB_VERSION_PATCH);
}

const char *kerb_result_string(kerb_result result) {
    switch (result) {
    case KERB_OK:
        return "ok";
    case KERB_ERROR_NULL_ARGUMENT:
        return "null argument";
    case KERB_ERROR_INVALID_DEF:
        return "invalid car definition";
    case KERB_ERROR_INVALID_INPUT:
        /* Also what a negative car count or a bad number of substeps gives. */
        return "invalid input (a control that is not a finite number, a negative car count, or a number of substeps "
               "out of range)";
    case KERB_ERROR_INVALID_DT:
        return "invalid time step";
    case KERB_ERROR_INVALID_STATE:
        return "invalid body state (NaN or infinity)";
    case KERB_ERROR_UNINITIALIZED:
        return "model or car not initialised";
    }
    return "unknown result";
}
