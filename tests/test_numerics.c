/* Numerics that never lie (issue 6): exact resonances, near-singular solves,
 * stiff tires on light wheels, grids from 1e-4 to 1e4 Hz. Every value is
 * either right (against a long-double reference written here, independent
 * of the library's formulation) or an explicit NaN/Inf with a non-OK status.
 * On failure a gnuplot-ready test_numerics.dat is left behind. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "check.h"
#include "scratch.h"
#include "vehicle.h"
#include "ridefrf/closed.h"
#include "ridefrf/frf.h"
#include "ridefrf/model.h"
#include "ridefrf/system.h"

#define TWO_PI_L 6.283185307179586476925286766559L

typedef long double complex ldc;

static FILE *dat;   /* failures, for gnuplot: f_hz got_re got_im want_re want_im */



static rf_model half(void)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_HALF;
    set_key(&m, RF_K_MS, 1162.5); set_key(&m, RF_K_IY, 1718.3); set_key(&m, RF_K_A, 1.015);
    set_key(&m, RF_K_B, 1.895); set_key(&m, RF_K_MUF, 36.7); set_key(&m, RF_K_MUR, 33.1);
    set_key(&m, RF_K_KSF, 21385); set_key(&m, RF_K_KSR, 18740); set_key(&m, RF_K_CSF, 1385);
    set_key(&m, RF_K_CSR, 1215); set_key(&m, RF_K_KTF, 185350); set_key(&m, RF_K_KTR, 185350);
    set_key(&m, RF_K_CTF, 45); set_key(&m, RF_K_CTR, 0);
    return m;
}

static rf_model full(void)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_FULL;
    set_key(&m, RF_K_MS, 1385.4); set_key(&m, RF_K_IX, 462.7); set_key(&m, RF_K_IY, 2143.9);
    set_key(&m, RF_K_A, 1.21); set_key(&m, RF_K_B, 1.49); set_key(&m, RF_K_TF, 1.55);
    set_key(&m, RF_K_TR, 1.53); set_key(&m, RF_K_MUF, 41.5); set_key(&m, RF_K_MUR, 38.2);
    set_key(&m, RF_K_KSF, 28150); set_key(&m, RF_K_KSR, 24385); set_key(&m, RF_K_CSF, 1730);
    set_key(&m, RF_K_CSR, 1490); set_key(&m, RF_K_KTF, 201350); set_key(&m, RF_K_KTR, 198720);
    set_key(&m, RF_K_CTF, 95); set_key(&m, RF_K_CTR, 80);
    set_key(&m, RF_K_KARBF, 15230); set_key(&m, RF_K_KARBR, 8120);
    return m;
}

/* ---- long-double references ------------------------------------------------ */

/* Quarter car, closed form expanded so that nothing cancels at low frequency:
 *   D = ms mu s⁴ + s²(ms (B + Q) + mu B) + B Q,   B = cs s + ks, Q = ct s + kt
 *   zs = B Q / D,  zu = (ms s² + B) Q / D,
 *   travel = zs − zu = −ms s² Q / D,
 *   tire   = Q (1 − zu) = Q s² (ms mu s² + (ms + mu) B) / D. */
typedef struct { ldc zs, zu, travel, tire; } qref;

static qref quarter_ref(const rf_model *m, double f_hz)
{
    long double ms = m->v[RF_K_MS], mu = m->v[RF_K_MU], ks = m->v[RF_K_KS];
    long double cs = m->v[RF_K_CS], kt = m->v[RF_K_KT], ct = m->v[RF_K_CT];
    ldc s = (ldc)(TWO_PI_L * (long double)f_hz) * I, s2 = s * s;
    ldc b = cs * s + ks, q = ct * s + kt;
    ldc d = ms * mu * s2 * s2 + s2 * (ms * (b + q) + mu * b) + b * q;
    qref r;
    r.zs = b * q / d;
    r.zu = (ms * s2 + b) * q / d;
    r.travel = -ms * s2 * q / d;
    r.tire = q * s2 * (ms * mu * s2 + (ms + mu) * b) / d;
    return r;
}

/* General system, road input (unit road under the active wheels, delayed):
 * Gaussian elimination with partial pivoting in long double complex of
 *     (K − ω²M + jωC) x = (Kr + jωCr) u,
 * solved directly and, for ξ = x − x0 with x0 = K⁻¹ Kr u, in relative
 * coordinates (no cancellation at low frequency), then the output in long
 * double from whichever form cancels less. */
static void ld_solve(size_t n, ldc *a, ldc *b)
{
    size_t i, j, k, p;
    for (k = 0; k < n; k++) {
        p = k;
        for (i = k + 1; i < n; i++)
            if (cabsl(a[i * n + k]) > cabsl(a[p * n + k])) p = i;
        if (p != k) {
            for (j = 0; j < n; j++) {
                ldc t = a[k * n + j]; a[k * n + j] = a[p * n + j]; a[p * n + j] = t;
            }
            { ldc t = b[k]; b[k] = b[p]; b[p] = t; }
        }
        for (i = k + 1; i < n; i++) {
            ldc l = a[i * n + k] / a[k * n + k];
            for (j = k; j < n; j++) a[i * n + j] -= l * a[k * n + j];
            b[i] -= l * b[k];
        }
    }
    for (k = n; k-- > 0;) {
        for (j = k + 1; j < n; j++) b[k] -= a[k * n + j] * b[j];
        b[k] /= a[k * n + k];
    }
}

static ldc system_ref(const rf_system *s, const rf_input *in, const rf_output *o, double f_hz)
{
    size_t n = s->n, nw = s->nw, i, j, q;
    long double om = TWO_PI_L * (long double)f_hz, td = 0, tr = 0;
    ldc a[RF_MAX_DOF * RF_MAX_DOF], x0[RF_MAX_DOF], xi[RF_MAX_DOF], x[RF_MAX_DOF];
    ldc u[RF_MAX_WHEEL] = {0}, yd = 0, yr = 0, sk = 0, sc = 0, t;
    for (q = 0; q < nw; q++)
        if (in->active[q]) u[q] = cexpl(-(ldc)I * om * (long double)in->delay_s[q]);
    for (i = 0; i < n; i++) {   /* static x0 = K⁻¹ Kr u */
        x0[i] = 0;
        for (q = 0; q < nw; q++) x0[i] += (long double)s->kr[i * nw + q] * u[q];
        for (j = 0; j < n; j++) a[i * n + j] = s->k[i * n + j];
    }
    ld_solve(n, a, x0);
    for (i = 0; i < n; i++) {   /* A ξ = ω² M x0 + jω (Cr u − C x0);  A x = (Kr + jωCr) u */
        xi[i] = 0;
        x[i] = 0;
        for (q = 0; q < nw; q++) {
            xi[i] += (ldc)I * om * (long double)s->cr[i * nw + q] * u[q];
            x[i] += ((long double)s->kr[i * nw + q] + (ldc)I * om * (long double)s->cr[i * nw + q]) * u[q];
        }
        for (j = 0; j < n; j++) {
            xi[i] += (om * om * (long double)s->m[i * n + j] -
                      (ldc)I * om * (long double)s->c[i * n + j]) * x0[j];
        }
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            a[i * n + j] = (long double)s->k[i * n + j] - om * om * (long double)s->m[i * n + j] +
                           (ldc)I * om * (long double)s->c[i * n + j];
    {
        ldc a2[RF_MAX_DOF * RF_MAX_DOF];
        memcpy(a2, a, sizeof a2);
        ld_solve(n, a, xi);
        ld_solve(n, a2, x);
    }
    /* direct form y = (ck + jω cc)·x + (dk + jω dc)·u, and relative form
     * with the static part summed first (exactly 0 for travel and tire
     * force on determinate suspensions); the one whose terms are smaller
     * cancels less and is taken */
    for (i = 0; i < n; i++) {
        ldc c = (long double)o->ck[i] + (ldc)I * om * (long double)o->cc[i];
        t = c * xi[i]; yr += t; tr += cabsl(t);
        t = c * x[i]; yd += t; td += cabsl(t);
    }
    /* static gains per wheel; the system's K and C were assembled in double,
     * a perturbation of the model within eps, so a gain below 1e-11 of its
     * terms is the model's exact zero (determinate load path) blurred */
    for (q = 0; q < nw; q++) {
        ldc d = (long double)o->dk[q] + (ldc)I * om * (long double)o->dc[q];
        long double gk = o->dk[q], gc = o->dc[q], tk = fabsl(gk), tc = fabsl(gc), r1[RF_MAX_DOF];
        ldc a1[RF_MAX_DOF * RF_MAX_DOF], b1[RF_MAX_DOF];
        for (i = 0; i < n * n; i++) a1[i] = s->k[i];
        for (i = 0; i < n; i++) b1[i] = s->kr[i * nw + q];
        ld_solve(n, a1, b1);
        for (i = 0; i < n; i++) {
            r1[i] = creall(b1[i]);
            gk += (long double)o->ck[i] * r1[i]; tk += fabsl((long double)o->ck[i] * r1[i]);
            gc += (long double)o->cc[i] * r1[i]; tc += fabsl((long double)o->cc[i] * r1[i]);
        }
        if (fabsl(gk) <= 1e-11L * tk) gk = 0;
        if (fabsl(gc) <= 1e-11L * tc) gc = 0;
        sk += gk * u[q];
        sc += gc * u[q];
        t = d * u[q]; yd += t; td += cabsl(t);
    }
    t = sk + (ldc)I * om * sc;
    yr += t;
    tr += cabsl(t);
    yd = tr < td ? yr : yd;
    for (i = 0; i < (size_t)o->deriv; i++) yd *= (ldc)I * om;
    return yd;
}

/* ---- checks ------------------------------------------------------------------ */

/* |got − want| <= rel·|want| + abs */
static int close_ca(double complex got, ldc want, double rel, long double abs_tol, double f_hz,
                    const char *what)
{
    long double e = cabsl((ldc)got - want), w = cabsl(want);
    int ok = isfinite(creal(got)) && isfinite(cimag(got)) && e <= rel * w + abs_tol;
    if (!check_true(ok, what, __FILE__, __LINE__)) {
        fprintf(stderr, "  f = %.17g Hz: got %.17g%+.17gi want %.17Lg%+.17Lgi (rel %.3Lg)\n",
                f_hz, creal(got), cimag(got), creall(want), cimagl(want), w > 0 ? e / w : e);
        if (!dat) {
            dat = scratch_dump("test_numerics");
            if (dat) fprintf(dat, "# f_hz got_re got_im want_re want_im  (%s)\n", what);
        }
        if (dat)
            fprintf(dat, "%.17g %.17g %.17g %.17Lg %.17Lg\n", f_hz, creal(got), cimag(got),
                    creall(want), cimagl(want));
    }
    return ok;
}

static int close_c(double complex got, ldc want, double rel, double f_hz, const char *what)
{
    return close_ca(got, want, rel, 0, f_hz, what);
}

/* Quarter car over log:f0:f1:n through rf_frf_eval and the batch path,
 * every output against the long-double closed form. */
static void quarter_grid(const rf_model *m, double f0, double f1, size_t n, double rel,
                         const char *label)
{
    static const char *names[] = {"zs", "zu", "zs_acc", "zu_acc", "travel", "tire_force"};
    enum { NO = 6, NMAX = 2048 };
    static double f[NMAX];
    static double complex hb[NMAX * NO];
    static rf_status stb[NMAX];
    rf_system s;
    rf_input in;
    rf_output o[NO];
    rf_frf *w;
    size_t i, j, bad = 0;
    CHECK(rf_system_assemble(m, &s) == RF_OK);
    CHECK(rf_system_input(&s, "road", 0, &in) == RF_OK);
    for (j = 0; j < NO; j++) CHECK(rf_system_output_find(&s, names[j], &o[j]) == RF_OK);
    w = rf_frf_alloc(&s);
    CHECK(w != NULL);
    if (!w || n > NMAX) return;
    for (i = 0; i < n; i++) f[i] = f0 * pow(f1 / f0, (double)i / (double)(n - 1));
    rf_frf_batch_eval(w, &in, o, NO, f, n, hb, stb);
    for (i = 0; i < n; i++) {
        double complex h[NO];
        qref r = quarter_ref(m, f[i]);
        long double om2 = -(TWO_PI_L * f[i]) * (TWO_PI_L * f[i]);
        ldc want[NO];
        rf_status st = rf_frf_eval(w, &in, o, NO, f[i], h);
        want[0] = r.zs; want[1] = r.zu; want[2] = om2 * r.zs; want[3] = om2 * r.zu;
        want[4] = r.travel; want[5] = r.tire;
        if (st != RF_OK || stb[i] != RF_OK) {
            bad++;
            continue;
        }
        for (j = 0; j < NO; j++) {
            char what[256];
            snprintf(what, sizeof what, "%s %s (rf_frf_eval)", label, names[j]);
            close_c(h[j], want[j], rel, f[i], what);
            snprintf(what, sizeof what, "%s %s (batch)", label, names[j]);
            close_c(hb[i * NO + j], want[j], rel, f[i], what);
        }
    }
    CHECK(bad == 0);
    rf_frf_free(w);
}

/* Half and full car, road and single-wheel inputs, every output on a grid
 * from 1e-4 to 1e4 Hz against the long-double reference. */
static void system_grid(const rf_model *m, const char *input, double speed, double rel,
                        const char *label)
{
    enum { NMAX_OUT = 2 * RF_MAX_DOF + 2 * RF_MAX_WHEEL, NF = 161 };
    static double f[NF];
    static double complex hb[NF * NMAX_OUT];
    static rf_status stb[NF];
    rf_system s;
    rf_input in;
    rf_output o[NMAX_OUT];
    rf_frf *w;
    size_t i, j, no;
    CHECK(rf_system_assemble(m, &s) == RF_OK);
    CHECK(rf_system_input(&s, input, speed, &in) == RF_OK);
    no = rf_system_output_count(&s);
    for (j = 0; j < no; j++) rf_system_output(&s, j, &o[j]);
    w = rf_frf_alloc(&s);
    CHECK(w != NULL);
    if (!w) return;
    for (i = 0; i < NF; i++) f[i] = 1e-4 * pow(1e8, (double)i / (double)(NF - 1));
    rf_frf_batch_eval(w, &in, o, no, f, NF, hb, stb);
    for (i = 0; i < NF; i++) {
        double complex h[NMAX_OUT];
        rf_status st = rf_frf_eval(w, &in, o, no, f[i], h);
        ldc want[NMAX_OUT];
        long double dofscale[3] = {0, 0, 0};
        CHECK(st == RF_OK && stb[i] == RF_OK);
        for (j = 0; j < no; j++) {
            want[j] = system_ref(&s, &in, &o[j], f[i]);
            if (j < 2 * s.n && cabsl(want[j]) > dofscale[o[j].deriv])
                dofscale[o[j].deriv] = cabsl(want[j]);
        }
        for (j = 0; j < no; j++) {
            char what[256];
            /* DOFs that are zero by symmetry (roll on a symmetric road):
             * rounding level of the largest DOF response */
            long double abs_tol = j < 2 * s.n ? 1e-14L * dofscale[o[j].deriv] : 0;
            snprintf(what, sizeof what, "%.40s input %.16s: %.24s (rf_frf_eval)", label, input, o[j].name);
            close_ca(h[j], want[j], rel, abs_tol, f[i], what);
            snprintf(what, sizeof what, "%.40s input %.16s: %.24s (batch)", label, input, o[j].name);
            close_ca(hb[i * no + j], want[j], rel, abs_tol, f[i], what);
        }
    }
    rf_frf_free(w);
}

/* Two decoupled undamped oscillators, m = 1, k = ω*ω computed in double so
 * that K − ω²M is exactly singular at f: the solve must say so, with NaN,
 * and never return a finite number; a hair off the pole it is a huge but
 * right value, flagged ill-conditioned when digits are lost. */
static void exact_resonance(void)
{
    const double f = 2.385, om = 6.28318530717958647692 * f;
    rf_system s;
    rf_input in;
    rf_output o[2];
    rf_frf *w;
    double complex h[2], hb[3 * 2];
    double fb[3];
    rf_status st, stb[3];
    memset(&s, 0, sizeof s);
    s.n = 2;
    s.nw = 1;
    s.m[0] = s.m[3] = 1.0;
    s.k[0] = om * om;   /* pole exactly at f in floating point */
    s.k[3] = 4.0 * om * om;
    strcpy(s.dof[0], "a");
    strcpy(s.dof[1], "b");
    strcpy(s.wheel[0], "road");
    s.kr[0] = 1.0;   /* unit force on DOF a from the "road" */
    CHECK(rf_system_input(&s, "force:a", 0, &in) == RF_OK);
    CHECK(rf_system_output_find(&s, "a", &o[0]) == RF_OK);
    CHECK(rf_system_output_find(&s, "b", &o[1]) == RF_OK);
    w = rf_frf_alloc(&s);
    CHECK(w != NULL);
    if (!w) return;
    st = rf_frf_eval(w, &in, o, 2, f, h);
    CHECK(st == RF_ESINGULAR);
    CHECK(isnan(creal(h[0])) || isinf(creal(h[0])) || isinf(cimag(h[0])));
    CHECK(!isfinite(creal(h[1])) || !isfinite(cimag(h[1])));   /* no silent number */
    CHECK(rf_frf_rcond(w) == 0.0);
    /* the batch path agrees: NaN and RF_ESINGULAR at the pole */
    fb[0] = 0.5 * f; fb[1] = f; fb[2] = 3.0 * f;
    CHECK(rf_frf_batch_eval(w, &in, o, 2, fb, 3, hb, stb) == RF_ESINGULAR);
    CHECK(stb[0] == RF_OK && stb[1] == RF_ESINGULAR && stb[2] == RF_OK);
    CHECK(!isfinite(creal(hb[2])) || !isfinite(cimag(hb[2])));
    CHECK_CLOSE(creal(hb[0]), 1.0 / (om * om - (0.5 * om) * (0.5 * om)), 0, 1e-14);
    CHECK_CLOSE(creal(hb[4]), 1.0 / (om * om - (3.0 * om) * (3.0 * om)), 0, 1e-14);
    /* rf_frf_dofs on the road input: NaN there too */
    {
        double complex x[2];
        CHECK(rf_frf_dofs(w, f, x) == RF_ESINGULAR);
        CHECK(isnan(creal(x[0])) && isnan(creal(x[1])));
    }
    rf_frf_free(w);

    /* near-singular: the pole 1e-14 relative away; 1/(k − ω²) is still
     * computed to a few digits but the status must say digits were lost */
    s.k[0] = om * om * (1.0 + 1e-14);
    w = rf_frf_alloc(&s);
    CHECK(w != NULL);
    if (!w) return;
    st = rf_frf_eval(w, &in, o, 2, f, h);
    CHECK(st == RF_EILLCOND);
    CHECK(rf_frf_rcond(w) < 1e-12 && rf_frf_rcond(w) > 0);
    {
        long double omf = (long double)om, kk = (long double)s.k[0];
        long double want = 1.0L / (kk - omf * omf);
        /* flagged: only ~eps/rcond = 1e-2 of it is right (ω² rounded) */
        CHECK_CLOSE(creal(h[0]), (double)want, 0, 0.05);
    }
    CHECK(rf_frf_batch_eval(w, &in, o, 2, fb, 3, hb, stb) == RF_EILLCOND);
    CHECK(stb[1] == RF_EILLCOND);
    rf_frf_free(w);
}

/* An undamped quarter car at its (inexact) resonances: values may be huge
 * but must be finite and right, or flagged; never a finite wrong number. */
static void undamped_quarter(void)
{
    rf_model m = quarter_car(329, 31, 23622, 0, 212108, 0);
    rf_system s;
    rf_input in;
    rf_output o;
    rf_frf *w;
    double kk, f_body, f_hop, b, c;
    int k;
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    CHECK(rf_system_input(&s, "road", 0, &in) == RF_OK);
    CHECK(rf_system_output_find(&s, "zs", &o) == RF_OK);
    /* ω² roots of ms mu λ² − (ms (ks + kt) + mu ks) λ + ks kt = 0 */
    kk = 329.0 * 31.0;
    b = 329.0 * (23622.0 + 212108.0) + 31.0 * 23622.0;
    c = 23622.0 * 212108.0;
    f_body = sqrt((2 * c / (b + sqrt(b * b - 4 * kk * c)))) / 6.28318530717958647692;
    f_hop = sqrt((b + sqrt(b * b - 4 * kk * c)) / (2 * kk)) / 6.28318530717958647692;
    w = rf_frf_alloc(&s);
    if (!w) { CHECK(0); return; }
    for (k = -3; k <= 3; k++) {
        double fr[2] = {f_body, f_hop};
        int r;
        for (r = 0; r < 2; r++) {
            double ff = fr[r] * (1.0 + k * DBL_EPSILON);
            double complex h;
            rf_status st = rf_frf_eval(w, &in, &o, 1, ff, &h);
            qref ref = quarter_ref(&m, ff);
            if (st == RF_OK) {
                close_c(h, ref.zs, 1e-6, ff, "undamped quarter zs at resonance (RF_OK)");
            } else {
                CHECK(st == RF_EILLCOND || st == RF_ESINGULAR);
                if (st == RF_ESINGULAR) CHECK(!isfinite(creal(h)) || !isfinite(cimag(h)));
                else CHECK(isfinite(cabs(h)) == 0 || cabs(h) > 1e6);
            }
        }
    }
    rf_frf_free(w);
}

int main(void)
{
    /* the RMIT quarter car and a stiff tire on a 1 kg wheel, 1e-4 to 1e4 Hz */
    rf_model q = quarter_car(329, 31, 23622, 2000, 212108, 207);
    rf_model stiff = quarter_car(300, 1, 20000, 1500, 1e9, 0);
    rf_model stiff_ct = quarter_car(300, 1, 20000, 1500, 1e9, 50);
    quarter_grid(&q, 1e-4, 1e4, 1601, 1e-9, "rmit quarter");
    quarter_grid(&stiff, 1e-4, 1e4, 1601, 1e-9, "kt = 1e9, mu = 1");
    quarter_grid(&stiff_ct, 1e-4, 1e4, 1601, 1e-9, "kt = 1e9, mu = 1, ct = 50");
    /* the lowest frequencies on their own: cancellation in u − zu and zs − zu */
    quarter_grid(&q, 1e-6, 1e-3, 64, 1e-9, "rmit quarter, 1e-6..1e-3 Hz");
    {
        rf_model h = half(), f = full();
        system_grid(&h, "road", 7.5, 1e-9, "half");
        system_grid(&h, "f", 0, 1e-9, "half");
        system_grid(&f, "road", 12.5, 1e-8, "full");   /* Σ of per-wheel warp gains cancels */
        system_grid(&f, "rl", 0, 1e-9, "full");
    }
    exact_resonance();
    undamped_quarter();
    if (dat) fclose(dat);
    return check_summary();
}
