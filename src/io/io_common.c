/* SPDX-License-Identifier: MIT */
/* Shared by the readers: errors, whole-file reads, numbers, and inih driven
 * through a line-counting reader so every callback knows its line. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "io_internal.h"

const char *kerb_io_result_string(kerb_io_result result) {
    switch (result) {
    case KERB_IO_OK:
        return "ok";
    case KERB_IO_ERROR_ARGUMENT:
        return "null argument";
    case KERB_IO_ERROR_OPEN:
        return "cannot read file";
    case KERB_IO_ERROR_PARSE:
        return "invalid file contents";
    case KERB_IO_ERROR_MEMORY:
        return "out of memory";
    }
    return "unknown result";
}

char *kerb_io_error_format(const kerb_io_error *error, char *buf, size_t size) {
    if (!buf || size == 0) return buf;
    if (!error) {
        snprintf(buf, size, "(no error)");
    } else if (error->key[0]) {
        snprintf(buf, size, "%s:%d: %s: %s", error->file, error->line, error->key, error->message);
    } else {
        snprintf(buf, size, "%s:%d: %s", error->file, error->line, error->message);
    }
    return buf;
}

static void fill_error(kerb_io_error *error, const char *file, int line, const char *key, const char *fmt,
                       va_list args) {
    if (!error) return;
    snprintf(error->file, sizeof error->file, "%s", file ? file : "(memory)");
    error->line = line;
    snprintf(error->key, sizeof error->key, "%s", key ? key : "");
    vsnprintf(error->message, sizeof error->message, fmt, args);
}

kerb_io_result kerb_io_fail(kerb_io_error *error, const char *file, int line, const char *key, const char *fmt, ...) {
    va_list args;
    va_start(args, fmt);
    fill_error(error, file, line, key, fmt, args);
    va_end(args);
    return KERB_IO_ERROR_PARSE;
}

kerb_io_result kerb_io_read_file(const char *path, char **text, size_t *length, kerb_io_error *error) {
    if (!path) {
        kerb_io_fail(error, "(null)", 0, "", "null path");
        return KERB_IO_ERROR_ARGUMENT;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        kerb_io_fail(error, path, 0, "", "cannot open: %s", strerror(errno));
        return KERB_IO_ERROR_OPEN;
    }
    /* Room for one byte past the limit tells a file of exactly the limit
     * (read) from a larger one (refused), plus the terminating NUL. */
    const size_t limit = (size_t)KERB_IO_MAX_FILE_SIZE;
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    int read_errno = 0;
    if (!buf) {
        fclose(f);
        kerb_io_fail(error, path, 0, "", "out of memory");
        return KERB_IO_ERROR_MEMORY;
    }
    for (;;) {
        if (len + 1 >= cap) {
            if (len > limit) break;
            const size_t next = cap * 2 < limit + 2 ? cap * 2 : limit + 2;
            char *bigger = realloc(buf, next);
            if (!bigger) {
                free(buf);
                fclose(f);
                kerb_io_fail(error, path, 0, "", "out of memory");
                return KERB_IO_ERROR_MEMORY;
            }
            buf = bigger;
            cap = next;
        }
        errno = 0;
        const size_t got = fread(buf + len, 1, cap - 1 - len, f);
        len += got;
        if (got == 0) {
            read_errno = errno;
            break;
        }
    }
    const int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        if (read_errno == EISDIR)
            kerb_io_fail(error, path, 0, "", "is a directory, not a file");
        else
            kerb_io_fail(error, path, 0, "", "read error: %s", read_errno ? strerror(read_errno) : "unknown");
        return KERB_IO_ERROR_OPEN;
    }
    if (len > limit) {
        free(buf);
        kerb_io_fail(error, path, 0, "", "file larger than %ld bytes (KERB_IO_MAX_FILE_SIZE)",
                     (long)KERB_IO_MAX_FILE_SIZE);
        return KERB_IO_ERROR_OPEN;
    }
    buf[len] = '\0';
    *text = buf;
    *length = len;
    return KERB_IO_OK;
}

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

int kerb_io_parse_double(const char *s, double *out) {
    while (is_blank(*s)) ++s;
    if (!*s) return 0;
    /* strtod also takes "nan", "inf" and hex floats: only plain decimals are numbers here. */
    for (const char *p = s; *p && !is_blank(*p); ++p)
        if (!(isdigit((unsigned char)*p) || *p == '.' || *p == '-' || *p == '+' || *p == 'e' || *p == 'E')) return 0;
    char *end = NULL;
    errno = 0;
    const double v = strtod(s, &end);
    if (end == s || errno == ERANGE || !isfinite(v)) return 0;
    while (is_blank(*end)) ++end;
    if (*end) return 0;
    *out = v;
    return 1;
}

const char *kerb_io_number_problem(const char *s) {
    double v;
    if (kerb_io_parse_double(s, &v)) return NULL;
    while (is_blank(*s)) ++s;
    const char *p = s;
    while (*p && !is_blank(*p) &&
           (isdigit((unsigned char)*p) || *p == '.' || *p == '-' || *p == '+' || *p == 'e' || *p == 'E'))
        ++p;
    const char *rest = p;
    while (is_blank(*rest)) ++rest;
    if (p == s || *rest) return "is not a number (plain decimal, such as -1.5 or 2e3)";
    char *end = NULL;
    errno = 0;
    const double w = strtod(s, &end);
    if (end != p) return "is not a number (plain decimal, such as -1.5 or 2e3)";
    if (errno == ERANGE && fabs(w) < 1.0)
        return "is too close to zero for a double (magnitude below 2.2e-308): write 0 or a larger value";
    if (errno == ERANGE || !isfinite(w)) return "is too large for a double (magnitude above 1.8e308)";
    return "is not a number (plain decimal, such as -1.5 or 2e3)";
}

int kerb_io_parse_int(const char *s, int *out) {
    while (is_blank(*s)) ++s;
    if (!*s) return 0;
    char *end = NULL;
    errno = 0;
    const long v = strtol(s, &end, 10);
    if (end == s || errno == ERANGE || v < -1000000L || v > 1000000L) return 0;
    while (is_blank(*end)) ++end;
    if (*end) return 0;
    *out = (int)v;
    return 1;
}

void kerb_io_trim_copy(char *buf, size_t size, const char *s, size_t n) {
    while (n > 0 && is_blank(*s)) {
        ++s;
        --n;
    }
    while (n > 0 && is_blank(s[n - 1])) --n;
    if (size == 0) return;
    if (n >= size) n = size - 1;
    memcpy(buf, s, n);
    buf[n] = '\0';
}

int kerb_io_parse_list(kerb_io_ini *ini, const char *qkey, const char *value,
                       int (*item)(kerb_io_ini *ini, const char *qkey, const char *text, void *ctx), void *ctx) {
    const char *s = value;
    for (;;) {
        const char *comma = strchr(s, ',');
        const size_t n = comma ? (size_t)(comma - s) : strlen(s);
        char buf[128];
        kerb_io_trim_copy(buf, sizeof buf, s, n);
        if (buf[0]) {
            if (!item(ini, qkey, buf, ctx)) return 0;
        } else if (s != value && comma) {
            kerb_io_fail(ini->error, ini->file, ini->line, qkey, "empty element in list");
            return 0;
        }
        if (!comma) break;
        s = comma + 1;
    }
    return 1;
}

/* ---- inih with line numbers ---------------------------------------------- */

/* Records an error unless one is already recorded. */
static void ini_record(kerb_io_ini *ini, int line, const char *key, const char *fmt, ...) {
    if (ini->failed) return;
    va_list args;
    va_start(args, fmt);
    fill_error(ini->error, ini->file, line, key, fmt, args);
    va_end(args);
    ini->failed = 1;
}

/* inih's reader callback: hands over one line at a time, so ini->line is the
 * line inih is about to parse, and looks at section headers itself (inih
 * reports them to nobody). */
static char *line_reader(char *str, int num, void *stream) {
    kerb_io_ini *ini = stream;
    if (ini->failed || ini->pos >= ini->length) return NULL;
    const char *start = ini->text + ini->pos;
    size_t n = 0;
    while (ini->pos + n < ini->length && start[n] != '\n') ++n;
    ini->pos += n + (ini->pos + n < ini->length ? 1 : 0);
    ini->line += 1;
    size_t content = n;
    if (content > 0 && start[content - 1] == '\r') --content;
    if (memchr(start, '\0', content)) {
        ini_record(ini, ini->line, "", "NUL character in text");
        return NULL;
    }
    if (memchr(start, '\r', content)) {
        ini_record(ini, ini->line, "", KERB_IO_BARE_CR_MESSAGE);
        return NULL;
    }
    if (content > KERB_IO_MAX_LINE || (int)content + 2 > num) {
        ini_record(ini, ini->line, "",
                   "line longer than %d characters (continue a list on "
                   "indented lines)",
                   KERB_IO_MAX_LINE);
        return NULL;
    }
    memcpy(str, start, content);
    str[content] = '\n';
    str[content + 1] = '\0';
    ini->continuation = content > 0 && (start[0] == ' ' || start[0] == '\t');
    ini->raw = start;
    ini->raw_length = content;

    size_t i = 0;
    while (i < content && (start[i] == ' ' || start[i] == '\t')) ++i;
    if (i < content && start[i] == '[') {
        if (ini->continuation) {
            ini_record(ini, ini->line, "",
                       "a [section] header must start at the beginning of "
                       "the line");
            return NULL;
        }
        const char *close = memchr(start + i, ']', content - i);
        if (!close) {
            ini_record(ini, ini->line, "", "section header without ']'");
            return NULL;
        }
        char name[64];
        kerb_io_trim_copy(name, sizeof name, start + i + 1, (size_t)(close - (start + i + 1)));
        if (ini->on_section && !ini->on_section(ini, name)) ini->failed = 1;
        if (ini->failed) return NULL;
    }
    return str;
}

int kerb_io_ini_is_continuation(const kerb_io_ini *ini, const char *key) {
    if (!ini->continuation) return 0;
    size_t i = 0;
    while (i < ini->raw_length && (ini->raw[i] == ' ' || ini->raw[i] == '\t')) ++i;
    const size_t k = strlen(key);
    if (i + k > ini->raw_length || memcmp(ini->raw + i, key, k) != 0) return 1;
    i += k;
    while (i < ini->raw_length && (ini->raw[i] == ' ' || ini->raw[i] == '\t')) ++i;
    return !(i < ini->raw_length && (ini->raw[i] == '=' || ini->raw[i] == ':'));
}

static int value_handler(void *user, const char *section, const char *key, const char *value) {
    kerb_io_ini *ini = user;
    if (ini->failed) return 0;
    if (!ini->on_value(ini, section, key, value)) {
        ini->failed = 1;
        return 0;
    }
    return 1;
}

void kerb_io_ini_init(kerb_io_ini *ini, const char *text, size_t length, const char *file, kerb_io_error *error,
                      void *user, int (*on_section)(kerb_io_ini *ini, const char *section),
                      int (*on_value)(kerb_io_ini *ini, const char *section, const char *key, const char *value)) {
    memset(ini, 0, sizeof *ini);
    ini->text = text;
    ini->length = length;
    ini->file = file;
    ini->error = error;
    ini->user = user;
    ini->on_section = on_section;
    ini->on_value = on_value;
}

kerb_io_result kerb_io_ini_run(kerb_io_ini *ini) {
    ini->pos = 0;
    ini->line = 0;
    ini->failed = 0;
    const int ret = ini_parse_stream(line_reader, ini, value_handler, ini);
    if (ret < 0) {
        kerb_io_fail(ini->error, ini->file, 0, "", "out of memory");
        return KERB_IO_ERROR_MEMORY;
    }
    /* inih reports the first line it could not use (a line that is neither a
     * comment, a section nor "key = value"), or the first callback failure. */
    if (ret > 0 && (!ini->failed || (ini->error && ret < ini->error->line))) {
        ini->failed = 0;
        ini_record(ini, ret, "", "expected 'key = value', a [section] or a comment");
    }
    return ini->failed ? KERB_IO_ERROR_PARSE : KERB_IO_OK;
}

kerb_io_result kerb_io_parse_begin(const char *name, int args_ok, size_t state_size, kerb_io_error *err,
                                   const char **file, void **state, kerb_io_error *error) {
    memset(err, 0, sizeof *err);
    *file = name ? name : "(memory)";
    *state = NULL;
    kerb_io_result res = KERB_IO_OK;
    if (!args_ok)
        res = KERB_IO_ERROR_ARGUMENT;
    else if (!(*state = calloc(1, state_size)))
        res = KERB_IO_ERROR_MEMORY;
    if (res != KERB_IO_OK) {
        kerb_io_fail(err, *file, 0, "", res == KERB_IO_ERROR_ARGUMENT ? "null argument" : "out of memory");
        if (error) *error = *err;
    }
    return res;
}
