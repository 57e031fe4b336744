/* Parameter studies: spec parsing, derived parameters, grid order, shards,
 * body and wheel-hop mode selection. */
#include <math.h>
#include <string.h>
#include "check.h"
#include "vehicle.h"
#include "ridefrf/sweep.h"

#define PI 3.14159265358979323846

static rf_sweep sw;           /* large: static */
static rf_sweep_param par;
static char err[512];


static rf_model quarter(void)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_QUARTER;
    set_key(&m, RF_K_MS, 329.5); set_key(&m, RF_K_MU, 31.25); set_key(&m, RF_K_KS, 23622);
    set_key(&m, RF_K_CS, 2000); set_key(&m, RF_K_KT, 212108); set_key(&m, RF_K_CT, 207);
    return m;
}

static rf_model half(void)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_HALF;
    set_key(&m, RF_K_MS, 635); set_key(&m, RF_K_IY, 768.35); set_key(&m, RF_K_A, 1.015);
    set_key(&m, RF_K_B, 1.895); set_key(&m, RF_K_MUF, 35.5); set_key(&m, RF_K_MUR, 35.5);
    set_key(&m, RF_K_KSF, 27000); set_key(&m, RF_K_KSR, 30000); set_key(&m, RF_K_CSF, 2570);
    set_key(&m, RF_K_CSR, 2570); set_key(&m, RF_K_KTF, 268000); set_key(&m, RF_K_KTR, 268000);
    return m;
}

static int parse(rf_model_kind kind, const char *spec, int log)
{
    return rf_sweep_param_parse(kind, spec, log, &par, err, sizeof err) == RF_OK;
}

/* spec must fail with RF_EPARSE and a message containing want */
static void parse_fails(rf_model_kind kind, const char *spec, int log, const char *want)
{
    rf_status st = rf_sweep_param_parse(kind, spec, log, &par, err, sizeof err);
    CHECK(st == RF_EPARSE);
    if (!CHECK(strstr(err, want) != NULL))
        fprintf(stderr, "  spec '%s': message '%s' lacks '%s'\n", spec, err, want);
}

static void test_lists_and_ranges(void)
{
    size_t i;
    CHECK(parse(RF_QUARTER, "cs=1000,2385.5,-0,3e3", 0));
    CHECK(par.kind == RF_SWEEP_KEY && par.key == RF_K_CS && !par.range);
    CHECK(par.count == 4);
    CHECK(rf_sweep_param_value(&par, 1) == 2385.5);
    CHECK(rf_sweep_param_value(&par, 2) == 0 && !signbit(rf_sweep_param_value(&par, 2)));
    CHECK(rf_sweep_param_value(&par, 3) == 3000);
    CHECK(isnan(rf_sweep_param_value(&par, 4)));
    CHECK(strcmp(par.name, "cs") == 0);

    /* linear: ends exact, even steps */
    CHECK(parse(RF_QUARTER, "ks=12000:30000:7", 0));
    CHECK(par.range && !par.log && par.count == 7);
    CHECK(rf_sweep_param_value(&par, 0) == 12000);
    CHECK(rf_sweep_param_value(&par, 6) == 30000);
    for (i = 0; i < 7; i++) CHECK_CLOSE(rf_sweep_param_value(&par, i), 12000 + 3000.0 * (double)i, 0, 1e-15);

    /* --log: geometric, constant ratio (stop/start)^(1/(n-1)) */
    CHECK(parse(RF_QUARTER, "cs=250:4385:9", 1));
    CHECK(par.log);
    CHECK(rf_sweep_param_value(&par, 0) == 250 && rf_sweep_param_value(&par, 8) == 4385);
    for (i = 1; i < 9; i++)
        CHECK_CLOSE(rf_sweep_param_value(&par, i) / rf_sweep_param_value(&par, i - 1),
                    pow(4385.0 / 250.0, 1.0 / 8.0), 0, 1e-14);
    CHECK_CLOSE(rf_sweep_param_value(&par, 4), sqrt(250.0 * 4385.0), 0, 1e-14);
    /* --log does not change lists; a descending range is fine */
    CHECK(parse(RF_QUARTER, "cs=-1,5", 1) && rf_sweep_param_value(&par, 0) == -1);
    CHECK(parse(RF_QUARTER, "ms=400:200:3", 1));
    CHECK_CLOSE(rf_sweep_param_value(&par, 1), sqrt(400.0 * 200.0), 0, 1e-15);
    /* count 1: start alone */
    CHECK(parse(RF_QUARTER, "kt=2e5:3e5:1", 0) && par.count == 1);
    CHECK(rf_sweep_param_value(&par, 0) == 2e5);
    /* every key of the kind; derived names */
    CHECK(parse(RF_FULL, "karbr=0:9000:4", 0) && par.key == RF_K_KARBR);
    CHECK(parse(RF_HALF, "iy=700,800", 0) && par.key == RF_K_IY);
    CHECK(parse(RF_QUARTER, "zeta=0.1,0.3", 0) && par.kind == RF_SWEEP_ZETA && par.key == RF_K_CS);
    CHECK(parse(RF_QUARTER, "mass_ratio=5:15:3", 0) && par.key == RF_K_MU);
    CHECK(parse(RF_QUARTER, "stiffness_ratio=8", 0) && par.key == RF_K_KT);
}

static void test_spec_errors(void)
{
    parse_fails(RF_QUARTER, "cs", 0, "expected KEY=v1,v2,... or KEY=start:stop:count");
    parse_fails(RF_QUARTER, "=1,2", 0, "expected KEY=");
    parse_fails(RF_QUARTER, "cs=", 0, "no values after '='");
    parse_fails(RF_QUARTER, "csx=1,2", 0, "unknown parameter 'csx' for a quarter model (did you mean 'cs'?)");
    parse_fails(RF_QUARTER, "zetta=0.1", 0, "(did you mean 'zeta'?)");
    parse_fails(RF_HALF, "ks=1", 0, "unknown parameter 'ks' for a half model");
    parse_fails(RF_HALF, "kfs=1", 0, "(did you mean 'ksf'?)");
    parse_fails(RF_QUARTER, "qqqqqq=1", 0, "unknown parameter 'qqqqqq' for a quarter model");
    parse_fails(RF_QUARTER, "model=1", 0, "cannot be swept");
    parse_fails(RF_QUARTER, "cs=1,,2", 0, "value 2 ('') is not a finite number");
    parse_fails(RF_QUARTER, "cs=1,2,", 0, "value 3");
    parse_fails(RF_QUARTER, "cs=1,abc", 0, "value 2 ('abc')");
    parse_fails(RF_QUARTER, "cs=nan", 0, "not a finite number");
    parse_fails(RF_QUARTER, "cs=inf", 0, "not a finite number");
    parse_fails(RF_QUARTER, "cs=0x10", 0, "not a finite number");
    parse_fails(RF_QUARTER, "cs=1e999", 0, "not a finite number");
    parse_fails(RF_QUARTER, "cs=1:2", 0, "expected KEY=start:stop:count");
    parse_fails(RF_QUARTER, "cs=1:2:3:4", 0, "expected KEY=start:stop:count");
    parse_fails(RF_QUARTER, "cs=1,2:3:4", 0, "expected KEY=start:stop:count");
    parse_fails(RF_QUARTER, "cs=1:x:4", 0, "expected KEY=start:stop:count");
    parse_fails(RF_QUARTER, "cs=1:2:0", 0, "count must be a whole number from 1 to 100000000");
    parse_fails(RF_QUARTER, "cs=1:2:-3", 0, "count must be a whole number");
    parse_fails(RF_QUARTER, "cs=1:2:2.5", 0, "count must be a whole number");
    parse_fails(RF_QUARTER, "cs=1:2:1e9", 0, "count must be a whole number");
    parse_fails(RF_QUARTER, "cs=0:2000:5", 1, "--log needs start and stop > 0");
    parse_fails(RF_QUARTER, "cs=100:-5:5", 1, "--log needs start and stop > 0");
    parse_fails(RF_HALF, "zeta=0.2", 0, "zeta is defined for quarter models (on a half car sweep csf or csr)");
    parse_fails(RF_FULL, "mass_ratio=8", 0, "on a full car sweep muf or mur");
    parse_fails(RF_HALF, "stiffness_ratio=8", 0, "sweep ktf or ktr");
    CHECK(rf_sweep_param_parse(RF_QUARTER, NULL, 0, &par, err, sizeof err) == RF_EINVAL);
    CHECK(rf_sweep_param_parse((rf_model_kind)7, "cs=1", 0, &par, err, sizeof err) == RF_EINVAL);
    {
        /* the list limit */
        static char big[RF_SWEEP_MAX_LIST * 2 + 16];
        size_t i, n = 0;
        n += (size_t)snprintf(big, sizeof big, "cs=1");
        for (i = 1; i <= RF_SWEEP_MAX_LIST; i++) n += (size_t)snprintf(big + n, sizeof big - n, ",1");
        parse_fails(RF_QUARTER, big, 0, "at most 4096 listed values");
    }
}

static void test_derived(void)
{
    rf_model m = quarter(), out;
    const char *specs[2];
    double v[2];
    double ms = m.v[RF_K_MS], ks = m.v[RF_K_KS];
    /* zeta = 0.3 gives cs = 0.6 sqrt(ks ms) and leaves every other key alone */
    specs[0] = "zeta=0.3";
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 1, 0, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 0, &out, v, err, sizeof err) == RF_OK);
    CHECK(v[0] == 0.3);
    CHECK_CLOSE(out.v[RF_K_CS], 0.6 * sqrt(ks * ms), 0, 1e-15);
    CHECK_CLOSE(out.v[RF_K_CS] / (2 * sqrt(out.v[RF_K_KS] * out.v[RF_K_MS])), 0.3, 0, 1e-15);
    CHECK(out.v[RF_K_MU] == m.v[RF_K_MU] && out.v[RF_K_KT] == m.v[RF_K_KT] && out.v[RF_K_KS] == ks);
    /* mass_ratio = 7.5: mu = ms/7.5 */
    specs[0] = "mass_ratio=7.5";
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 1, 0, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 0, &out, v, err, sizeof err) == RF_OK);
    CHECK_CLOSE(out.v[RF_K_MU], 329.5 / 7.5, 0, 1e-15);
    CHECK(out.v[RF_K_CS] == 2000);
    /* stiffness_ratio = 9.25: kt = 9.25 ks */
    specs[0] = "stiffness_ratio=9.25";
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 1, 0, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 0, &out, v, err, sizeof err) == RF_OK);
    CHECK_CLOSE(out.v[RF_K_KT], 9.25 * 23622, 0, 1e-15);
    /* zeta refers to the point's own ks and ms, whatever the loop order */
    specs[0] = "zeta=0.25,0.4";
    specs[1] = "ms=250,412.5";
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 2, 0, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 3, &out, v, err, sizeof err) == RF_OK);
    CHECK(v[0] == 0.4 && v[1] == 412.5 && out.v[RF_K_MS] == 412.5);
    CHECK_CLOSE(out.v[RF_K_CS], 0.8 * sqrt(ks * 412.5), 0, 1e-15);
    /* conflicts */
    specs[0] = "zeta=0.2";
    specs[1] = "cs=1000,2000";
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 2, 0, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "zeta sets cs, which --param cs also sweeps") != NULL);
    specs[0] = "cs=1,2";
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 2, 0, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "cs is swept twice") != NULL);
    specs[0] = "cs=1:2:20000";
    specs[1] = "ks=1:2:20000";
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 2, 0, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "grid points is more than") != NULL);
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 3, 0, err, sizeof err) == RF_EPARSE);
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 0, 0, err, sizeof err) == RF_EPARSE);
}

static void test_invalid_points(void)
{
    rf_model m = quarter(), out;
    const char *specs[2] = {"ms=300,-5", NULL};
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 1, 0, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 0, &out, NULL, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 1, &out, NULL, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "ms = -5: q.car: key 'ms': must be > 0 (got -5)") != NULL);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 2, &out, NULL, err, sizeof err) == RF_EINVAL);
    specs[0] = "mass_ratio=0,2";
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 1, 0, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 0, &out, NULL, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "mass_ratio = 0: mass_ratio must be > 0") != NULL);
    specs[0] = "zeta=-0.1";
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 1, 0, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 0, &out, NULL, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "zeta = -0.1: zeta must be >= 0") != NULL);
    specs[0] = "cs=1e300";   /* finite but beyond RF_MODEL_MAX_ABS */
    CHECK(rf_sweep_init(&sw, RF_QUARTER, specs, 1, 0, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "q.car", 0, &out, NULL, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "key 'cs'") != NULL);
}

static void test_grid_order(void)
{
    rf_model m = half(), out;
    const char *specs[2] = {"ksf=20000:30000:3", "csr=1000,2000,3500,5000"};
    double v[2];
    size_t i0, i1, idx = 0;
    CHECK(rf_sweep_init(&sw, RF_HALF, specs, 2, 0, err, sizeof err) == RF_OK);
    CHECK(sw.np == 2 && sw.npoints == 12);
    /* outer first parameter, inner second */
    for (i0 = 0; i0 < 3; i0++)
        for (i1 = 0; i1 < 4; i1++, idx++) {
            CHECK(rf_sweep_point(&sw, &m, NULL, idx, &out, v, err, sizeof err) == RF_OK);
            CHECK(v[0] == 20000 + 5000.0 * (double)i0);
            CHECK(v[1] == sw.p[1].list[i1]);
            CHECK(out.v[RF_K_KSF] == v[0] && out.v[RF_K_CSR] == v[1]);
            CHECK(out.v[RF_K_KSR] == 30000 && out.v[RF_K_CSF] == 2570);
        }
}

static void test_shards(void)
{
    size_t totals[] = {0, 1, 2, 5, 7, 12, 1000, 1000003};
    size_t ns[] = {1, 2, 3, 4, 7, 13, 1000};
    size_t t, k, i, b, e;
    for (t = 0; t < sizeof totals / sizeof totals[0]; t++)
        for (k = 0; k < sizeof ns / sizeof ns[0]; k++) {
            size_t next = 0, smin = (size_t)-1, smax = 0, n = ns[k];
            int ok = 1;
            for (i = 1; i <= n; i++) {
                if (rf_sweep_shard(totals[t], i, n, &b, &e) != RF_OK) ok = 0;
                if (b != next || e < b) ok = 0;   /* contiguous, in order */
                next = e;
                if (e - b < smin) smin = e - b;
                if (e - b > smax) smax = e - b;
            }
            CHECK(ok && next == totals[t] && smax - smin <= 1);
        }
    /* more shards than items: the first get one each, the rest are empty */
    CHECK(rf_sweep_shard(3, 3, 5, &b, &e) == RF_OK && b == 2 && e == 3);
    CHECK(rf_sweep_shard(3, 4, 5, &b, &e) == RF_OK && b == e);
    CHECK(rf_sweep_shard(3, 0, 5, &b, &e) == RF_EINVAL);
    CHECK(rf_sweep_shard(3, 6, 5, &b, &e) == RF_EINVAL);
    CHECK(rf_sweep_shard(3, 1, 0, &b, &e) == RF_EINVAL);
    CHECK(rf_sweep_shard(3, 1, 1, NULL, &e) == RF_EINVAL);

    CHECK(rf_sweep_shard_parse("2/5", &i, &k, err, sizeof err) == RF_OK && i == 2 && k == 5);
    CHECK(rf_sweep_shard_parse("1/1", &i, &k, err, sizeof err) == RF_OK && i == 1 && k == 1);
    {
        static const char *bad[] = {"0/3", "4/3", "1/0", "junk", "1/", "/3", "1/3x", "-1/3",
                                    "1.5/3", " 1/3", "1/3/4", "1/99999999999", ""};
        for (t = 0; t < sizeof bad / sizeof bad[0]; t++)
            CHECK(rf_sweep_shard_parse(bad[t], &i, &k, err, sizeof err) == RF_EPARSE);
    }
    CHECK(rf_sweep_shard_parse("0/3", &i, &k, err, sizeof err) == RF_EPARSE &&
          strstr(err, "shards are numbered from 1") != NULL);
}

static void test_modes(void)
{
    rf_model m = quarter();
    rf_system s;
    rf_mode body, hop;
    /* undamped 2-DOF quarter car: closed-form natural frequencies */
    double ms = m.v[RF_K_MS], mu = m.v[RF_K_MU], ks = m.v[RF_K_KS], kt = m.v[RF_K_KT];
    double b = ms * (ks + kt) + mu * ks, disc = sqrt(b * b - 4 * ms * mu * ks * kt);
    m.v[RF_K_CS] = 0;
    m.v[RF_K_CT] = 0;
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    CHECK(rf_sweep_modes(&s, &body, &hop) == RF_OK);
    CHECK_CLOSE(body.fn_hz, sqrt((b - disc) / (2 * ms * mu)) / (2 * PI), 0, 1e-10);
    CHECK_CLOSE(hop.fn_hz, sqrt((b + disc) / (2 * ms * mu)) / (2 * PI), 0, 1e-10);
    CHECK_CLOSE(body.zeta, 0, 1e-9, 0);
    /* half car: bounce below pitch; the first wheel hop near sqrt((ks+kt)/mu) */
    m = half();
    m.v[RF_K_CSF] = m.v[RF_K_CSR] = 0;
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    CHECK(rf_sweep_modes(&s, &body, &hop) == RF_OK);
    CHECK(body.fn_hz > 1.0 && body.fn_hz < 1.6);
    CHECK_CLOSE(hop.fn_hz, sqrt((27000 + 268000) / 35.5) / (2 * PI), 0, 0.01);
    CHECK(rf_sweep_modes(NULL, &body, &hop) == RF_EINVAL);
}

/* Linked keys: the first takes the values, the others keep their ratio. */
static void test_linked(void)
{
    rf_model m = half(), pm;
    const char *spec[2] = {"ksf,ksr=13500,27000,54000", "csr=1000,2000"};
    double v[2];
    set_key(&m, RF_K_CSR, 2385);
    CHECK(parse(RF_HALF, "csf,csr=1000:3000:5", 0));
    CHECK(par.key == RF_K_CSF && par.nlinked == 1 && par.linked[0] == RF_K_CSR);
    CHECK(strcmp(par.name, "csf,csr") == 0);
    CHECK(rf_sweep_init(&sw, RF_HALF, spec, 2, 0, err, sizeof err) == RF_OK);
    CHECK(sw.npoints == 6);
    /* point 2: ksf = 27000 (its base value: factor 1), csr = 1000 */
    CHECK(rf_sweep_point(&sw, &m, "h.car", 2, &pm, v, err, sizeof err) == RF_OK);
    CHECK(v[0] == 27000 && v[1] == 1000);
    CHECK(pm.v[RF_K_KSF] == 27000 && pm.v[RF_K_KSR] == 30000 && pm.v[RF_K_CSR] == 1000);
    /* point 4: ksf doubled, so ksr too */
    CHECK(rf_sweep_point(&sw, &m, "h.car", 4, &pm, v, err, sizeof err) == RF_OK);
    CHECK_CLOSE(pm.v[RF_K_KSR], 60000, 0, 1e-15);
    CHECK(pm.v[RF_K_CSF] == 2570);
    /* ctf,ctr from a base of 0: both take the value */
    CHECK(parse(RF_HALF, "ctf,ctr=150", 0));
    spec[0] = "ctf,ctr=150";
    CHECK(rf_sweep_init(&sw, RF_HALF, spec, 1, 0, err, sizeof err) == RF_OK);
    CHECK(rf_sweep_point(&sw, &m, "h.car", 0, &pm, v, err, sizeof err) == RF_OK);
    CHECK(pm.v[RF_K_CTF] == 150 && pm.v[RF_K_CTR] == 150 && pm.set[RF_K_CTR]);
    /* errors */
    CHECK(!parse(RF_HALF, "csf,csf=1,2", 0) && strstr(err, "linked twice"));
    CHECK(!parse(RF_HALF, "csf,=1,2", 0) && strstr(err, "empty key"));
    CHECK(!parse(RF_HALF, "csf,csx=1,2", 0) && strstr(err, "unknown parameter 'csx'"));
    CHECK(!parse(RF_QUARTER, "cs,zeta=1,2", 0) && strstr(err, "zeta is derived"));
    CHECK(!parse(RF_HALF, "csf,csr,ksf,ksr,ctf=1", 0) && strstr(err, "at most 4"));
    spec[0] = "csf,csr=1000:3000:5";
    spec[1] = "csr=1,2";
    CHECK(rf_sweep_init(&sw, RF_HALF, spec, 2, 0, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "csr is swept by both"));
}

int main(void)
{
    test_linked();
    test_lists_and_ranges();
    test_spec_errors();
    test_derived();
    test_invalid_points();
    test_grid_order();
    test_shards();
    test_modes();
    return check_summary();
}
