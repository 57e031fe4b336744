/* ridefrf — streaming JSON writer (include/ridefrf/json.h). */
#include <math.h>
#include <string.h>
#include "ridefrf/fmt.h"
#include "ridefrf/json.h"

void rf_json_init(rf_json *j, FILE *f)
{
    memset(j, 0, sizeof *j);
    j->f = f;
}

static void indent(rf_json *j)
{
    int i;
    fputc('\n', j->f);
    for (i = 0; i < j->depth; i++) fputs("  ", j->f);
}

/* Before any value: a comma and a new line inside containers; a value in an
 * object must follow a key. Returns 0 (and marks misuse) if none is allowed. */
static int before_value(rf_json *j)
{
    if (j->bad || !j->f) return 0;
    if (j->depth == 0) {
        if (j->count[0]) { j->bad = 1; return 0; }   /* one top-level value */
        j->count[0] = 1;
        return 1;
    }
    if (j->is_object[j->depth - 1]) {
        if (!j->after_key) { j->bad = 1; return 0; }
        j->after_key = 0;
        return 1;
    }
    if (j->count[j->depth]) fputc(',', j->f);
    j->count[j->depth] = 1;
    indent(j);
    return 1;
}

static void put_string(FILE *f, const char *s)
{
    static const char hex[] = "0123456789abcdef";
    const unsigned char *p = (const unsigned char *)s;
    fputc('"', f);
    for (; *p; p++) {
        switch (*p) {
        case '"':  fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\b': fputs("\\b", f); break;
        case '\f': fputs("\\f", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        default:
            if (*p < 0x20) {
                fputs("\\u00", f);
                fputc(hex[*p >> 4], f);
                fputc(hex[*p & 15], f);
            } else {
                fputc(*p, f);
            }
        }
    }
    fputc('"', f);
}

static void open_container(rf_json *j, int object)
{
    if (j->depth + 1 >= RF_JSON_MAX_DEPTH) { j->bad = 1; return; }
    if (!before_value(j)) return;
    fputc(object ? '{' : '[', j->f);
    j->depth++;
    j->count[j->depth] = 0;
    j->is_object[j->depth - 1] = (unsigned char)object;
}

static void close_container(rf_json *j, int object)
{
    if (j->bad || !j->f) return;
    if (j->depth == 0 || j->is_object[j->depth - 1] != object || j->after_key) {
        j->bad = 1;
        return;
    }
    int had = j->count[j->depth];
    j->depth--;
    if (had) indent(j);
    fputc(object ? '}' : ']', j->f);
}

void rf_json_begin_object(rf_json *j) { open_container(j, 1); }
void rf_json_end_object(rf_json *j) { close_container(j, 1); }
void rf_json_begin_array(rf_json *j) { open_container(j, 0); }
void rf_json_end_array(rf_json *j) { close_container(j, 0); }

void rf_json_key(rf_json *j, const char *key)
{
    if (j->bad || !j->f) return;
    if (!key || j->depth == 0 || !j->is_object[j->depth - 1] || j->after_key) {
        j->bad = 1;
        return;
    }
    if (j->count[j->depth]) fputc(',', j->f);
    j->count[j->depth] = 1;
    indent(j);
    put_string(j->f, key);
    fputs(": ", j->f);
    j->after_key = 1;
}

void rf_json_string(rf_json *j, const char *s)
{
    if (!before_value(j)) return;
    if (s) put_string(j->f, s);
    else fputs("null", j->f);
}

void rf_json_number(rf_json *j, double x)
{
    if (!before_value(j)) return;
    if (!isfinite(x)) fputs("null", j->f);
    else {
        char buf[RF_FMT_G_MAX];   /* what "%.12g" writes (fmt.h), no "-0" */
        size_t n = rf_fmt_g(buf, x == 0 ? 0.0 : x, 12);
        fwrite(buf, 1, n, j->f);
    }
}

void rf_json_null(rf_json *j)
{
    if (!before_value(j)) return;
    fputs("null", j->f);
}

void rf_json_bool(rf_json *j, int b)
{
    if (!before_value(j)) return;
    fputs(b ? "true" : "false", j->f);
}

rf_status rf_json_finish(rf_json *j)
{
    if (!j || !j->f) return RF_EINVAL;
    if (j->bad || j->depth != 0 || j->after_key || !j->count[0]) return RF_EINVAL;
    fputc('\n', j->f);
    return ferror(j->f) ? RF_EIO : RF_OK;
}
