/* Scratch files of the tests, all under $TMPDIR (/tmp when unset) and made
 * by mkstemp, so that a test never writes into the working directory. */
#ifndef RIDEFRF_TEST_SCRATCH_H
#define RIDEFRF_TEST_SCRATCH_H

#include <stdio.h>
#include <stdlib.h>

/* Create $TMPDIR/ridefrf-STEM-XXXXXX, open it for writing and reading
 * ("w+b"), its name in path (n bytes). NULL when it cannot be made. */
static inline FILE *scratch_open(const char *stem, char *path, size_t n)
{
    const char *dir = getenv("TMPDIR");
    int fd, len;
    FILE *f;
    len = snprintf(path, n, "%s/ridefrf-%s-XXXXXX", dir && *dir ? dir : "/tmp", stem);
    if (len < 0 || (size_t)len >= n) return NULL;
    if ((fd = mkstemp(path)) < 0) return NULL;
    if (!(f = fdopen(fd, "w+b"))) remove(path);
    return f;
}

/* An unnamed scratch file, gone when closed (tmpfile() under $TMPDIR). */
static inline FILE *scratch_tmpfile(void)
{
    char path[512];
    FILE *f = scratch_open("tmp", path, sizeof path);
    if (f) remove(path);
    return f;
}

/* A failure dump left for reading: the file, and a line on stderr naming it. */
static inline FILE *scratch_dump(const char *stem)
{
    char path[512];
    FILE *f = scratch_open(stem, path, sizeof path);
    if (f) fprintf(stderr, "  dump: %s\n", path);
    return f;
}

#endif
