/* ridefrf — the version of the interface (semantic versioning: MINOR grows
 * with additions, MAJOR would change with an incompatible change, and is the
 * shared library's soname, libridefrf.so.MAJOR). */
#ifndef RIDEFRF_VERSION_H
#define RIDEFRF_VERSION_H

#define RIDEFRF_VERSION_MAJOR 0
#define RIDEFRF_VERSION_MINOR 2
#define RIDEFRF_VERSION_PATCH 0
#define RIDEFRF_VERSION_STRING "0.2.0"   /* MAJOR.MINOR.PATCH */

#ifdef __cplusplus
extern "C" {
#endif

/* RIDEFRF_VERSION_STRING of the library that is linked in: with the shared
 * library it may differ from the header a program was compiled with. */
const char *rf_version(void);

#ifdef __cplusplus
}
#endif

#endif
