/* ridefrf — private helpers (src/internal.h). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"

/* Longest number text parsed; longer is refused as "not a number". */
#define NUMBER_MAX_TEXT 512

void rf_errorf(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (!err || errlen == 0) return;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

const char *rf_quote(const char *s, size_t n, char *out)
{
    size_t i, k = n > RF_QUOTE_MAX ? RF_QUOTE_MAX : n;
    for (i = 0; i < k; i++) {
        unsigned char c = (unsigned char)s[i];
        out[i] = (c >= 0x20 && c < 0x7f) ? (char)c : '?';
    }
    if (k < n) { memcpy(out + k, "...", 3); k += 3; }
    out[k] = '\0';
    return out;
}

static int is_digit(char c) { return c >= '0' && c <= '9'; }

static int starts_nocase(const char *s, size_t n, const char *word)
{
    size_t w = strlen(word), i;
    if (n < w) return 0;
    for (i = 0; i < w; i++)
        if (tolower((unsigned char)s[i]) != word[i]) return 0;
    return 1;
}

int rf_parse_decimal(const char *s, size_t n, double max_abs, double *out,
                     char *why, size_t whylen)
{
    char buf[NUMBER_MAX_TEXT + 1], q[RF_QUOTE_MAX + 4];
    size_t i = 0, digits = 0;
    double v;
    if (n == 0) { snprintf(why, whylen, "empty value"); return 0; }
    if (s[i] == '+' || s[i] == '-') i++;
    if (starts_nocase(s + i, n - i, "nan") || starts_nocase(s + i, n - i, "inf")) {
        snprintf(why, whylen, "value '%s' is not finite", rf_quote(s, n, q));
        return 0;
    }
    if (n - i >= 2 && s[i] == '0' && (s[i + 1] == 'x' || s[i + 1] == 'X')) {
        snprintf(why, whylen, "value '%s': hexadecimal numbers are not accepted",
                 rf_quote(s, n, q));
        return 0;
    }
    while (i < n && is_digit(s[i])) { i++; digits++; }
    if (i < n && s[i] == '.') {
        i++;
        while (i < n && is_digit(s[i])) { i++; digits++; }
    }
    if (digits == 0 || n > NUMBER_MAX_TEXT) {
        snprintf(why, whylen, "value '%s' is not a number", rf_quote(s, n, q));
        return 0;
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1, ed = 0;
        if (j < n && (s[j] == '+' || s[j] == '-')) j++;
        while (j < n && is_digit(s[j])) { j++; ed++; }
        if (ed > 0) i = j;  /* else "3e" : the 'e' is trailing text */
    }
    if (i < n) {
        snprintf(why, whylen, "trailing text after the number in '%s'",
                 rf_quote(s, n, q));
        return 0;
    }
    memcpy(buf, s, n);
    buf[n] = '\0';
    v = strtod(buf, NULL);
    if (!isfinite(v) || fabs(v) > max_abs) {
        snprintf(why, whylen, "magnitude must be <= %g (got '%s')", max_abs,
                 rf_quote(s, n, q));
        return 0;
    }
    if (v == 0) v = 0;  /* -0 is 0 */
    *out = v;
    return 1;
}

rf_status rf_read_file(const char *path, size_t max, char **out, size_t *len,
                       char *err, size_t errlen)
{
    FILE *f;
    char *buf;
    size_t got = 0;
    errno = 0;
    f = fopen(path, "rb");
    if (!f) {
        rf_errorf(err, errlen, "%s: cannot open: %s", path, strerror(errno ? errno : ENOENT));
        return RF_EIO;
    }
    buf = malloc(max + 1);
    if (!buf) {
        fclose(f);
        rf_errorf(err, errlen, "%s: out of memory", path);
        return RF_ENOMEM;
    }
    for (;;) {
        size_t r = fread(buf + got, 1, max + 1 - got, f);
        got += r;
        if (r == 0 || got > max) break;
    }
    if (ferror(f)) {
        int e = errno;
        fclose(f);
        free(buf);
        rf_errorf(err, errlen, "%s: cannot read: %s", path, e ? strerror(e) : "read error");
        return RF_EIO;
    }
    fclose(f);
    if (got > max) {
        free(buf);
        rf_errorf(err, errlen, "%s: file too large (more than %zu bytes)", path, max);
        return RF_EIO;
    }
    buf[got] = '\0';
    *out = buf;
    *len = got;
    return RF_OK;
}

int rf_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int rf_is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

size_t rf_words(const char *p, const char *end, const char **w, size_t *wl, size_t max)
{
    size_t n = 0;
    while (p < end) {
        while (p < end && rf_is_blank(*p)) p++;
        if (p >= end) break;
        const char *s = p;
        while (p < end && !rf_is_blank(*p)) p++;
        if (n == max) return max + 1;
        w[n] = s;
        wl[n] = (size_t)(p - s);
        n++;
    }
    return n;
}
