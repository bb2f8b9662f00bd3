/* SPDX-License-Identifier: MIT */
/* Shared by the parser fuzz targets: a failed check aborts, which libFuzzer
 * reports as a crash (and the regression replay as a failed test). */
#ifndef KERB_FUZZ_COMMON_H
#define KERB_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kerb/kerb_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_CHECK(cond)                                                                                               \
    do {                                                                                                               \
        if (!(cond)) {                                                                                                 \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);                                   \
            abort();                                                                                                   \
        }                                                                                                              \
    } while (0)

/* Every text field of an error is terminated inside its array, and a
 * failure names a reason. */
static inline void fuzz_check_error(const kerb_io_error *e, kerb_io_result r) {
    FUZZ_CHECK(memchr(e->file, '\0', sizeof e->file) != NULL);
    FUZZ_CHECK(memchr(e->key, '\0', sizeof e->key) != NULL);
    FUZZ_CHECK(memchr(e->message, '\0', sizeof e->message) != NULL);
    FUZZ_CHECK(e->line >= 0);
    if (r != KERB_IO_OK) FUZZ_CHECK(e->message[0] != '\0');
    char buf[600];
    kerb_io_error_format(e, buf, sizeof buf);
    FUZZ_CHECK(memchr(buf, '\0', sizeof buf) != NULL);
}

#endif
