/* Tests for src/vehicle/model.c: model files (doc/interface.md §2), -s overrides, validation,
 * nearest-key suggestions, and every error path on purpose. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "scratch.h"
#include "ridefrf/model.h"

static char err[512];
static rf_model mod;

static const char quarter_txt[] =
    "# quarter car\n"
    "model = quarter\n"
    "ms = 2.385e2   # body\n"
    "mu = 37.25\n"
    "ks = 16812.5\n"
    "cs = 1385.7\n"
    "kt = 190354\n";

static const char half_txt[] =
    "model=half\n"
    "ms=1183.5\niy=1732.25\na=1.165\nb=1.535\nmuf=41.5\nmur=38.75\n"
    "ksf=21750\nksr=19325\ncsf=1615.5\ncsr=1490.25\nktf=201500\nktr=198700\n"
    "ctr = 12.5\n";

static const char full_txt[] =
    "ms = 1435.25\nix = 512.75\niy = 2213.5\na = 1.215\nb = 1.485\n"
    "tf = 1.565\ntr = 1.545\nmuf = 43.25\nmur = 39.5\nksf = 23125\n"
    "ksr = 20875\ncsf = 1712.5\ncsr = 1587.25\nktf = 205500\nktr = 201250\n"
    "karbf = 18250.5\n"
    "model = full   # after the keys on purpose\n";

/* Parse a NUL-terminated text as "car.txt". */
static rf_status parse(const char *text)
{
    err[0] = '\0';
    return rf_model_parse(text, strlen(text), "car.txt", &mod, err, sizeof err);
}

static int has(const char *needle)
{
    if (strstr(err, needle)) return 1;
    fprintf(stderr, "  message \"%s\" lacks \"%s\"\n", err, needle);
    return 0;
}

/* The quarter text with line `line` replaced by repl (NULL: deleted). */
static rf_status parse_quarter_with(int line, const char *repl)
{
    char buf[8192];
    const char *p = quarter_txt;
    size_t out = 0;
    int ln = 1;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t n = (size_t)(nl - p) + 1;
        if (ln == line) {
            if (repl) {
                size_t r = strlen(repl);
                memcpy(buf + out, repl, r);
                out += r;
                buf[out++] = '\n';
            }
        } else {
            memcpy(buf + out, p, n);
            out += n;
        }
        p += n;
        ln++;
    }
    buf[out] = '\0';
    return parse(buf);
}

static void test_valid(void)
{
    int k;
    CHECK(parse(quarter_txt) == RF_OK);
    CHECK(err[0] == '\0');
    CHECK(mod.kind == RF_QUARTER);
    CHECK_CLOSE(mod.v[RF_K_MS], 238.5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_MU], 37.25, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KS], 16812.5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CS], 1385.7, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KT], 190354, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CT], 0, 0, 0);
    CHECK(mod.set[RF_K_MS] && mod.set[RF_K_KT] && !mod.set[RF_K_CT]);
    for (k = RF_K_IX; k < RF_KEY_COUNT; k++) CHECK(!mod.set[k] && mod.v[k] == 0);

    CHECK(parse(half_txt) == RF_OK);
    CHECK(mod.kind == RF_HALF);
    CHECK_CLOSE(mod.v[RF_K_MS], 1183.5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_IY], 1732.25, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_A], 1.165, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_B], 1.535, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_MUF], 41.5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_MUR], 38.75, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KSF], 21750, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KSR], 19325, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CSF], 1615.5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CSR], 1490.25, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KTF], 201500, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KTR], 198700, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CTF], 0, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CTR], 12.5, 0, 0);
    CHECK(!mod.set[RF_K_CTF] && mod.set[RF_K_CTR]);
    CHECK(!mod.set[RF_K_IX] && !mod.set[RF_K_MU] && !mod.set[RF_K_KARBF]);

    CHECK(parse(full_txt) == RF_OK);
    CHECK(mod.kind == RF_FULL);
    CHECK_CLOSE(mod.v[RF_K_MS], 1435.25, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_IX], 512.75, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_IY], 2213.5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_A], 1.215, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_B], 1.485, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_TF], 1.565, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_TR], 1.545, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_MUF], 43.25, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_MUR], 39.5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KSF], 23125, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KSR], 20875, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CSF], 1712.5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CSR], 1587.25, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KTF], 205500, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KTR], 201250, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KARBF], 18250.5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KARBR], 0, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CTF], 0, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_CTR], 0, 0, 0);
    CHECK(mod.set[RF_K_KARBF] && !mod.set[RF_K_KARBR] && !mod.set[RF_K_CTF]);
}

static void test_syntax_variants(void)
{
    /* CRLF, tabs, comments after values, blank lines, " 2.385 ", 1e5, -0. */
    CHECK(parse("\xEF\xBB\xBFmodel = quarter\r\n\r\n\tms\t=\t 2.385 \t\r\n"
                "mu = 1e5 # comment after a value\r\n  \r\n#x=1\r\n"
                "ks=+3.5E+4\r\ncs = -0\r\nkt = .5e6\r\nct = 0.\r\n") == RF_OK);
    CHECK_CLOSE(mod.v[RF_K_MS], 2.385, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_MU], 1e5, 0, 0);
    CHECK_CLOSE(mod.v[RF_K_KS], 3.5e4, 0, 0);
    CHECK(mod.v[RF_K_CS] == 0 && !signbit(mod.v[RF_K_CS]));
    CHECK_CLOSE(mod.v[RF_K_KT], 5e5, 0, 0);
    CHECK(mod.set[RF_K_CT] && mod.v[RF_K_CT] == 0);
    /* No newline at the end; comment directly after the value. */
    CHECK(parse("model=quarter\nms=1#c\nmu=2\nks=3\ncs=4\nkt=5") == RF_OK);
    CHECK_CLOSE(mod.v[RF_K_KT], 5, 0, 0);
    /* A zero-length text with a NULL pointer is an empty file. */
    CHECK(rf_model_parse(NULL, 0, "e.txt", &mod, err, sizeof err) == RF_EPARSE);
    CHECK(has("e.txt: no 'model = quarter|half|full' line"));
}

static void test_errors(void)
{
    char big[6000];
    rf_model keep;

    /* The model line. */
    CHECK(parse("") == RF_EPARSE);
    CHECK(has("car.txt: no 'model = quarter|half|full' line"));
    CHECK(parse("# only a comment\n\nms = 3\n") == RF_EPARSE);
    CHECK(has("car.txt: no 'model = quarter|half|full' line"));
    CHECK(parse_quarter_with(2, "model = quater") == RF_EPARSE);
    CHECK(has("car.txt:2: key 'model': unknown model 'quater'"));
    CHECK(has("did you mean 'quarter'?"));
    CHECK(parse_quarter_with(2, "model = bicycle") == RF_EPARSE);
    CHECK(has("car.txt:2:") && has("'bicycle'") && has("quarter, half or full"));
    CHECK(parse_quarter_with(1, "model = half") == RF_EPARSE);
    CHECK(has("car.txt:2: key 'model': duplicate (first given on line 1)"));

    /* Keys. */
    CHECK(parse_quarter_with(7, "ksx = 12000") == RF_EPARSE);
    CHECK(has("car.txt:7: key 'ksx': unknown key for a quarter model "
              "(did you mean 'ks'?)"));
    CHECK(parse_quarter_with(7, "zzzzzz = 1") == RF_EPARSE);
    CHECK(has("car.txt:7: key 'zzzzzz': unknown key for a quarter model"));
    CHECK(!strstr(err, "did you mean"));
    CHECK(parse_quarter_with(7, "ksf = 1") == RF_EPARSE);
    CHECK(has("car.txt:7: key 'ksf': unknown key for a quarter model"));
    CHECK(has("'ksf' is a key of half and full models"));
    CHECK(parse_quarter_with(7, "KS = 1") == RF_EPARSE);  /* case-sensitive */
    CHECK(has("key 'KS'") && has("did you mean 'ks'?"));
    CHECK(parse_quarter_with(7, "ms = 3") == RF_EPARSE);
    CHECK(has("car.txt:7: key 'ms': duplicate (first given on line 3)"));
    CHECK(parse_quarter_with(6, NULL) == RF_EPARSE);
    CHECK(has("car.txt: key 'cs': required for a quarter model but missing"));
    CHECK(parse("model = full\nms = 1\n") == RF_EPARSE);
    CHECK(has("car.txt: key 'ix': required for a full model but missing"));
    CHECK(parse("model = half\nix = 1\n") == RF_EPARSE);
    CHECK(has("car.txt:2: key 'ix'") && has("a key of full models"));

    /* Syntax. */
    CHECK(parse_quarter_with(4, "mu 37.25") == RF_EPARSE);
    CHECK(has("car.txt:4: expected 'key = value' (got 'mu 37.25')"));
    CHECK(parse_quarter_with(4, " = 37.25") == RF_EPARSE);
    CHECK(has("car.txt:4: empty key"));
    CHECK(parse_quarter_with(4, "mu =   # nothing") == RF_EPARSE);
    CHECK(has("car.txt:4: key 'mu': empty value"));

    /* Numbers. */
    CHECK(parse_quarter_with(5, "ks = 12000 N/m") == RF_EPARSE);
    CHECK(has("car.txt:5: key 'ks': trailing text after the number"));
    CHECK(parse_quarter_with(5, "ks = 12e") == RF_EPARSE);
    CHECK(has("car.txt:5: key 'ks': trailing text after the number"));
    CHECK(parse_quarter_with(5, "ks = abc") == RF_EPARSE);
    CHECK(has("car.txt:5: key 'ks': value 'abc' is not a number"));
    CHECK(parse_quarter_with(5, "ks = .") == RF_EPARSE);
    CHECK(has("car.txt:5: key 'ks':") && has("not a number"));
    CHECK(parse_quarter_with(5, "ks = 0x10") == RF_EPARSE);
    CHECK(has("car.txt:5: key 'ks':") && has("hexadecimal"));
    CHECK(parse_quarter_with(5, "ks = nan") == RF_EPARSE);
    CHECK(has("car.txt:5: key 'ks':") && has("not finite"));
    CHECK(parse_quarter_with(5, "ks = -INF") == RF_EPARSE);
    CHECK(has("car.txt:5: key 'ks':") && has("not finite"));
    CHECK(parse_quarter_with(5, "ks = infinity") == RF_EPARSE);
    CHECK(has("not finite"));
    CHECK(parse_quarter_with(5, "ks = 1e300") == RF_EPARSE);
    CHECK(has("car.txt:5: key 'ks': magnitude must be <= 1e+15 (got '1e300')"));
    CHECK(parse_quarter_with(5, "ks = 1e999") == RF_EPARSE);
    CHECK(has("car.txt:5: key 'ks':") && has("magnitude"));

    /* Ranges, named by line. */
    CHECK(parse_quarter_with(3, "ms = -3") == RF_EPARSE);
    CHECK(has("car.txt:3: key 'ms': must be > 0 (got -3)"));
    CHECK(parse_quarter_with(7, "kt = 0") == RF_EPARSE);
    CHECK(has("car.txt:7: key 'kt': must be > 0 (got 0)"));
    CHECK(parse_quarter_with(6, "cs = -1.5") == RF_EPARSE);
    CHECK(has("car.txt:6: key 'cs': must be >= 0 (got -1.5)"));
    CHECK(parse("model=full\nkarbr = -2\n") == RF_EPARSE);
    CHECK(has("car.txt:2: key 'karbr': must be >= 0 (got -2)"));
    CHECK(parse("model=half\na = 0\n") == RF_EPARSE);
    CHECK(has("car.txt:2: key 'a': must be > 0 (got 0)"));

    /* Long lines and binary data. */
    memset(big, 'x', 5000);
    big[0] = '#';
    big[5000] = '\0';
    CHECK(parse_quarter_with(4, big) == RF_EPARSE);
    CHECK(has("car.txt:4: line longer than 4096 bytes"));
    {
        static const char nul_txt[] = "model = quarter\nms = 3\0 00\n";
        CHECK(rf_model_parse(nul_txt, sizeof nul_txt - 1, "car.txt", &mod, err,
                             sizeof err) == RF_EPARSE);
        CHECK(has("car.txt:2: NUL byte"));
    }
    CHECK(parse_quarter_with(4, "mu = 3\x01\x02") == RF_EPARSE);
    CHECK(has("car.txt:4: control byte 0x01"));
    CHECK(parse("model = quarter\rms = 1\r") == RF_EPARSE);
    CHECK(has("car.txt:1: carriage return"));
    {
        /* Pseudo-random bytes: an error, never a crash. */
        unsigned char junk[3000];
        unsigned s = 12345u;
        size_t i;
        for (i = 0; i < sizeof junk; i++) {
            s = s * 1103515245u + 12345u;
            junk[i] = (unsigned char)(s >> 16);
        }
        CHECK(rf_model_parse((const char *)junk, sizeof junk, "junk.bin", &mod,
                             err, sizeof err) == RF_EPARSE);
        CHECK(has("junk.bin:"));
    }

    /* Failure leaves the model untouched; errlen 0 and NULL err are allowed. */
    CHECK(parse(quarter_txt) == RF_OK);
    keep = mod;
    CHECK(rf_model_parse("model=half\n", 11, "x", &mod, NULL, 0) == RF_EPARSE);
    CHECK(memcmp(&keep, &mod, sizeof mod) == 0);
    CHECK(rf_model_parse("x", 1, "x", NULL, err, sizeof err) == RF_EINVAL);
    CHECK(rf_model_parse(NULL, 3, "x", &mod, err, sizeof err) == RF_EINVAL);
    /* A tiny buffer is truncated, still terminated. */
    {
        char small[8];
        CHECK(rf_model_parse("", 0, "car.txt", &mod, small, sizeof small)
              == RF_EPARSE);
        CHECK(strcmp(small, "car.txt") == 0);
    }
    /* NULL source names the text "model". */
    CHECK(rf_model_parse("", 0, NULL, &mod, err, sizeof err) == RF_EPARSE);
    CHECK(has("model: no 'model"));
}

static void test_set_validate(void)
{
    CHECK(parse(quarter_txt) == RF_OK);
    CHECK(rf_model_set(&mod, "ks=20125.5", err, sizeof err) == RF_OK);
    CHECK_CLOSE(mod.v[RF_K_KS], 20125.5, 0, 0);
    CHECK(rf_model_set(&mod, " ct = 45.5 ", err, sizeof err) == RF_OK);
    CHECK(mod.set[RF_K_CT] && mod.v[RF_K_CT] == 45.5);
    CHECK(rf_model_validate(&mod, "car.txt", err, sizeof err) == RF_OK);

    CHECK(rf_model_set(&mod, "ksx=1", err, sizeof err) == RF_EPARSE);
    CHECK(has("-s ksx: unknown key for a quarter model (did you mean 'ks'?)"));
    CHECK(rf_model_set(&mod, "ix=1", err, sizeof err) == RF_EPARSE);
    CHECK(has("-s ix: unknown key for a quarter model") && has("full"));
    CHECK(rf_model_set(&mod, "ks", err, sizeof err) == RF_EPARSE);
    CHECK(has("-s 'ks': expected key=value"));
    CHECK(rf_model_set(&mod, "=3", err, sizeof err) == RF_EPARSE);
    CHECK(has("empty key"));
    CHECK(rf_model_set(&mod, "ks=", err, sizeof err) == RF_EPARSE);
    CHECK(has("-s ks: empty value"));
    CHECK(rf_model_set(&mod, "ks=1 N", err, sizeof err) == RF_EPARSE);
    CHECK(has("-s ks: trailing text after the number"));
    CHECK(rf_model_set(&mod, "ks=0x10", err, sizeof err) == RF_EPARSE);
    CHECK(has("hexadecimal"));
    CHECK(rf_model_set(&mod, "ks=nan", err, sizeof err) == RF_EPARSE);
    CHECK(has("not finite"));
    CHECK(rf_model_set(&mod, "model=half", err, sizeof err) == RF_EPARSE);
    CHECK(has("cannot be overridden"));
    CHECK_CLOSE(mod.v[RF_K_KS], 20125.5, 0, 0);  /* unchanged by failures */
    CHECK(rf_model_set(NULL, "ks=1", err, sizeof err) == RF_EINVAL);
    CHECK(rf_model_set(&mod, NULL, err, sizeof err) == RF_EINVAL);

    /* set does not validate; validate catches it afterwards. */
    CHECK(rf_model_set(&mod, "ms=-3", err, sizeof err) == RF_OK);
    CHECK(rf_model_validate(&mod, "car.txt", err, sizeof err) == RF_EPARSE);
    CHECK(has("car.txt: key 'ms': must be > 0 (got -3)"));
    CHECK(rf_model_set(&mod, "ms=238.5", err, sizeof err) == RF_OK);
    CHECK(rf_model_set(&mod, "cs=-2", err, sizeof err) == RF_OK);
    CHECK(rf_model_validate(&mod, NULL, err, sizeof err) == RF_EPARSE);
    CHECK(has("model: key 'cs': must be >= 0 (got -2)"));
    CHECK(rf_model_set(&mod, "cs=0", err, sizeof err) == RF_OK);
    mod.v[RF_K_KT] = NAN;
    CHECK(rf_model_validate(&mod, "car.txt", err, sizeof err) == RF_EPARSE);
    CHECK(has("key 'kt': must be finite"));
    mod.v[RF_K_KT] = 2e15;
    CHECK(rf_model_validate(&mod, "car.txt", err, sizeof err) == RF_EPARSE);
    CHECK(has("key 'kt': magnitude must be <= 1e+15"));
    mod.v[RF_K_KT] = 190354;
    mod.set[RF_K_MU] = 0;
    CHECK(rf_model_validate(&mod, "car.txt", err, sizeof err) == RF_EPARSE);
    CHECK(has("car.txt: key 'mu': required for a quarter model but missing"));
    mod.set[RF_K_MU] = 1;
    CHECK(rf_model_validate(&mod, "car.txt", err, sizeof err) == RF_OK);
    CHECK(rf_model_validate(NULL, "car.txt", err, sizeof err) == RF_EINVAL);
}

static void test_names(void)
{
    int k;
    CHECK(strcmp(rf_model_key_name(RF_K_KARBF), "karbf") == 0);
    CHECK(strcmp(rf_model_key_name(RF_K_A), "a") == 0);
    CHECK(rf_model_key_name(RF_KEY_COUNT) == NULL);
    CHECK(strcmp(rf_model_kind_name(RF_HALF), "half") == 0);
    CHECK(rf_model_kind_name((rf_model_kind)7) == NULL);
    for (k = 0; k < RF_KEY_COUNT; k++) {
        rf_model_kind kd = rf_model_key_valid(RF_FULL, (rf_key)k) ? RF_FULL
                                                                  : RF_QUARTER;
        CHECK(rf_model_key_find(kd, rf_model_key_name((rf_key)k)) == k);
    }
    /* units as doc/interface.md §2 gives them */
    CHECK(strcmp(rf_model_key_unit(RF_K_CS), "N s/m") == 0);
    CHECK(strcmp(rf_model_key_unit(RF_K_SEAT_C), "N s/m") == 0);
    CHECK(strcmp(rf_model_key_unit(RF_K_IY), "kg m^2") == 0);
    CHECK(strcmp(rf_model_key_unit(RF_K_KARBF), "N/m") == 0);
    CHECK(strcmp(rf_model_key_unit(RF_K_SEAT_X), "m") == 0);
    CHECK(strcmp(rf_model_key_unit(RF_K_MUR), "kg") == 0);
    CHECK(rf_model_key_unit(RF_KEY_COUNT) == NULL);
    for (k = 0; k < RF_KEY_COUNT; k++) {   /* every key has one: a mass, stiffness, ... */
        const char *u = rf_model_key_unit((rf_key)k), *n = rf_model_key_name((rf_key)k);
        CHECK(u != NULL && u[0] != '\0');
        if (!u) continue;
        if (n[0] == 'm' || strcmp(n, "seat_m") == 0) CHECK(strcmp(u, "kg") == 0);
        if (n[0] == 'c' || strcmp(n, "seat_c") == 0) CHECK(strcmp(u, "N s/m") == 0);
    }
    CHECK(rf_model_key_find(RF_QUARTER, "ksf") == -1);
    CHECK(rf_model_key_find(RF_HALF, "ksf") == RF_K_KSF);
    CHECK(rf_model_key_find(RF_HALF, NULL) == -1);
    CHECK(rf_model_key_valid(RF_FULL, RF_K_KARBR) && !rf_model_key_valid(RF_HALF, RF_K_KARBR));
    CHECK(rf_model_key_required(RF_QUARTER, RF_K_CS));
    CHECK(!rf_model_key_required(RF_QUARTER, RF_K_CT));
    CHECK(!rf_model_key_required(RF_FULL, RF_K_KARBF));
    CHECK(rf_model_key_required(RF_FULL, RF_K_TR));
    CHECK(!rf_model_key_required(RF_HALF, RF_K_TR));
    {   /* counts per kind from the tables of doc/interface.md §2: valid / required */
        int nv[3] = {0, 0, 0}, nr[3] = {0, 0, 0}, kd;
        for (kd = 0; kd < 3; kd++)
            for (k = 0; k < RF_KEY_COUNT; k++) {
                nv[kd] += rf_model_key_valid((rf_model_kind)kd, (rf_key)k);
                nr[kd] += rf_model_key_required((rf_model_kind)kd, (rf_key)k);
            }
        /* §1 plus the optional seat keys of §4.5: seat_m, seat_k, seat_c
         * everywhere, seat_x on half and full cars, seat_y on full cars */
        CHECK(nv[0] == 6 + 3 && nr[0] == 5);
        CHECK(nv[1] == 14 + 4 && nr[1] == 12);
        CHECK(nv[2] == 19 + 5 && nr[2] == 15);
    }
    CHECK(strcmp(rf_model_key_nearest(RF_QUARTER, "ksx"), "ks") == 0);
    CHECK(strcmp(rf_model_key_nearest(RF_QUARTER, "MS"), "ms") == 0);
    CHECK(strcmp(rf_model_key_nearest(RF_FULL, "karb_f"), "karbf") == 0);
    {
        const char *nc = rf_model_key_nearest(RF_HALF, "cfs");
        CHECK(nc && strcmp(nc, "csf") == 0);  /* one transposition */
    }
    CHECK(rf_model_key_nearest(RF_HALF, "ksfront") == NULL);  /* 4 edits of 7 */
    CHECK(rf_model_key_nearest(RF_QUARTER, "xy") == NULL);
    CHECK(rf_model_key_nearest(RF_QUARTER, "wheelbase") == NULL);
    CHECK(rf_model_key_nearest(RF_QUARTER, NULL) == NULL);
}

static void test_load(void)
{
    char path[512], dir[64];
    FILE *f;

    CHECK(rf_model_load("/nonexistent/ridefrf/car.txt", &mod, err, sizeof err)
          == RF_EIO);
    CHECK(has("/nonexistent/ridefrf/car.txt: cannot open: "));
    CHECK(has("No such file"));

    f = scratch_open("model", path, sizeof path);
    CHECK(f != NULL);
    if (!f) return;
    fputs(half_txt, f);
    fclose(f);
    CHECK(rf_model_load(path, &mod, err, sizeof err) == RF_OK);
    CHECK(mod.kind == RF_HALF);
    CHECK_CLOSE(mod.v[RF_K_CTR], 12.5, 0, 0);

    /* An error in a loaded file names the path. */
    f = fopen(path, "wb");
    CHECK(f != NULL);
    if (f) {
        fputs("model = half\nms = 1\nms = 2\n", f);
        fclose(f);
        CHECK(rf_model_load(path, &mod, err, sizeof err) == RF_EPARSE);
        CHECK(has(path) && has(":3: key 'ms': duplicate (first given on line 2)"));
    }

    /* Too large: 1 MiB + 1 bytes of comments. */
    f = fopen(path, "wb");
    CHECK(f != NULL);
    if (f) {
        fputs("model = quarter\n", f);
        while (ftell(f) <= 1024L * 1024L)
            fputs("# ........ padding ...........\n", f);
        fclose(f);
        CHECK(rf_model_load(path, &mod, err, sizeof err) == RF_EIO);
        CHECK(has("file too large"));
    }
    remove(path);

    /* A directory. */
    snprintf(dir, sizeof dir, "/tmp");
    CHECK(rf_model_load(dir, &mod, err, sizeof err) != RF_OK);
    CHECK(has("/tmp: cannot"));
    CHECK(rf_model_load(NULL, &mod, err, sizeof err) == RF_EINVAL);
}

int main(void)
{
    test_valid();
    test_syntax_variants();
    test_errors();
    test_set_validate();
    test_names();
    test_load();
    return check_summary();
}
