/* Batch FRF path (rf_frf_batch, rf_frf_batch_eval) against the dense
 * reference (rf_frf_dofs, rf_frf_eval): random left/right- and
 * front/rear-asymmetric quarter, half and full cars with anti-roll bars and
 * tire damping, 0.01-1000 Hz; undamped systems at and near resonance
 * (status and values identical to the dense path there); no structure;
 * invalid arguments; independence of a frequency's place in the batch. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "check.h"
#include "scratch.h"
#include "vehicle.h"
#include "ridefrf/frf.h"
#include "ridefrf/model.h"
#include "ridefrf/system.h"

#define NF 3001          /* frequencies per system: not a multiple of the lanes */
#define TOL 1e-12        /* relative agreement asked of the batch path */

static unsigned long long rng = 0x2545F4914F6CDD1Dull;
static double urand(double lo, double hi)   /* xorshift64*, fixed seed */
{
    rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
    return lo + (hi - lo) * (double)((rng * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}


static rf_model random_model(rf_model_kind kind)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = kind;
    if (kind == RF_QUARTER) {
        set_key(&m, RF_K_MS, urand(150, 900)); set_key(&m, RF_K_MU, urand(20, 120));
        set_key(&m, RF_K_KS, urand(8e3, 6e4)); set_key(&m, RF_K_CS, urand(300, 5e3));
        set_key(&m, RF_K_KT, urand(1e5, 4e5)); set_key(&m, RF_K_CT, urand(0, 800));
        return m;
    }
    set_key(&m, RF_K_MS, urand(500, 2500)); set_key(&m, RF_K_IY, urand(600, 4000));
    set_key(&m, RF_K_A, urand(0.9, 1.6)); set_key(&m, RF_K_B, urand(1.0, 1.8));
    set_key(&m, RF_K_MUF, urand(25, 70)); set_key(&m, RF_K_MUR, urand(25, 70));
    set_key(&m, RF_K_KSF, urand(1.2e4, 5e4)); set_key(&m, RF_K_KSR, urand(1.2e4, 5e4));
    set_key(&m, RF_K_CSF, urand(600, 4e3)); set_key(&m, RF_K_CSR, urand(600, 4e3));
    set_key(&m, RF_K_KTF, urand(1.5e5, 3e5)); set_key(&m, RF_K_KTR, urand(1.5e5, 3e5));
    set_key(&m, RF_K_CTF, urand(20, 600)); set_key(&m, RF_K_CTR, urand(20, 600));
    if (kind == RF_FULL) {
        set_key(&m, RF_K_IX, urand(300, 900)); set_key(&m, RF_K_TF, urand(1.3, 1.7));
        set_key(&m, RF_K_TR, urand(1.3, 1.7));
        set_key(&m, RF_K_KARBF, urand(0, 3e4)); set_key(&m, RF_K_KARBR, urand(0, 2e4));
    }
    return m;
}

/* Make every corner different (left/right too) and K, C non-symmetric by
 * scaling each structural entry independently; the pattern is kept. */
static void perturb(rf_system *s)
{
    size_t i, n = s->n;
    for (i = 0; i < n * n; i++) {
        if (s->k[i] != 0) s->k[i] *= urand(0.8, 1.25);
        if (s->c[i] != 0) s->c[i] *= urand(0.8, 1.25);
    }
    for (i = 0; i < n; i++) s->m[i * n + i] *= urand(0.8, 1.25);
    for (i = 0; i < n * s->nw; i++) {
        if (s->kr[i] != 0) s->kr[i] *= urand(0.9, 1.1);
        if (s->cr[i] != 0) s->cr[i] *= urand(0.9, 1.1);
    }
}

static double freqs[NF];
static double complex xf[NF * RF_MAX_DOF * RF_MAX_WHEEL];
static rf_status stf[NF];

static void log_grid(double lo, double hi)
{
    size_t i;
    for (i = 0; i < NF; i++) freqs[i] = lo * pow(hi / lo, (double)i / (NF - 1));
}

static double crel(double complex got, double complex want)
{
    double d = cabs(got - want), m = cabs(want);
    if (got == want) return 0;
    return m > 0 ? d / m : d;
}

/* Leave a gnuplot-ready record of a failing comparison. */
static void dump(const char *what, size_t ncol, const double complex *got,
                 const double complex *want, size_t col)
{
    char stem[96];
    FILE *f;
    size_t i;
    snprintf(stem, sizeof stem, "test_frf_fast_%s", what);
    if (!(f = scratch_dump(stem))) return;
    fprintf(f, "# f_hz |got| |want| rel_err (column %zu)\n", col);
    for (i = 0; i < NF; i++)
        fprintf(f, "%.17g %.17g %.17g %.3g\n", freqs[i], cabs(got[i * ncol + col]),
                cabs(want[i * ncol + col]), crel(got[i * ncol + col], want[i * ncol + col]));
    fclose(f);
}

/* Worst entry-wise relative difference, for the record. */
static double worst_entry;

/* rf_frf_batch equals rf_frf_dofs at every frequency, normwise per input:
 * |x_dq − ref_dq| <= TOL · max_d' |ref_d'q|. (Entry-wise relative agreement
 * is not a fair test: some responses vanish at 0 Hz, e.g. a half car's
 * front wheel under a rear road input, and both paths lose digits there
 * through cancellation.) Returns the worst normwise difference. */
static double compare_dofs(rf_frf *w, const rf_system *s, const char *what)
{
    static double complex ref[NF * RF_MAX_DOF * RF_MAX_WHEEL];
    size_t i, d, q, n = s->n, nw = s->nw, nc = n * nw, bad_col = nc;
    double worst = 0;
    int stat_ok = 1;
    CHECK(rf_frf_batch(w, freqs, NF, xf, stf) == RF_OK);
    for (i = 0; i < NF; i++) {
        rf_status r = rf_frf_dofs(w, freqs[i], ref + i * nc);
        if (r != stf[i]) stat_ok = 0;
        for (q = 0; q < nw; q++) {
            double scale = 0;
            for (d = 0; d < n; d++)
                if (cabs(ref[i * nc + d * nw + q]) > scale) scale = cabs(ref[i * nc + d * nw + q]);
            for (d = 0; d < n; d++) {
                double complex g = xf[i * nc + d * nw + q], r0 = ref[i * nc + d * nw + q];
                double e = cabs(g - r0) / scale;
                if (crel(g, r0) > worst_entry) worst_entry = crel(g, r0);
                if (e > worst) worst = e;
                if (!(e <= TOL) && bad_col == nc) bad_col = d * nw + q;
            }
        }
    }
    CHECK(stat_ok);
    if (bad_col < nc) dump(what, nc, xf, ref, bad_col);
    return worst;
}

/* rf_frf_batch_eval equals rf_frf_eval; output y = c·x + d·u is compared
 * relative to the size of its terms, (|jω|^deriv)(Σ|c_i|·max|x| + Σ|d_q u_q|),
 * which is what a normwise agreement of x carries over to y. */
static double compare_eval(rf_frf *w, const rf_system *s, const rf_input *in,
                           const rf_output *o, size_t no)
{
    static double complex ref[NF * 32], got[NF * 32];
    double complex xd[RF_MAX_DOF];
    rf_output dof[RF_MAX_DOF];
    size_t i, j, k, bad = no;
    double worst = 0;
    int stat_ok = 1;
    for (k = 0; k < s->n; k++) rf_system_output(s, k, &dof[k]);
    CHECK(rf_frf_batch_eval(w, in, o, no, freqs, NF, got, stf) == RF_OK);
    for (i = 0; i < NF; i++) {
        double om = 6.28318530717958647692 * freqs[i], xmax = 0;
        if (rf_frf_eval(w, in, o, no, freqs[i], ref + i * no) != stf[i]) stat_ok = 0;
        rf_frf_eval(w, in, dof, s->n, freqs[i], xd);
        for (k = 0; k < s->n; k++) if (cabs(xd[k]) > xmax) xmax = cabs(xd[k]);
        for (j = 0; j < no; j++) {
            double scale = 0, e;
            for (k = 0; k < s->n; k++) scale += hypot(o[j].ck[k], om * o[j].cc[k]) * xmax;
            for (k = 0; in->force_dof < 0 && k < s->nw; k++)
                if (in->active[k]) scale += hypot(o[j].dk[k], om * o[j].dc[k]);
            scale *= pow(om, o[j].deriv);
            e = cabs(got[i * no + j] - ref[i * no + j]) / scale;
            if (crel(got[i * no + j], ref[i * no + j]) > worst_entry)
                worst_entry = crel(got[i * no + j], ref[i * no + j]);
            if (e > worst) worst = e;
            if (!(e <= TOL) && bad == no) bad = j;
        }
    }
    CHECK(stat_ok);
    if (bad < no) dump("eval", no, got, ref, bad);
    return worst;
}

static void test_random_vehicles(void)
{
    static const rf_model_kind kinds[3] = {RF_QUARTER, RF_HALF, RF_FULL};
    static const size_t order[3] = {1, 2, 3};
    double worst[3] = {0, 0, 0}, worst_eval = 0;
    int k, t;
    log_grid(0.01, 1000);
    for (k = 0; k < 3; k++)
        for (t = 0; t < 40; t++) {
            rf_model m = random_model(kinds[k]);
            rf_system s;
            rf_frf *w;
            rf_output o[32];
            rf_input in;
            size_t i, no = 0;
            double e;
            CHECK(rf_system_assemble(&m, &s) == RF_OK);
            if (t % 2) perturb(&s);
            w = rf_frf_alloc(&s);
            CHECK(w != NULL);
            if (!w) continue;
            CHECK(rf_frf_batch_order(w) == order[k]);
            e = compare_dofs(w, &s, "dofs");
            if (e > worst[k]) worst[k] = e;
            /* every output, several inputs */
            for (i = 0; i < rf_system_output_count(&s); i++) rf_system_output(&s, i, &o[no++]);
            CHECK(rf_system_input(&s, "road", urand(3, 40), &in) == RF_OK);
            e = compare_eval(w, &s, &in, o, no);
            if (e > worst_eval) worst_eval = e;
            CHECK(rf_system_input(&s, s.wheel[(size_t)t % s.nw], 0, &in) == RF_OK);
            e = compare_eval(w, &s, &in, o + (size_t)t % no, 1);
            if (e > worst_eval) worst_eval = e;
            in.force_dof = (int)((size_t)t % s.n);
            e = compare_eval(w, &s, &in, o, no);
            if (e > worst_eval) worst_eval = e;
            CHECK(rf_frf_batch_fallbacks(w) == 0);
            rf_frf_free(w);
        }
    printf("worst normwise difference, batch vs dense: quarter %.2g, half %.2g, full %.2g, "
           "outputs %.2g (worst entry-wise %.2g)\n", worst[0], worst[1], worst[2], worst_eval,
           worst_entry);
    for (k = 0; k < 3; k++) CHECK_CLOSE(worst[k], 0, TOL, 0);
    CHECK_CLOSE(worst_eval, 0, TOL, 0);
}

/* Undamped cars: the batch path hands the frequencies at and near each
 * resonance to the dense path, so statuses match exactly and values there
 * are the dense values. */
static void test_undamped(void)
{
    rf_model m = random_model(RF_FULL);
    rf_system s;
    rf_frf *w;
    size_t i, j, nc, nill = 0;
    int same = 1;
    static double complex ref[NF * RF_MAX_DOF * RF_MAX_WHEEL];
    m.v[RF_K_CSF] = m.v[RF_K_CSR] = m.v[RF_K_CTF] = m.v[RF_K_CTR] = 0;
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    nc = s.n * s.nw;
    w = rf_frf_alloc(&s);
    /* a fine grid over the body and wheel-hop modes */
    for (i = 0; i < NF; i++) freqs[i] = 0.5 + 19.5 * (double)i / (NF - 1);
    rf_frf_batch(w, freqs, NF, xf, stf);
    for (i = 0; i < NF; i++) {
        rf_status r = rf_frf_dofs(w, freqs[i], ref + i * nc);
        if (r != stf[i]) same = 0;
        if (r != RF_OK) {
            nill++;
            for (j = 0; j < nc; j++)
                if (memcmp(&xf[i * nc + j], &ref[i * nc + j], sizeof ref[0]) != 0 &&
                    !(isnan(creal(ref[i * nc + j])) && isnan(creal(xf[i * nc + j]))))
                    same = 0;
        } else {
            for (j = 0; j < nc; j++)
                if (!(crel(xf[i * nc + j], ref[i * nc + j]) <= 1e-9)) same = 0;
        }
    }
    CHECK(same);
    rf_frf_free(w);
    /* exactly singular: a free-floating quarter car (no tire) at 0 Hz */
    {
        rf_model q = random_model(RF_QUARTER);
        double f[3] = {0.0, 1.0, 2.0};
        double complex x[3 * 2];
        rf_status st[3];
        q.v[RF_K_KT] = 0; q.v[RF_K_CT] = 0;
        CHECK(rf_system_assemble(&q, &s) == RF_OK);
        s.kr[1] = 1.0;   /* keep an input */
        w = rf_frf_alloc(&s);
        CHECK(rf_frf_batch(w, f, 3, x, st) == RF_ESINGULAR);
        CHECK(st[0] == RF_ESINGULAR && st[1] == RF_OK && st[2] == RF_OK);
        CHECK(isnan(creal(x[0])) && isnan(cimag(x[1])));
        CHECK(isfinite(creal(x[2])) && isfinite(creal(x[5])));
        rf_frf_free(w);
    }
    /* undamped quarter car exactly at (the doubles nearest) its two natural
     * frequencies, and around them */
    {
        rf_model q = random_model(RF_QUARTER);
        double ms, mu, ks, kt, b, c, f[64];
        double complex x[64 * 2], r[2];
        rf_status st[64];
        size_t k;
        int ok = 1, hit = 0;
        q.v[RF_K_CS] = q.v[RF_K_CT] = 0;
        ms = q.v[RF_K_MS]; mu = q.v[RF_K_MU]; ks = q.v[RF_K_KS]; kt = q.v[RF_K_KT];
        CHECK(rf_system_assemble(&q, &s) == RF_OK);
        w = rf_frf_alloc(&s);
        /* ms mu w^4 - (ms (ks + kt) + mu ks) w^2 + ks kt = 0 */
        b = ms * (ks + kt) + mu * ks;
        c = sqrt(b * b - 4 * ms * mu * ks * kt);
        for (k = 0; k < 64; k++) {
            double w2 = k < 32 ? (b - c) / (2 * ms * mu) : (b + c) / (2 * ms * mu);
            double f0 = sqrt(w2) / 6.28318530717958647692;
            f[k] = f0 * (1 + ((double)(k % 32) - 16) * 1e-15);
        }
        rf_frf_batch(w, f, 64, x, st);
        for (k = 0; k < 64; k++) {
            rf_status r0 = rf_frf_dofs(w, f[k], r);
            if (r0 != st[k]) ok = 0;
            if (r0 != RF_OK) {
                hit++;
                if (memcmp(r, x + 2 * k, sizeof r) && !isnan(creal(r[0]))) ok = 0;
            }
        }
        CHECK(ok);
        CHECK(hit > 0);
        CHECK(rf_frf_batch_fallbacks(w) >= (size_t)hit);
        printf("undamped quarter car at resonance: %d of 64 frequencies ill-conditioned, "
               "%zu recomputed densely\n", hit, rf_frf_batch_fallbacks(w));
        rf_frf_free(w);
    }
    printf("undamped full car: %zu of %d frequencies ill-conditioned or singular\n", nill, NF);
}

/* A system with no wheel blocks (every DOF coupled to every other) uses the
 * dense path throughout: identical results. */
static void test_no_structure(void)
{
    rf_system s;
    rf_frf *w;
    size_t i, j, n = 6;
    static double complex ref[NF * RF_MAX_DOF * RF_MAX_WHEEL];
    int same = 1;
    memset(&s, 0, sizeof s);
    s.n = n; s.nw = 2;
    for (i = 0; i < n; i++) {
        s.m[i * n + i] = urand(1, 10);
        for (j = 0; j < n; j++) {
            s.k[i * n + j] = urand(-1, 1) + (i == j ? 10 : 0);
            s.c[i * n + j] = urand(0, 0.5);
        }
    }
    s.kr[0] = 1; s.cr[0] = 0.1; s.kr[(n - 1) * 2 + 1] = 2;
    w = rf_frf_alloc(&s);
    CHECK(rf_frf_batch_order(w) == n);
    log_grid(0.01, 1000);
    CHECK(rf_frf_batch(w, freqs, NF, xf, NULL) == RF_OK);
    for (i = 0; i < NF; i++) {
        rf_frf_dofs(w, freqs[i], ref + i * n * 2);
        if (memcmp(ref + i * n * 2, xf + i * n * 2, n * 2 * sizeof ref[0])) same = 0;
    }
    CHECK(same);
    rf_frf_free(w);
}

/* Splitting a batch anywhere gives bit-identical results. */
static void test_position_independent(void)
{
    rf_model m = random_model(RF_FULL);
    rf_system s;
    rf_frf *w;
    static double complex part[NF * RF_MAX_DOF * RF_MAX_WHEEL];
    size_t nc, at[] = {1, 7, 33, 100, 1001}, k, i0;
    int same = 1;
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    nc = s.n * s.nw;
    w = rf_frf_alloc(&s);
    log_grid(0.01, 1000);
    rf_frf_batch(w, freqs, NF, xf, NULL);
    for (k = 0; k < sizeof at / sizeof at[0]; k++) {
        for (i0 = 0; i0 < NF; i0 += at[k]) {
            size_t cnt = NF - i0 < at[k] ? NF - i0 : at[k];
            rf_frf_batch(w, freqs + i0, cnt, part + i0 * nc, NULL);
        }
        if (memcmp(part, xf, NF * nc * sizeof xf[0])) same = 0;
    }
    CHECK(same);
    rf_frf_free(w);
}

static void test_invalid(void)
{
    rf_model m = random_model(RF_HALF);
    rf_system s;
    rf_frf *w;
    rf_input in;
    rf_output o;
    double f[2] = {1.0, NAN};
    double complex x[2 * 4 * 2];
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    w = rf_frf_alloc(&s);
    rf_system_input(&s, "f", 0, &in);
    rf_system_output(&s, 0, &o);
    CHECK(rf_frf_batch(w, f, 2, x, NULL) == RF_EINVAL);
    f[1] = INFINITY;
    CHECK(rf_frf_batch_eval(w, &in, &o, 1, f, 2, x, NULL) == RF_EINVAL);
    f[1] = 2.0;
    CHECK(rf_frf_batch(w, NULL, 2, x, NULL) == RF_EINVAL);
    CHECK(rf_frf_batch(w, f, 2, NULL, NULL) == RF_EINVAL);
    CHECK(rf_frf_batch(NULL, f, 2, x, NULL) == RF_EINVAL);
    CHECK(rf_frf_batch(w, f, 0, NULL, NULL) == RF_OK);
    CHECK(rf_frf_batch_eval(w, NULL, &o, 1, f, 2, x, NULL) == RF_EINVAL);
    CHECK(rf_frf_batch_eval(w, &in, NULL, 1, f, 2, x, NULL) == RF_EINVAL);
    in.force_dof = (int)s.n;
    CHECK(rf_frf_batch_eval(w, &in, &o, 1, f, 2, x, NULL) == RF_EINVAL);
    in.force_dof = 1;
    CHECK(rf_frf_batch_eval(w, &in, &o, 1, f, 2, x, NULL) == RF_OK);
    rf_frf_free(w);
}

int main(void)
{
    test_random_vehicles();
    test_undamped();
    test_no_structure();
    test_position_independent();
    test_invalid();
    return check_summary();
}
