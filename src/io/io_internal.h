/* SPDX-License-Identifier: MIT */
/* Private helpers shared by kerb_io's readers. Not installed. */
#ifndef KERB_IO_INTERNAL_H
#define KERB_IO_INTERNAL_H

#include <stddef.h>

#include "kerb/kerb_io.h"

#define KERB_IO_PI 3.14159265358979323846

/* Fills *error (if not NULL) and returns KERB_IO_ERROR_PARSE. */
kerb_io_result kerb_io_fail(kerb_io_error *error, const char *file, int line, const char *key, const char *fmt, ...);

/* Reads a whole file into a malloc'd buffer (NUL-terminated; *length
 * excludes the NUL). Fills *error on failure, a NULL path included. */
kerb_io_result kerb_io_read_file(const char *path, char **text, size_t *length, kerb_io_error *error);

/* The start every reader shares: clears *err, names the file ("(memory)"
 * if name is NULL), refuses missing arguments (args_ok == 0) and allocates
 * the reader's zeroed state. On failure fills *error (if not NULL) too. */
kerb_io_result kerb_io_parse_begin(const char *name, int args_ok, size_t state_size, kerb_io_error *err,
                                   const char **file, void **state, kerb_io_error *error);

/* Parses a whole string as a finite double (surrounding blanks allowed). */
int kerb_io_parse_double(const char *s, double *out);

/* Why kerb_io_parse_double() refuses s, as a phrase that follows the
 * quoted text ("is not a number ...", "is too close to zero ..."); NULL if
 * it does not. */
const char *kerb_io_number_problem(const char *s);

/* What the readers say of a carriage return that does not end a line. */
#define KERB_IO_BARE_CR_MESSAGE                                                                                        \
    "carriage return inside a line: lines must end with LF or CR LF (old Mac files end lines with CR alone)"

/* Parses a whole string as an int (surrounding blanks allowed). */
int kerb_io_parse_int(const char *s, int *out);

/* Copies s without leading/trailing blanks into buf (truncates). */
void kerb_io_trim_copy(char *buf, size_t size, const char *s, size_t n);

/* An INI document read through inih with line numbers. The callback gets
 * the section, key and value of each "key = value" line, whether the line
 * is a continuation (an indented line extending the previous key), and the
 * line number. on_section is called for each "[section]" header line.
 * Either returns 0 to stop with an error it has recorded. */
typedef struct kerb_io_ini {
    const char *text;
    size_t length;
    size_t pos;
    int line;
    int continuation; /* the line being parsed started with blanks */
    const char *raw;  /* the line being parsed, as in the text */
    size_t raw_length;
    int failed; /* a callback or the reader recorded an error */
    const char *file;
    kerb_io_error *error;
    void *user;
    int (*on_section)(struct kerb_io_ini *ini, const char *section);
    int (*on_value)(struct kerb_io_ini *ini, const char *section, const char *key, const char *value);
} kerb_io_ini;

/* Whether the current callback comes from an indented line continuing the
 * previous key's value (rather than a "key = value" line). */
int kerb_io_ini_is_continuation(const kerb_io_ini *ini, const char *key);

/* Sets up *ini to read text (file names it in errors, recorded in *error)
 * with the two callbacks and their user pointer; everything else zero. */
void kerb_io_ini_init(kerb_io_ini *ini, const char *text, size_t length, const char *file, kerb_io_error *error,
                      void *user, int (*on_section)(kerb_io_ini *ini, const char *section),
                      int (*on_value)(kerb_io_ini *ini, const char *section, const char *key, const char *value));

/* Runs inih over ini->text. Returns KERB_IO_OK or the error recorded. */
kerb_io_result kerb_io_ini_run(kerb_io_ini *ini);

/* Splits a comma-separated value of key qkey and calls item on each element
 * (trimmed; at most 127 characters) with ctx. An empty element is an
 * error unless it is the first or the last (a leading or trailing comma).
 * Returns 0 as soon as item does (which records its error), or on an
 * empty element. */
int kerb_io_parse_list(kerb_io_ini *ini, const char *qkey, const char *value,
                       int (*item)(kerb_io_ini *ini, const char *qkey, const char *text, void *ctx), void *ctx);

#endif
