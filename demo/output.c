/* SPDX-License-Identifier: MIT */
#define _XOPEN_SOURCE 700
#include "output.h"

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

#define MAX_OPEN_OUTPUTS 8

/* The temporaries the signal handler removes: set before a temporary exists
 * and cleared before it is removed or renamed, so the handler never
 * unlinks a name that is not ours. */
static const char *volatile open_temps[MAX_OPEN_OUTPUTS];

static void remove_temps_and_die(int sig) {
    for (int i = 0; i < MAX_OPEN_OUTPUTS; ++i) {
        const char *t = open_temps[i];
        if (t) unlink(t);
    }
    signal(sig, SIG_DFL);
    raise(sig);
}

void kerb_demo_outputs_clean_on_signal(void) {
    static const int signals[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t i = 0; i < sizeof signals / sizeof signals[0]; ++i) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = remove_temps_and_die;
        sigemptyset(&sa.sa_mask);
        for (size_t k = 0; k < sizeof signals / sizeof signals[0]; ++k) sigaddset(&sa.sa_mask, signals[k]);
        sigaction(signals[i], &sa, NULL);
    }
}

/* What a path names: the file (if it exists) and its resolved path (the
 * real directory, then the file name), for paths of files not made yet. */
typedef struct file_id {
    int exists;
    dev_t dev;
    ino_t ino;
    char where[PATH_MAX + 256];
} file_id;

static void identify(const char *path, file_id *id) {
    memset(id, 0, sizeof *id);
    struct stat st;
    if (stat(path, &st) == 0) {
        id->exists = 1;
        id->dev = st.st_dev;
        id->ino = st.st_ino;
    }
    char dir[PATH_MAX + 256];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    const char *base = path;
    if (slash) {
        base = path + (slash - dir) + 1;
        if (slash == dir)
            dir[1] = '\0';
        else
            *slash = '\0';
    } else {
        snprintf(dir, sizeof dir, ".");
    }
    char real[PATH_MAX];
    if (realpath(dir, real))
        snprintf(id->where, sizeof id->where, "%s/%s", real, base);
    else
        snprintf(id->where, sizeof id->where, "%s", path);
}

static int same_file(const file_id *a, const file_id *b) {
    if (a->exists && b->exists) return a->dev == b->dev && a->ino == b->ino;
    return strcmp(a->where, b->where) == 0;
}

int kerb_demo_outputs_check(const char *program, const char *const outputs[], int output_count,
                            const char *const inputs[], int input_count) {
    for (int i = 0; i < output_count; ++i) {
        if (!outputs[i]) continue;
        file_id out;
        identify(outputs[i], &out);
        for (int k = 0; k < input_count; ++k) {
            if (!inputs[k]) continue;
            file_id in;
            identify(inputs[k], &in);
            if (same_file(&out, &in)) {
                fprintf(stderr, "%s: output %s is the input %s: refusing to overwrite an input\n", program, outputs[i],
                        inputs[k]);
                return 0;
            }
        }
        for (int k = 0; k < i; ++k) {
            if (!outputs[k]) continue;
            file_id other;
            identify(outputs[k], &other);
            if (same_file(&out, &other)) {
                fprintf(stderr, "%s: outputs %s and %s are the same file: name two different files\n", program,
                        outputs[k], outputs[i]);
                return 0;
            }
        }
    }
    return 1;
}

static const char *kind_of(mode_t m) {
    if (S_ISLNK(m)) return "a symbolic link";
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

/* 1 if path does not exist or is a regular file (not a link to one). */
static int replaceable(const char *program, const char *path) {
    struct stat st;
    if (lstat(path, &st) != 0) {
        if (errno == ENOENT) return 1;
        fprintf(stderr, "%s: cannot write %s: %s\n", program, path, strerror(errno));
        return 0;
    }
    if (S_ISREG(st.st_mode)) return 1;
    fprintf(stderr, "%s: %s is %s: only regular files are replaced (name a file, not a link or device)\n", program,
            path, kind_of(st.st_mode));
    return 0;
}

static int free_slot(void) {
    for (int i = 0; i < MAX_OPEN_OUTPUTS; ++i)
        if (!open_temps[i]) return i;
    return -1;
}

/* Blocks the signals whose handler removes the temporaries; *old gets the
 * mask to restore. */
static void block_cleanup_signals(sigset_t *old) {
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigaddset(&block, SIGHUP);
    sigprocmask(SIG_BLOCK, &block, old);
}

int kerb_demo_output_open(kerb_demo_output *o, const char *program, const char *path) {
    memset(o, 0, sizeof *o);
    o->slot = -1;
    o->path = path;
    if (!path) return 1;
    if (!replaceable(program, path)) return 0;
    const int w = snprintf(o->temp, sizeof o->temp, "%s.partial-XXXXXX", path);
    const int slot = free_slot();
    if (w <= 0 || (size_t)w >= sizeof o->temp || slot < 0) {
        fprintf(stderr, "%s: cannot write %s: name too long or too many outputs\n", program, path);
        return 0;
    }
    /* Blocked while the handler's list and the file disagree. */
    sigset_t old;
    block_cleanup_signals(&old);
    const int fd = mkstemp(o->temp); /* O_CREAT | O_EXCL, a name no one else has */
    if (fd >= 0) {
        open_temps[slot] = o->temp;
        o->slot = slot;
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    if (fd < 0) {
        fprintf(stderr, "%s: cannot create a temporary file for %s: %s\n", program, path, strerror(errno));
        return 0;
    }
    /* mkstemp makes it 0600; the output gets what a new file would. */
    const mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    o->f = fdopen(fd, "wb");
    if (!o->f) {
        fprintf(stderr, "%s: cannot write %s: %s\n", program, o->temp, strerror(errno));
        close(fd);
        kerb_demo_output_discard(o);
        return 0;
    }
    return 1;
}

/* Takes the temporary off the handler's list; it is then removed or
 * renamed by the caller. */
static void forget(kerb_demo_output *o) {
    if (o->slot >= 0) open_temps[o->slot] = NULL;
    o->slot = -1;
}

void kerb_demo_output_discard(kerb_demo_output *o) {
    if (o->f) fclose(o->f);
    if (o->slot >= 0) {
        forget(o);
        unlink(o->temp);
    }
    o->f = NULL;
}

int kerb_demo_output_commit(kerb_demo_output *o, const char *program) {
    if (!o->f) return 1;
    int ok = fflush(o->f) == 0 && !ferror(o->f) && fsync(fileno(o->f)) == 0;
    const int err = errno;
    if (fclose(o->f) != 0) ok = 0;
    o->f = NULL;
    if (!ok) {
        fprintf(stderr, "%s: write error on %s: %s\n", program, o->temp, strerror(err));
    } else if (!replaceable(program, o->path)) {
        ok = 0;
    } else {
        /* Blocked so that the handler cannot remove the name once renamed. */
        sigset_t old;
        block_cleanup_signals(&old);
        if (rename(o->temp, o->path) == 0) {
            forget(o);
        } else {
            fprintf(stderr, "%s: cannot rename %s to %s: %s\n", program, o->temp, o->path, strerror(errno));
            ok = 0;
        }
        sigprocmask(SIG_SETMASK, &old, NULL);
    }
    if (!ok) kerb_demo_output_discard(o);
    return ok;
}
