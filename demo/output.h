/* SPDX-License-Identifier: MIT */
/* Output files of the demo programs, written whole or not at all and never
 * over an input. */
#ifndef KERB_DEMO_OUTPUT_H
#define KERB_DEMO_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

/* One output: written to a temporary file beside path, created exclusively
 * with a unique name (path.partial-XXXXXX), and renamed to path when
 * committed. Only a regular file (or nothing) at path is ever replaced. */
typedef struct kerb_demo_output {
    FILE *f;          /* where to write; NULL if no path was given */
    const char *path; /* the final name */
    char temp[4200];  /* the temporary's name while f is open */
    int slot;         /* index in the signal handler's list, or -1 */
} kerb_demo_output;

/* 0, after a message on stderr prefixed with program, if an output names an
 * input or another output: the same file (device and inode) where both
 * exist, else the same path (resolved directory and file name). NULL
 * entries are skipped. */
int kerb_demo_outputs_check(const char *program, const char *const outputs[], int output_count,
                            const char *const inputs[], int input_count);

/* From now on SIGINT, SIGTERM and SIGHUP remove every open output's
 * temporary file, then end the program as the signal would have. */
void kerb_demo_outputs_clean_on_signal(void);

/* Opens o for path (path NULL: o->f stays NULL and nothing is written).
 * Refuses a path that exists and is not a regular file (a symbolic link, a
 * device, a FIFO, a directory). Returns 1, or 0 after a message on stderr. */
int kerb_demo_output_open(kerb_demo_output *o, const char *program, const char *path);

/* Flushes and closes the temporary, then renames it to o->path (again only
 * over a regular file). Returns 1, or 0 after a message on stderr with the
 * temporary removed. o is closed either way. */
int kerb_demo_output_commit(kerb_demo_output *o, const char *program);

/* Closes and removes the temporary, if open; path is left as it was. */
void kerb_demo_output_discard(kerb_demo_output *o);

#endif
