/* SPDX-License-Identifier: MIT */
/* Runs a fuzz target's entry point on each file named on the command line:
 * the regression test for inputs the fuzzers found (tests/data/fuzz/), and
 * a way to reproduce a crash without libFuzzer. */
#include "fuzz_common.h"

int main(int argc, char **argv) {
    int count = 0;
    for (int i = 1; i < argc; ++i) {
        FILE *f = fopen(argv[i], "rb");
        if (!f) {
            fprintf(stderr, "cannot open %s\n", argv[i]);
            return 1;
        }
        size_t cap = 4096, len = 0;
        unsigned char *buf = malloc(cap);
        size_t n;
        while (buf && (n = fread(buf + len, 1, cap - len, f)) > 0) {
            len += n;
            if (len == cap) {
                unsigned char *bigger = realloc(buf, cap * 2);
                if (!bigger) {
                    free(buf);
                    buf = NULL;
                    break;
                }
                buf = bigger;
                cap *= 2;
            }
        }
        fclose(f);
        if (!buf) {
            fprintf(stderr, "out of memory reading %s\n", argv[i]);
            return 1;
        }
        /* An exact-size copy, so that reading past the end is caught by
         * AddressSanitizer and valgrind as it would be under libFuzzer. */
        unsigned char *exact = malloc(len > 0 ? len : 1);
        if (!exact) {
            free(buf);
            return 1;
        }
        memcpy(exact, buf, len);
        free(buf);
        LLVMFuzzerTestOneInput(exact, len);
        free(exact);
        ++count;
    }
    printf("%d inputs replayed without a failure\n", count);
    return 0;
}
