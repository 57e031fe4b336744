/* ridefrf — a small streaming JSON writer (RFC 8259) onto a caller's FILE.
 *
 * The writer keeps the nesting and comma state; the caller says what comes
 * next. Output is indented two spaces per level, one member or element a
 * line. Strings are escaped per RFC 8259 §7: '"', '\\' and control bytes
 * below 0x20 (\b \f \n \r \t, others as \u00XX); other bytes, UTF-8
 * included, are copied. Numbers use "%.12g" (12 significant digits, as the
 * CLI's tables); NaN and ±inf, which JSON cannot represent, are written as
 * null. The writer never allocates and writes only to the FILE it is given.
 *
 * Usage:
 *     rf_json j; rf_json_init(&j, stdout);
 *     rf_json_begin_object(&j);
 *     rf_json_key(&j, "rms_acc"); rf_json_number(&j, 0.42);
 *     rf_json_end_object(&j);
 *     if (rf_json_finish(&j) != RF_OK) ...
 */
#ifndef RIDEFRF_JSON_H
#define RIDEFRF_JSON_H

#include <stdio.h>
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_JSON_MAX_DEPTH 16

typedef struct {
    FILE *f;
    int depth;                                /* open containers */
    unsigned char count[RF_JSON_MAX_DEPTH];   /* 0: empty so far, 1: has items */
    unsigned char is_object[RF_JSON_MAX_DEPTH];
    int after_key;                            /* a key was written, value due */
    int bad;                                  /* misuse (nesting, key placement) */
} rf_json;

void rf_json_init(rf_json *j, FILE *f);

/* Containers. Misuse (too deep, closing the wrong kind, a value where a key
 * is due) is recorded and reported by rf_json_finish; nothing is written
 * for the offending call. */
void rf_json_begin_object(rf_json *j);
void rf_json_end_object(rf_json *j);
void rf_json_begin_array(rf_json *j);
void rf_json_end_array(rf_json *j);

/* A member name inside an object; the next call must write its value. */
void rf_json_key(rf_json *j, const char *key);

/* Values. s == NULL writes null. */
void rf_json_string(rf_json *j, const char *s);
void rf_json_number(rf_json *j, double x);
void rf_json_null(rf_json *j);
void rf_json_bool(rf_json *j, int b);

/* Ends the document with a newline. RF_EINVAL if the calls were misused or
 * containers are left open, RF_EIO if the FILE reports an error; RF_OK
 * otherwise. Does not flush or close the FILE. */
rf_status rf_json_finish(rf_json *j);

#ifdef __cplusplus
}
#endif

#endif
