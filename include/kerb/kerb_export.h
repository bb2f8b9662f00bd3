/* SPDX-License-Identifier: MIT */
/* Symbol export for kerb's libraries. KERB_API marks the public functions;
 * everything else is hidden when kerb is built as a shared library. */
#ifndef KERB_EXPORT_H
#define KERB_EXPORT_H

#if defined(_WIN32) && defined(KERB_SHARED)
#if defined(KERB_BUILDING)
#define KERB_API __declspec(dllexport)
#else
#define KERB_API __declspec(dllimport)
#endif
#elif defined(__GNUC__) || defined(__clang__)
#define KERB_API __attribute__((visibility("default")))
#else
#define KERB_API
#endif

#endif /* KERB_EXPORT_H */
