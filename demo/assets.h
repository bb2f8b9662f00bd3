/* SPDX-License-Identifier: MIT */
/* Where the demo programs find the bundled cars, input scripts and tracks. */
#ifndef KERB_DEMO_ASSETS_H
#define KERB_DEMO_ASSETS_H

#include <stddef.h>

/* The path to open for a file named on the command line. A path that exists
 * is used as given. Otherwise a relative one is looked up in the data
 * directories, first $KERB_DATA_DIR, then the one installed beside the
 * program (share/kerb next to its bin/), each as DIR/kind/path and
 * DIR/path: `--car corvette_c5.ini` finds DIR/cars/corvette_c5.ini. kind
 * is "cars", "inputs" or "tracks". Returns the path found (in buf, of size
 * bytes), or path itself when none exists, so the reader's error names
 * what the user wrote. argv0 is main's argv[0]. */
const char *kerb_demo_find_asset(const char *argv0, const char *kind, const char *path, char *buf, size_t size);

/* The installed data directory beside the program, in buf; NULL if the
 * program's own location is unknown. */
const char *kerb_demo_data_dir(const char *argv0, char *buf, size_t size);

#endif
