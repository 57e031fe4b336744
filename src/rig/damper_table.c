/* ridefrf — damper force tables for the rig: reader (format in rig.h; the
 * simulator that uses them is rig.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/rig.h"
#include "internal.h"

/* Largest table file read. */
#define TABLE_MAX_BYTES (1u << 20)

rf_status rf_rig_table_parse(const char *text, size_t len, const char *source,
                             rf_damper_table *t, char *err, size_t errlen)
{
    rf_damper_table tab;
    size_t pos = 0, line = 0;
    const char *src = source ? source : "table";
    if (!t || (!text && len)) return RF_EINVAL;
    tab.n = 0;
    while (pos < len) {
        size_t end = pos, i, k = 0;
        double val[2];
        line++;
        while (end < len && text[end] != '\n') end++;
        i = pos;
        for (;;) {
            size_t a;
            char why[128];
            while (i < end && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' ||
                               text[i] == ','))
                i++;
            if (i >= end || text[i] == '#') break;
            a = i;
            while (i < end && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' &&
                   text[i] != ',' && text[i] != '#')
                i++;
            if (k >= 2) {
                rf_errorf(err, errlen, "%s:%zu: more than two columns (want v_mps F_n)", src, line);
                return RF_EPARSE;
            }
            if (!rf_parse_decimal(text + a, i - a, 1e12, &val[k], why, sizeof why)) {
                rf_errorf(err, errlen, "%s:%zu: %s column: %s", src, line,
                          k == 0 ? "velocity" : "force", why);
                return RF_EPARSE;
            }
            k++;
        }
        if (k == 1) {
            rf_errorf(err, errlen, "%s:%zu: one number; want two columns v_mps F_n", src, line);
            return RF_EPARSE;
        }
        if (k == 2) {
            if (tab.n >= RF_RIG_TABLE_MAX) {
                rf_errorf(err, errlen, "%s:%zu: more than %d rows", src, line, RF_RIG_TABLE_MAX);
                return RF_EPARSE;
            }
            if (tab.n > 0 && !(val[0] > tab.v[tab.n - 1])) {
                rf_errorf(err, errlen, "%s:%zu: velocity %g not above the previous row's %g "
                          "(rows must be in strictly increasing v)", src, line, val[0],
                          tab.v[tab.n - 1]);
                return RF_EPARSE;
            }
            if (tab.n > 0 && val[1] < tab.f[tab.n - 1]) {
                rf_errorf(err, errlen, "%s:%zu: force %g below the previous row's %g "
                          "(a damper force must not fall as v rises)", src, line, val[1],
                          tab.f[tab.n - 1]);
                return RF_EPARSE;
            }
            tab.v[tab.n] = val[0];
            tab.f[tab.n] = val[1];
            tab.n++;
        }
        pos = end + 1;
    }
    if (tab.n < 2) {
        rf_errorf(err, errlen, "%s: needs at least 2 rows of v_mps F_n (got %zu)", src, tab.n);
        return RF_EPARSE;
    }
    *t = tab;
    return RF_OK;
}

rf_status rf_rig_table_load(const char *path, rf_damper_table *t, char *err, size_t errlen)
{
    char *buf;
    size_t len;
    rf_status st;
    if (!path || !t) return RF_EINVAL;
    if ((st = rf_read_file(path, TABLE_MAX_BYTES, &buf, &len, err, errlen)) != RF_OK) return st;
    if (memchr(buf, '\0', len)) {
        free(buf);
        rf_errorf(err, errlen, "%s: binary file (NUL byte)", path);
        return RF_EPARSE;
    }
    st = rf_rig_table_parse(buf, len, path, t, err, errlen);
    free(buf);
    return st;
}
