/* SPDX-License-Identifier: MIT */
#define _POSIX_C_SOURCE 200809L
#include "assets.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* From the install's bin directory to its data directory, set by CMake
 * (the build tree mirrors it beside the programs). */
#ifndef KERB_DEMO_DATA_FROM_BIN
#define KERB_DEMO_DATA_FROM_BIN "../share/kerb"
#endif

static int exists(const char *path) {
    struct stat st;
    return stat(path, &st) == 0;
}

const char *kerb_demo_data_dir(const char *argv0, char *buf, size_t size) {
    char exe[4096];
    /* The program's own file: Linux names it in /proc; elsewhere argv[0]
     * does when it holds a directory. */
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
    } else if (argv0 && strchr(argv0, '/') && strlen(argv0) < sizeof exe) {
        strcpy(exe, argv0);
    } else {
        return NULL;
    }
    char *slash = strrchr(exe, '/');
    if (!slash) return NULL;
    *slash = '\0';
    const int w = snprintf(buf, size, "%s/%s", exe[0] ? exe : "/", KERB_DEMO_DATA_FROM_BIN);
    return w > 0 && (size_t)w < size ? buf : NULL;
}

static int try_in(const char *dir, const char *kind, const char *path, char *buf, size_t size) {
    if (!dir || !dir[0]) return 0;
    int w = snprintf(buf, size, "%s/%s/%s", dir, kind, path);
    if (w > 0 && (size_t)w < size && exists(buf)) return 1;
    w = snprintf(buf, size, "%s/%s", dir, path);
    return w > 0 && (size_t)w < size && exists(buf);
}

const char *kerb_demo_find_asset(const char *argv0, const char *kind, const char *path, char *buf, size_t size) {
    if (!path || exists(path) || path[0] == '/') return path;
    if (try_in(getenv("KERB_DATA_DIR"), kind, path, buf, size)) return buf;
    char dir[4200];
    if (try_in(kerb_demo_data_dir(argv0, dir, sizeof dir), kind, path, buf, size)) return buf;
    return path;
}
