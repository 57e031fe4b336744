/* ridefrf — vehicle model files (doc/interface.md §2): parse, override, validate.
 *
 * A model is a kind plus a value for each key of that kind. Values live in one
 * array indexed by rf_key so that any key can be set or swept generically. */
#ifndef RIDEFRF_MODEL_H
#define RIDEFRF_MODEL_H

#include <stddef.h>
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { RF_QUARTER = 0, RF_HALF, RF_FULL } rf_model_kind;

typedef enum {
    RF_K_MS = 0, RF_K_MU, RF_K_KS, RF_K_CS, RF_K_KT, RF_K_CT,     /* quarter */
    RF_K_IX, RF_K_IY, RF_K_A, RF_K_B, RF_K_TF, RF_K_TR,          /* geometry */
    RF_K_MUF, RF_K_MUR, RF_K_KSF, RF_K_KSR, RF_K_CSF, RF_K_CSR,  /* per axle */
    RF_K_KTF, RF_K_KTR, RF_K_CTF, RF_K_CTR, RF_K_KARBF, RF_K_KARBR,
    RF_K_SEAT_M, RF_K_SEAT_K, RF_K_SEAT_C,                      /* seat */
    RF_K_SEAT_X, RF_K_SEAT_Y,
    RF_KEY_COUNT
} rf_key;

typedef struct {
    rf_model_kind kind;
    double v[RF_KEY_COUNT];         /* SI values; meaningful for keys of kind */
    unsigned char set[RF_KEY_COUNT]; /* 1 where the file (or -s) gave the key */
} rf_model;

/* Name of a key ("ms", ...) and of a kind ("quarter", ...); NULL when out of
 * range. Static strings. */
const char *rf_model_key_name(rf_key k);
const char *rf_model_kind_name(rf_model_kind kind);
/* SI unit of key k as the tables write it ("kg", "N s/m", "kg m^2"); NULL
 * when out of range. Static string. */
const char *rf_model_key_unit(rf_key k);

/* The key called name (case-sensitive) in models of this kind, or -1. */
int rf_model_key_find(rf_model_kind kind, const char *name);

/* Whether key k belongs to models of kind, and whether it is required. */
int rf_model_key_valid(rf_model_kind kind, rf_key k);
int rf_model_key_required(rf_model_kind kind, rf_key k);

/* Parse model text (doc/interface.md §2). source names the text in messages (a path;
 * NULL -> "model"). text holds len bytes, need not be NUL-terminated, and may
 * be NULL only when len is 0. Lines end in LF or CRLF; a UTF-8 BOM is skipped.
 * Lines longer than 4096 bytes, NUL or other control bytes are errors.
 * Numbers: [+-]digits[.digits][(e|E)[+-]digits]; hex, nan, inf and trailing
 * text are refused; -0 is stored as 0. Keys not given are 0 with set[] = 0.
 * On failure returns RF_EPARSE (RF_EINVAL for NULL m or text), leaves *m
 * untouched, and writes one line to err (errlen bytes, may be 0):
 *   "SOURCE:LINE: key 'K': what is wrong"   (per-line errors, incl. ranges)
 *   "SOURCE:LINE: what is wrong"             (no key: long line, binary, no '=')
 *   "SOURCE: key 'K': required for a KIND model but missing"
 *   "SOURCE: no 'model = quarter|half|full' line"
 * An unknown key's message adds "(did you mean 'X'?)" (rf_model_key_nearest)
 * and, when it is a key of another kind, "; 'K' is a key of ... models".
 * Validates the result (rf_model_validate). Never prints. */
rf_status rf_model_parse(const char *text, size_t len, const char *source,
                         rf_model *m, char *err, size_t errlen);

/* Read (at most 1 MiB) and parse a file. RF_EIO with "PATH: cannot open:
 * <strerror>", "PATH: cannot read: ..." (e.g. a directory) or "PATH: file too
 * large ..."; RF_ENOMEM if the read buffer cannot be allocated; otherwise as
 * rf_model_parse with source = path. */
rf_status rf_model_load(const char *path, rf_model *m, char *err, size_t errlen);

/* Override one key from "key=value" text (the CLI's -s); does not validate
 * ranges (call rf_model_validate after the last -s). The key must belong to
 * m->kind; "model" cannot be overridden. Numbers as in rf_model_parse. On
 * success sets v[] and set[]; on failure returns RF_EPARSE (RF_EINVAL for
 * NULL or a bad m->kind), leaves *m untouched, and writes e.g.
 * "-s ksx: unknown key for a quarter model (did you mean 'ks'?)". */
rf_status rf_model_set(rf_model *m, const char *assignment, char *err,
                       size_t errlen);

/* Whether the model has a seat (doc/interface.md, comfort where people sit: seat_m, seat_k, seat_c all
 * given; rf_model_validate refuses some of them without the others). */
int rf_model_has_seat(const rf_model *m);

/* Physical checks: required keys present, masses/inertias/stiffnesses/lengths
 * finite and > 0, damping and anti-roll stiffness finite and >= 0, values
 * within RF_MODEL_MAX_ABS. The seat keys (seat_m > 0, seat_k > 0,
 * seat_c >= 0; seat_x for half and full cars, seat_y for full cars, any
 * finite value, default 0) come all three of seat_m, seat_k, seat_c or none:
 * "SOURCE: key 'seat_k': required with seat_m (a seat needs seat_m, seat_k
 * and seat_c) but missing"; seat_x/seat_y without a seat likewise. source may be NULL ("model"). Returns RF_EPARSE
 * with "SOURCE: key 'K': must be > 0 (got -3)" (or "... required for a KIND
 * model but missing") for the first problem; RF_EINVAL for NULL/bad kind. */
#define RF_MODEL_MAX_ABS 1e15
rf_status rf_model_validate(const rf_model *m, const char *source, char *err,
                            size_t errlen);

/* The known key of this kind nearest to name by edit distance (for messages),
 * or NULL when nothing is close. A key equal but for ASCII case wins; else the
 * smallest optimal-string-alignment distance d (Levenshtein + adjacent swaps)
 * with d <= 2 or d <= strlen(name)/2, and d below the longer length (so no
 * suggestion shares no letter). Ties go to the first key in rf_key order. */
const char *rf_model_key_nearest(rf_model_kind kind, const char *name);

#ifdef __cplusplus
}
#endif

#endif
