/* Tests for the JSON writer (src/core/json.c): exact output for nesting, escapes
 * (RFC 8259 §7), non-finite numbers as null, and every misuse. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "ridefrf/json.h"
#include "check.h"
#include "scratch.h"

/* Run the writer on a temporary file and return what it wrote. */
static const char *slurp(FILE *f)
{
    static char buf[4096];
    size_t n;
    rewind(f);
    n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static void test_document(void)
{
    FILE *f = scratch_tmpfile();
    rf_json j;
    if (!CHECK(f != NULL)) return;
    rf_json_init(&j, f);
    rf_json_begin_object(&j);
    rf_json_key(&j, "a"); rf_json_number(&j, 2.385);
    rf_json_key(&j, "s"); rf_json_string(&j, "q\"b\\n\n\t\x01/\xc3\xa9");
    rf_json_key(&j, "x"); rf_json_begin_array(&j);
    rf_json_number(&j, NAN); rf_json_number(&j, -INFINITY); rf_json_number(&j, -0.0);
    rf_json_number(&j, 1.0 / 3.0); rf_json_null(&j); rf_json_string(&j, NULL);
    rf_json_begin_object(&j); rf_json_end_object(&j);
    rf_json_begin_array(&j); rf_json_end_array(&j);
    rf_json_end_array(&j);
    rf_json_end_object(&j);
    CHECK(rf_json_finish(&j) == RF_OK);
    CHECK(strcmp(slurp(f),
                 "{\n"
                 "  \"a\": 2.385,\n"
                 "  \"s\": \"q\\\"b\\\\n\\n\\t\\u0001/\xc3\xa9\",\n"
                 "  \"x\": [\n"
                 "    null,\n    null,\n    0,\n    0.333333333333,\n    null,\n    null,\n"
                 "    {},\n    []\n"
                 "  ]\n"
                 "}\n") == 0);
}

static void test_misuse(void)
{
    rf_json j;
    FILE *f;
    /* value in an object without a key */
    f = scratch_tmpfile();
    rf_json_init(&j, f); rf_json_begin_object(&j); rf_json_number(&j, 1); rf_json_end_object(&j);
    CHECK(rf_json_finish(&j) == RF_EINVAL);
    fclose(f);
    /* key in an array; key at top level */
    f = scratch_tmpfile();
    rf_json_init(&j, f); rf_json_begin_array(&j); rf_json_key(&j, "k");
    CHECK(rf_json_finish(&j) == RF_EINVAL);
    fclose(f);
    f = scratch_tmpfile();
    rf_json_init(&j, f); rf_json_key(&j, "k");
    CHECK(rf_json_finish(&j) == RF_EINVAL);
    fclose(f);
    /* mismatched close, unclosed, key without value, two top-level values, empty */
    f = scratch_tmpfile();
    rf_json_init(&j, f); rf_json_begin_object(&j); rf_json_end_array(&j);
    CHECK(rf_json_finish(&j) == RF_EINVAL);
    fclose(f);
    f = scratch_tmpfile();
    rf_json_init(&j, f); rf_json_begin_array(&j);
    CHECK(rf_json_finish(&j) == RF_EINVAL);
    fclose(f);
    f = scratch_tmpfile();
    rf_json_init(&j, f); rf_json_begin_object(&j); rf_json_key(&j, "k"); rf_json_end_object(&j);
    CHECK(rf_json_finish(&j) == RF_EINVAL);
    fclose(f);
    f = scratch_tmpfile();
    rf_json_init(&j, f); rf_json_number(&j, 1); rf_json_number(&j, 2);
    CHECK(rf_json_finish(&j) == RF_EINVAL);
    fclose(f);
    f = scratch_tmpfile();
    rf_json_init(&j, f);
    CHECK(rf_json_finish(&j) == RF_EINVAL);
    fclose(f);
    /* too deep */
    f = scratch_tmpfile();
    {
        int i;
        rf_json_init(&j, f);
        for (i = 0; i < RF_JSON_MAX_DEPTH + 1; i++) rf_json_begin_array(&j);
        CHECK(rf_json_finish(&j) == RF_EINVAL);
    }
    fclose(f);
    /* no FILE */
    rf_json_init(&j, NULL);
    rf_json_number(&j, 1);
    CHECK(rf_json_finish(&j) == RF_EINVAL);
    CHECK(rf_json_finish(NULL) == RF_EINVAL);
    /* a bare top-level value is a document */
    f = scratch_tmpfile();
    rf_json_init(&j, f); rf_json_string(&j, "x");
    CHECK(rf_json_finish(&j) == RF_OK);
    CHECK(strcmp(slurp(f), "\"x\"\n") == 0);
}

int main(void)
{
    test_document();
    test_misuse();
    return check_summary();
}
