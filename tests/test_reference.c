/* An independent reference implementation (test oracle) of the ride models.
 *
 * Written from doc/interface.md and the public headers only — no use
 * of rf_system's matrices, no code shared with src/.  Newton's second law is
 * written out body by body in the frequency domain; the dynamic matrix is read
 * off those force balances by linearity and solved with our own Gaussian
 * elimination with complete pivoting in long double complex.
 *
 * Derivation (doc/interface.md §2.5, geometry and signs).  Harmonic motion x(t) =
 * Re(X e^{jωt}), s = jω, so x' -> sX, x'' -> s²X.
 *
 *   corner c at longitudinal offset x_c (front +a, rear −b) and lateral
 *   offset y_c (left +t/2, right −t/2);
 *   body point        B_c = z + x_c·pitch + y_c·roll
 *                     (quarter car: B = zs; half car: no roll term)
 *   suspension travel δ_c = B_c − zu_c            (positive = extension)
 *   suspension force  S_c = (ks_c + s·cs_c)·δ_c   (+ anti-roll bar, below)
 *                     S_c > 0 pulls the body down and the wheel up.
 *   anti-roll bar (full car, per axle): A = karb·(δ_L − δ_R) is added to S_L
 *                     and subtracted from S_R.  With δ_L > δ_R the left side
 *                     is pulled shut and the right pushed open: the bar
 *                     pushes the two sides toward equal travel.
 *   tire force        T_c = (kt_c + s·ct_c)·(U_c − zu_c)   (U_c: road, > 0 when
 *                     the tire is compressed), pushes the wheel up.
 *
 *   body bounce   ms·s²·z     = Σ_c (−S_c)            + F_z
 *   body pitch    iy·s²·pitch = Σ_c x_c·(−S_c)        + F_pitch
 *   body roll     ix·s²·roll  = Σ_c y_c·(−S_c)        + F_roll
 *   wheel c       mu_c·s²·zu_c = S_c + T_c            + F_zu_c
 *
 * (the moment of a vertical force f at (x, y) about the CG is x·f in pitch
 * and y·f in roll, consistent with B_c's sign convention by virtual work).
 * Writing R(X; U, F) = inertia − forces, the equations are R = 0, linear in
 * X, U, F: D(s)·X = −R(0; U, F) with column j of D(s) = R(e_j; 0, 0).
 *
 * Outputs (doc/interface.md §3.1): the DOFs, X_acc = −ω²X, travel_C = δ_C (geometric,
 * the bar adds no term), tire_force_C = T_C.  Inputs (§2.1): each wheel alone
 * (U = unit at that wheel), `road` (front wheels 1, rear wheels
 * exp(−jω(a+b)/V), left = right), and `force:X` (unit force/moment on DOF X,
 * U = 0).
 *
 * Modes (§2.2): the 2n roots of det P(λ) = 0, P(λ) = K + λC + λ²M, found by
 * the Aberth–Ehrlich simultaneous iteration driven by the logarithmic
 * derivative (det P)'/det P = tr(P⁻¹ P'), P' = C + 2λM, with P⁻¹P' from the
 * same elimination — no characteristic polynomial coefficients, no
 * eigensolver.  M, C, K are read off R at s = 0, ±1. */
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include "core/cmplx.h"   /* CMPLX under clang */

#include "check.h"
#include "ridefrf/closed.h"
#include "ridefrf/frf.h"
#include "ridefrf/modal.h"
#include "ridefrf/model.h"
#include "ridefrf/system.h"

typedef long double complex lcx;

#define NX 7      /* most DOFs (full car) */
#define NC 4      /* most corners */
#define NOUT (2 * NX + 2 * NC)
#define NIN (NC + 1 + NX)
#define PI_L 3.141592653589793238462643383279502884L
#define PI_D 3.14159265358979323846

/* Tolerances of the comparisons. */
#define FRF_REL 1e-8      /* complex relative error of every FRF value */
#define FRF_ABS 1e-12     /* ... plus this times the response's own scale */
#define CLOSED_REL 1e-10
#define MODE_REL 1e-8

/* ------------------------------------------------------------------ */
/* The vehicle as the oracle sees it: model-file parameters per corner.  */

typedef struct {
    rf_model_kind kind;
    int nb, nc, n;               /* body DOFs, corners (wheels), all DOFs */
    long double ms, ix, iy, a, b;
    long double x[NC], y[NC];    /* corner offsets from the CG */
    long double mu[NC], ks[NC], cs[NC], kt[NC], ct[NC];
    long double karb[2];         /* front, rear anti-roll bar (full car) */
    char dof[NX][16];            /* DOF names, in the order of doc/interface.md §2 */
    char wheel[NC][8];           /* input name of each corner */
    char sfx[NC][8];             /* output suffix of each corner */
} veh;

/* A key's value with the default (0) of doc/interface.md §2 for absent optional keys. */
static long double key(const rf_model *m, rf_key k)
{
    return m->set[k] ? (long double)m->v[k] : 0.0L;
}

static void veh_from_model(const rf_model *m, veh *v)
{
    static const char *qd[] = {"zs", "zu"};
    static const char *hd[] = {"z", "pitch", "zu_f", "zu_r"};
    static const char *fd[] = {"z", "pitch", "roll", "zu_fl", "zu_fr",
                               "zu_rl", "zu_rr"};
    static const char *hc[] = {"f", "r"};
    static const char *fc[] = {"fl", "fr", "rl", "rr"};
    int c;
    memset(v, 0, sizeof *v);
    v->kind = m->kind;
    v->ms = key(m, RF_K_MS);
    if (m->kind == RF_QUARTER) {
        v->nb = 1; v->nc = 1;
        for (c = 0; c < 2; c++) strcpy(v->dof[c], qd[c]);
        strcpy(v->wheel[0], "road");
        strcpy(v->sfx[0], "");
        v->mu[0] = key(m, RF_K_MU); v->ks[0] = key(m, RF_K_KS);
        v->cs[0] = key(m, RF_K_CS); v->kt[0] = key(m, RF_K_KT);
        v->ct[0] = key(m, RF_K_CT);
    } else {
        int full = m->kind == RF_FULL;
        v->nb = full ? 3 : 2;
        v->nc = full ? 4 : 2;
        v->iy = key(m, RF_K_IY);
        v->ix = full ? key(m, RF_K_IX) : 0;
        v->a = key(m, RF_K_A);
        v->b = key(m, RF_K_B);
        for (c = 0; c < v->nb + v->nc; c++)
            strcpy(v->dof[c], full ? fd[c] : hd[c]);
        for (c = 0; c < v->nc; c++) {
            int front = full ? c < 2 : c == 0;
            int left = full && (c == 0 || c == 2);
            long double t = full ? key(m, front ? RF_K_TF : RF_K_TR) : 0;
            strcpy(v->wheel[c], full ? fc[c] : hc[c]);
            snprintf(v->sfx[c], sizeof v->sfx[c], "_%s", full ? fc[c] : hc[c]);
            v->x[c] = front ? v->a : -v->b;
            v->y[c] = full ? (left ? t / 2 : -t / 2) : 0;
            v->mu[c] = key(m, front ? RF_K_MUF : RF_K_MUR);
            v->ks[c] = key(m, front ? RF_K_KSF : RF_K_KSR);
            v->cs[c] = key(m, front ? RF_K_CSF : RF_K_CSR);
            v->kt[c] = key(m, front ? RF_K_KTF : RF_K_KTR);
            v->ct[c] = key(m, front ? RF_K_CTF : RF_K_CTR);
        }
        if (full) {
            v->karb[0] = key(m, RF_K_KARBF);
            v->karb[1] = key(m, RF_K_KARBR);
        }
    }
    v->n = v->nb + v->nc;
}

/* Body point above corner c. */
static lcx body_point(const veh *v, const lcx *X, int c)
{
    lcx b = X[0];
    if (v->nb > 1) b += v->x[c] * X[1];
    if (v->nb > 2) b += v->y[c] * X[2];
    return b;
}

/* Residual of Newton's equations, R = (mass · acceleration) − (forces),
 * for displacement amplitudes X, road amplitudes U and applied forces F. */
static void newton_residual(const veh *v, lcx s, const lcx *X, const lcx *U,
                            const lcx *F, lcx *R)
{
    lcx trav[NC], S[NC], T[NC], fz = 0, mp = 0, mr = 0;
    int c, nb = v->nb;
    for (c = 0; c < v->nc; c++) {
        trav[c] = body_point(v, X, c) - X[nb + c];
        S[c] = (v->ks[c] + s * v->cs[c]) * trav[c];
        T[c] = (v->kt[c] + s * v->ct[c]) * (U[c] - X[nb + c]);
    }
    if (v->kind == RF_FULL) {               /* corners fl, fr | rl, rr */
        lcx af = v->karb[0] * (trav[0] - trav[1]);
        lcx ar = v->karb[1] * (trav[2] - trav[3]);
        S[0] += af; S[1] -= af;
        S[2] += ar; S[3] -= ar;
    }
    for (c = 0; c < v->nc; c++) {           /* forces and moments on the body */
        fz += -S[c];
        mp += v->x[c] * -S[c];
        mr += v->y[c] * -S[c];
    }
    R[0] = v->ms * s * s * X[0] - fz - F[0];
    if (nb > 1) R[1] = v->iy * s * s * X[1] - mp - F[1];
    if (nb > 2) R[2] = v->ix * s * s * X[2] - mr - F[2];
    for (c = 0; c < v->nc; c++)             /* each wheel */
        R[nb + c] = v->mu[c] * s * s * X[nb + c] - S[c] - T[c] - F[nb + c];
}

/* D(s) (column j = R(e_j; 0, 0)) and, if U, F given, rhs = −R(0; U, F). */
static void dynamic_system(const veh *v, lcx s, const lcx *U, const lcx *F,
                           lcx D[NX][NX], lcx *rhs)
{
    lcx e[NX], R[NX], zu[NC] = {0}, zf[NX] = {0};
    int i, j;
    for (j = 0; j < v->n; j++) {
        memset(e, 0, sizeof e);
        e[j] = 1;
        newton_residual(v, s, e, zu, zf, R);
        for (i = 0; i < v->n; i++) D[i][j] = R[i];
    }
    if (rhs) {
        memset(e, 0, sizeof e);
        newton_residual(v, s, e, U ? U : zu, F ? F : zf, R);
        for (i = 0; i < v->n; i++) rhs[i] = -R[i];
    }
}

/* Solve A·X = B (B n-by-nrhs, overwritten with X) by Gaussian elimination
 * with complete pivoting; A is destroyed.  Returns min|pivot| / max|pivot|
 * (0 when a pivot is exactly zero: X is then not computed). */
static long double gauss_solve(int n, lcx A[NX][NX], int nrhs, lcx B[NX][NX])
{
    int perm[NX], i, j, k, r;
    long double pmax = 0, pmin = INFINITY;
    lcx Y[NX][NX];
    for (i = 0; i < n; i++) perm[i] = i;
    for (k = 0; k < n; k++) {
        int p = k, q = k;
        long double big = -1;
        for (i = k; i < n; i++)
            for (j = k; j < n; j++)
                if (cabsl(A[i][j]) > big) { big = cabsl(A[i][j]); p = i; q = j; }
        if (big == 0) return 0;
        if (big > pmax) pmax = big;
        if (big < pmin) pmin = big;
        if (p != k) {
            for (j = 0; j < n; j++) { lcx t = A[k][j]; A[k][j] = A[p][j]; A[p][j] = t; }
            for (r = 0; r < nrhs; r++) { lcx t = B[k][r]; B[k][r] = B[p][r]; B[p][r] = t; }
        }
        if (q != k) {
            for (i = 0; i < n; i++) { lcx t = A[i][k]; A[i][k] = A[i][q]; A[i][q] = t; }
            { int t = perm[k]; perm[k] = perm[q]; perm[q] = t; }
        }
        for (i = k + 1; i < n; i++) {
            lcx l = A[i][k] / A[k][k];
            A[i][k] = 0;
            for (j = k + 1; j < n; j++) A[i][j] -= l * A[k][j];
            for (r = 0; r < nrhs; r++) B[i][r] -= l * B[k][r];
        }
    }
    for (r = 0; r < nrhs; r++)
        for (k = n - 1; k >= 0; k--) {
            lcx t = B[k][r];
            for (j = k + 1; j < n; j++) t -= A[k][j] * Y[j][r];
            Y[k][r] = t / A[k][k];
        }
    for (k = 0; k < n; k++)
        for (r = 0; r < nrhs; r++) B[perm[k]][r] = Y[k][r];
    return pmin / pmax;
}

/* ------------------------------------------------------------------ */
/* Oracle frequency response.                                          */

typedef struct {
    char name[RF_NAME_MAX];
    int force_dof;          /* >= 0: unit force on that DOF */
    int wheel;              /* >= 0: that wheel alone */
    int road;               /* the road under every wheel, rear delayed */
} excitation;

static int oracle_inputs(const veh *v, excitation *in)
{
    int c, k = 0;
    for (c = 0; c < v->nc; c++) {            /* quarter: its wheel is "road" */
        memset(&in[k], 0, sizeof in[k]);
        strcpy(in[k].name, v->wheel[c]);
        in[k].force_dof = -1; in[k].wheel = c; in[k].road = v->nc == 1;
        k++;
    }
    if (v->nc > 1) {
        memset(&in[k], 0, sizeof in[k]);
        strcpy(in[k].name, "road");
        in[k].force_dof = -1; in[k].wheel = -1; in[k].road = 1;
        k++;
    }
    for (c = 0; c < v->n; c++) {
        memset(&in[k], 0, sizeof in[k]);
        snprintf(in[k].name, sizeof in[k].name, "force:%s", v->dof[c]);
        in[k].force_dof = c; in[k].wheel = -1;
        k++;
    }
    return k;
}

static int oracle_output_names(const veh *v, char names[NOUT][RF_NAME_MAX])
{
    int i, k = 0;
    for (i = 0; i < v->n; i++) snprintf(names[k++], RF_NAME_MAX, "%s", v->dof[i]);
    for (i = 0; i < v->n; i++) snprintf(names[k++], RF_NAME_MAX, "%s_acc", v->dof[i]);
    for (i = 0; i < v->nc; i++) snprintf(names[k++], RF_NAME_MAX, "travel%s", v->sfx[i]);
    for (i = 0; i < v->nc; i++) snprintf(names[k++], RF_NAME_MAX, "tire_force%s", v->sfx[i]);
    return k;
}

/* Every output (in the order of doc/interface.md §3.1) for one excitation at f_hz; scale[k] is the
 * size of the response the output is built from (for the absolute floor). */
static int oracle_eval(const veh *v, const excitation *ex, double speed,
                       double f_hz, lcx *y, long double *scale)
{
    long double w = 2 * PI_L * (long double)f_hz, L = 1, big = 0;
    lcx s = CMPLXL(0, w), U[NC] = {0}, F[NX] = {0}, D[NX][NX], B[NX][NX], X[NX];
    lcx rhs[NX];
    int c, i, k = 0;
    if (ex->force_dof >= 0) F[ex->force_dof] = 1;
    else if (ex->wheel >= 0 && !ex->road) U[ex->wheel] = 1;
    else
        for (c = 0; c < v->nc; c++)
            U[c] = v->x[c] < 0 ? cexpl(-s * (v->a + v->b) / (long double)speed) : 1;
    dynamic_system(v, s, U, F, D, rhs);
    for (i = 0; i < v->n; i++) B[i][0] = rhs[i];
    if (gauss_solve(v->n, D, 1, B) == 0) return -1;
    for (i = 0; i < v->n; i++) X[i] = B[i][0];
    /* scale: largest displacement (rotations times the largest lever) */
    for (c = 0; c < v->nc; c++) {
        if (fabsl(v->x[c]) > L) L = fabsl(v->x[c]);
        if (fabsl(v->y[c]) > L) L = fabsl(v->y[c]);
        if (cabsl(U[c]) > big) big = cabsl(U[c]);
    }
    for (i = 0; i < v->n; i++) {
        long double lv = (i >= 1 && i < v->nb) ? L : 1;
        if (cabsl(X[i]) * lv > big) big = cabsl(X[i]) * lv;
    }
    for (i = 0; i < v->n; i++) {
        long double lv = (i >= 1 && i < v->nb) ? L : 1;
        y[k] = X[i]; scale[k++] = big / lv;
    }
    for (i = 0; i < v->n; i++) {
        long double lv = (i >= 1 && i < v->nb) ? L : 1;
        y[k] = -w * w * X[i]; scale[k++] = w * w * big / lv;
    }
    for (c = 0; c < v->nc; c++) {
        y[k] = body_point(v, X, c) - X[v->nb + c]; scale[k++] = big;
    }
    for (c = 0; c < v->nc; c++) {
        lcx kz = v->kt[c] + s * v->ct[c];
        y[k] = kz * (U[c] - X[v->nb + c]); scale[k++] = cabsl(kz) * big;
    }
    return k;
}

/* ------------------------------------------------------------------ */
/* Comparison bookkeeping: one check per value, the first failures      */
/* printed, worst relative error remembered per section.               */

static int printed;
static long double worst;

static void cmp(const char *ctx, double complex got, lcx want, long double scale,
                long double rel, long double absf)
{
    lcx g = CMPLXL(creal(got), cimag(got));
    long double err = cabsl(g - want), tol = rel * cabsl(want) + absf * scale;
    long double r = err / (cabsl(want) + absf * scale / rel + 1e-300L);
    if (r > worst || isnan(r)) worst = isnan(r) ? INFINITY : r;
    if (err <= tol && isfinite(creal(got)) && isfinite(cimag(got))) {
        check_passed++;
        return;
    }
    if (printed++ < 30) {
        char msg[400];
        snprintf(msg, sizeof msg,
                 "%s: got %.15g%+.15gj want %.15Lg%+.15Lgj (|err| %.3Lg, rel %.3Lg)",
                 ctx, creal(got), cimag(got), creall(want), cimagl(want), err,
                 err / cabsl(want));
        check_true(0, msg, __FILE__, __LINE__);
    } else {
        check_failed++;
    }
}

/* ------------------------------------------------------------------ */
/* Oracle modes.                                                       */

typedef struct {
    lcx lam;                 /* Im >= 0 (a real pole: its real value) */
    long double fn, fd, zeta;
} omode;

/* M, C, K from the residual: D(s) = K + sC + s²M at s = 0, +1, −1. */
static void oracle_mck(const veh *v, lcx M[NX][NX], lcx C[NX][NX], lcx K[NX][NX])
{
    lcx Dp[NX][NX], Dm[NX][NX];
    int i, j;
    dynamic_system(v, 0, NULL, NULL, K, NULL);
    dynamic_system(v, 1, NULL, NULL, Dp, NULL);
    dynamic_system(v, -1, NULL, NULL, Dm, NULL);
    for (i = 0; i < v->n; i++)
        for (j = 0; j < v->n; j++) {
            C[i][j] = (Dp[i][j] - Dm[i][j]) / 2;
            M[i][j] = (Dp[i][j] + Dm[i][j]) / 2 - K[i][j];
        }
}

static void pencil(int n, lcx M[NX][NX], lcx C[NX][NX], lcx K[NX][NX], lcx lam,
                   lcx P[NX][NX], lcx dP[NX][NX])
{
    int i, j;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            P[i][j] = K[i][j] + lam * C[i][j] + lam * lam * M[i][j];
            if (dP) dP[i][j] = C[i][j] + 2 * lam * M[i][j];
        }
}

/* All 2n eigenvalues by Aberth–Ehrlich on det P(λ).  Returns the number of
 * modes (complex pairs once, real poles each) sorted by fn, or -1. */
static int oracle_modes(const veh *v, omode *md)
{
    lcx M[NX][NX], C[NX][NX], K[NX][NX], z[2 * NX];
    int n = v->n, N = 2 * n, i, j, it, nm = 0, npos = 0, nneg = 0;
    long double R = 0;
    oracle_mck(v, M, C, K);
    for (i = 0; i < n; i++) R += logl(creall(K[i][i]) / creall(M[i][i])) / 2;
    R = expl(R / n);   /* geometric mean of the uncoupled frequencies */
    for (i = 0; i < N; i++)
        z[i] = R * (1 + 0.03L * i / N) * cexpl(CMPLXL(0, 0.4L + 2 * PI_L * i / N));
    for (it = 0; it < 3000; it++) {
        long double dmax = 0;
        for (i = 0; i < N; i++) {
            lcx P[NX][NX], dP[NX][NX], g = 0, sum = 0, ratio, step;
            pencil(n, M, C, K, z[i], P, dP);
            if (gauss_solve(n, P, n, dP) == 0) continue;  /* exactly a root */
            for (j = 0; j < n; j++) g += dP[j][j];        /* (det P)'/det P */
            if (g == 0) continue;
            ratio = 1 / g;
            for (j = 0; j < N; j++)
                if (j != i) sum += 1 / (z[i] - z[j]);
            step = ratio / (1 - ratio * sum);
            z[i] -= step;
            if (cabsl(step) / cabsl(z[i]) > dmax) dmax = cabsl(step) / cabsl(z[i]);
        }
        if (dmax < 1e-17L) break;
    }
    if (it == 3000) return -1;
    for (i = 0; i < N; i++) {
        long double a = cabsl(z[i]);
        if (fabsl(cimagl(z[i])) <= 1e-9L * a) {       /* real (overdamped) pole */
            md[nm].lam = creall(z[i]);
            md[nm].fn = fabsl(creall(z[i])) / (2 * PI_L);
            md[nm].fd = 0;
            md[nm].zeta = 1;
            nm++;
        } else if (cimagl(z[i]) > 0) {
            md[nm].lam = z[i];
            md[nm].fn = a / (2 * PI_L);
            md[nm].fd = cimagl(z[i]) / (2 * PI_L);
            md[nm].zeta = -creall(z[i]) / a;
            nm++; npos++;
        } else {
            nneg++;
        }
    }
    if (npos != nneg) return -1;     /* conjugates must pair up */
    for (i = 1; i < nm; i++)         /* insertion sort by fn */
        for (j = i; j > 0 && md[j].fn < md[j - 1].fn; j--) {
            omode t = md[j]; md[j] = md[j - 1]; md[j - 1] = t;
        }
    return nm;
}

static int nmodes_checked, nreal_checked;

static void test_modes(const char *label, const veh *v, const rf_system *s)
{
    omode om[2 * NX];
    rf_mode lm[RF_MAX_MODE];
    lcx M[NX][NX], C[NX][NX], K[NX][NX];
    size_t nm = 0, i;
    int no = oracle_modes(v, om), used[2 * NX] = {0}, j, n = v->n;
    rf_status st = rf_modal_analyze(s, 1, lm, &nm);
    char ctx[160];
    CHECK(no > 0);
    CHECK(st == RF_OK);
    if (no <= 0 || st != RF_OK) return;
    {
        int under = 1;
        for (j = 0; j < no; j++) if (om[j].fd == 0) under = 0;
        if (under) CHECK(no == n);   /* all underdamped: one mode per DOF */
    }
    if (!CHECK((int)nm == no)) {
        fprintf(stderr, "  %s: library %zu modes, oracle %d\n", label, nm, no);
        return;
    }
    oracle_mck(v, M, C, K);
    for (i = 0; i < nm; i++) {
        const rf_mode *m = &lm[i];
        lcx lam = CMPLXL(creal(m->lambda), cimag(m->lambda)), P[NX][NX], r;
        long double best = INFINITY, piv, pmax = 0, xmax = 0, rmax = 0;
        int bj = -1, k, l;
        snprintf(ctx, sizeof ctx, "%s mode %zu (fn %.6g Hz)", label, i, m->fn_hz);
        /* internal consistency of the row, doc/interface.md §5 */
        CHECK(cimag(m->lambda) >= 0);
        CHECK_CLOSE(m->fn_hz, cabs(m->lambda) / (2 * PI_D), 0, 1e-12);
        if (m->fd_hz == 0) {
            CHECK_CLOSE(m->zeta, 1, 0, 1e-12);
        } else {
            CHECK_CLOSE(m->fd_hz, fabs(cimag(m->lambda)) / (2 * PI_D), 0, 1e-12);
            CHECK_CLOSE(m->zeta, -creal(m->lambda) / cabs(m->lambda), 1e-14, 1e-12);
        }
        if (i > 0) CHECK(m->fn_hz >= lm[i - 1].fn_hz);
        /* the nearest unused oracle eigenvalue */
        for (j = 0; j < no; j++)
            if (!used[j] && cabsl(lam - om[j].lam) < best) {
                best = cabsl(lam - om[j].lam); bj = j;
            }
        used[bj] = 1;
        nmodes_checked++;
        if (om[bj].fd == 0) nreal_checked++;
        cmp(ctx, m->lambda, om[bj].lam, 0, MODE_REL, 0);
        CHECK_CLOSE(m->fn_hz, (double)om[bj].fn, 0, MODE_REL);
        CHECK_CLOSE(m->fd_hz, (double)om[bj].fd, MODE_REL * (double)om[bj].fn, MODE_REL);
        CHECK_CLOSE(m->zeta, (double)om[bj].zeta, MODE_REL, MODE_REL);
        /* det P(λ) ≈ 0: the smallest complete-pivoting pivot is tiny */
        pencil(n, M, C, K, lam, P, NULL);
        piv = gauss_solve(n, P, 0, NULL);
        if (!CHECK(piv < 1e-9L))
            fprintf(stderr, "  %s: pivot ratio %.3Lg at library λ\n", ctx, piv);
        /* the shape is a null vector of P(λ), largest component 1 */
        pencil(n, M, C, K, lam, P, NULL);
        for (k = 0; k < n; k++) {
            lcx sh = CMPLXL(creal(m->shape[k]), cimag(m->shape[k]));
            if (cabsl(sh) > xmax) xmax = cabsl(sh);
            for (l = 0; l < n; l++)
                if (cabsl(P[k][l]) > pmax) pmax = cabsl(P[k][l]);
        }
        for (k = 0; k < n; k++) {
            r = 0;
            for (l = 0; l < n; l++)
                r += P[k][l] * CMPLXL(creal(m->shape[l]), cimag(m->shape[l]));
            if (cabsl(r) > rmax) rmax = cabsl(r);
        }
        CHECK_CLOSE((double)xmax, 1.0, 1e-12, 0);
        if (!CHECK(rmax <= 1e-8L * n * pmax * xmax))
            fprintf(stderr, "  %s: shape residual %.3Lg (scale %.3Lg)\n", ctx, rmax,
                    pmax * xmax);
    }
}

/* ------------------------------------------------------------------ */
/* One vehicle: structure, every input × output × frequency, DOF block,  */
/* closed forms (quarter car), modes.                                  */

static int nveh[3];
static long double worst_frf[3], worst_closed;

static void test_vehicle(const char *label, const rf_model *m, double speed, int nf)
{
    veh v;
    rf_system s;
    rf_frf *w;
    rf_output outs[NOUT];
    excitation ex[NIN];
    char names[NOUT][RF_NAME_MAX], ctx[640];
    int nin, nout, i, j, k, c, wmap[NC];
    rf_status st;

    veh_from_model(m, &v);
    st = rf_system_assemble(m, &s);
    if (!CHECK(st == RF_OK)) return;
    nveh[v.kind]++;
    CHECK(s.n == (size_t)v.n);
    CHECK(s.nw == (size_t)v.nc);
    for (i = 0; i < v.n && i < (int)s.n; i++) CHECK(strcmp(s.dof[i], v.dof[i]) == 0);
    for (c = 0; c < v.nc; c++) {                  /* library wheel -> my corner */
        wmap[c] = -1;
        for (j = 0; j < (int)s.nw; j++)
            if (strcmp(s.wheel[j], v.wheel[c]) == 0) wmap[c] = j;
        CHECK(wmap[c] >= 0);
    }
    nout = oracle_output_names(&v, names);
    CHECK(rf_system_output_count(&s) == (size_t)nout);
    for (k = 0; k < nout; k++) {
        rf_output o;
        if (rf_system_output(&s, (size_t)k, &o) == RF_OK) {
            if (!CHECK(strcmp(o.name, names[k]) == 0))
                fprintf(stderr, "  output %d: library '%s', documented '%s'\n", k,
                        o.name, names[k]);
        } else {
            CHECK(0);
        }
        st = rf_system_output_find(&s, names[k], &outs[k]);
        if (!CHECK(st == RF_OK)) return;
        CHECK(strcmp(outs[k].name, names[k]) == 0);
    }
    {   /* names outside doc/interface.md §3.1 are refused */
        rf_output o;
        rf_input in;
        CHECK(rf_system_output_find(&s, "nosuch", &o) == RF_EINVAL);
        CHECK(rf_system_input(&s, "force:nosuch", speed, &in) == RF_EINVAL);
        if (v.nc > 1) {   /* `road` on half/full needs a valid speed */
            CHECK(rf_system_input(&s, "road", 0.0, &in) == RF_EINVAL);
            CHECK(rf_system_input(&s, "road", NAN, &in) == RF_EINVAL);
        }
    }
    w = rf_frf_alloc(&s);
    if (!CHECK(w != NULL)) return;

    nin = oracle_inputs(&v, ex);
    for (i = 0; i < nin; i++) {
        rf_input in;
        st = rf_system_input(&s, ex[i].name, speed, &in);
        if (!CHECK(st == RF_OK)) {
            fprintf(stderr, "  %s: input '%s' refused\n", label, ex[i].name);
            continue;
        }
        for (j = 0; j < nf; j++) {
            double f = 0.05 * pow(200 / 0.05, (double)j / (nf - 1));
            double complex h[NOUT];
            lcx y[NOUT];
            long double sc[NOUT];
            st = rf_frf_eval(w, &in, outs, (size_t)nout, f, h);
            CHECK(st == RF_OK || st == RF_EILLCOND);
            if (!CHECK(oracle_eval(&v, &ex[i], speed, f, y, sc) == nout)) continue;
            worst = worst_frf[v.kind];
            for (k = 0; k < nout; k++) {
                snprintf(ctx, sizeof ctx, "%s in=%s out=%s f=%.6g Hz", label,
                         ex[i].name, names[k], f);
                cmp(ctx, h[k], y[k], sc[k], FRF_REL, FRF_ABS);
            }
            worst_frf[v.kind] = worst;
        }
    }

    /* rf_frf_dofs: every DOF against every wheel alone */
    for (j = 0; j < nf; j += 4) {
        double f = 0.05 * pow(200 / 0.05, (double)j / (nf - 1));
        double complex x[RF_MAX_DOF * RF_MAX_WHEEL];
        st = rf_frf_dofs(w, f, x);
        CHECK(st == RF_OK || st == RF_EILLCOND);
        for (c = 0; c < v.nc; c++) {
            excitation e1;
            lcx y[NOUT];
            long double sc[NOUT];
            memset(&e1, 0, sizeof e1);
            e1.force_dof = -1; e1.wheel = c;
            if (wmap[c] < 0 || oracle_eval(&v, &e1, speed, f, y, sc) != nout) continue;
            worst = worst_frf[v.kind];
            for (k = 0; k < v.n; k++) {
                snprintf(ctx, sizeof ctx, "%s rf_frf_dofs %s/%s f=%.6g Hz", label,
                         v.dof[k], v.wheel[c], f);
                cmp(ctx, x[(size_t)k * s.nw + (size_t)wmap[c]], y[k], sc[k],
                    FRF_REL, FRF_ABS);
            }
            worst_frf[v.kind] = worst;
        }
    }
    rf_frf_free(w);

    /* closed forms of the quarter car */
    if (v.kind == RF_QUARTER) {
        for (j = 0; j < nf; j++) {
            double f = 0.05 * pow(200 / 0.05, (double)j / (nf - 1));
            rf_closed cf = rf_closed_quarter(m, f);
            double complex got[6];
            lcx y[NOUT];
            long double sc[NOUT];
            static const char *nm[6] = {"ts", "tu", "ts_acc", "tu_acc", "travel",
                                        "tire_force"};
            got[0] = cf.ts; got[1] = cf.tu; got[2] = cf.ts_acc; got[3] = cf.tu_acc;
            got[4] = cf.travel; got[5] = cf.tire_force;
            if (oracle_eval(&v, &ex[0], speed, f, y, sc) != 6) continue;
            worst = worst_closed;
            for (k = 0; k < 6; k++) {           /* oracle order = these fields */
                snprintf(ctx, sizeof ctx, "%s rf_closed_quarter %s f=%.6g Hz", label,
                         nm[k], f);
                cmp(ctx, got[k], y[k], sc[k], CLOSED_REL, 1e-14);
            }
            worst_closed = worst;
        }
    }

    test_modes(label, &v, &s);
}

/* ------------------------------------------------------------------ */
/* Vehicles.                                                           */

static void set(rf_model *m, rf_key k, double x) { m->v[k] = x; m->set[k] = 1; }

static uint64_t rng = 0x5eed2024u;
static double urand(void)   /* splitmix64 -> [0, 1) */
{
    uint64_t z = (rng += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    z ^= z >> 31;
    return (double)(z >> 11) / 9007199254740992.0;
}
static double logu(double lo, double hi) { return lo * pow(hi / lo, urand()); }
static double maybe(double lo, double hi) { return urand() < 0.5 ? 0 : logu(lo, hi); }

static rf_model random_model(rf_model_kind kind)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = kind;
    if (kind == RF_QUARTER) {
        set(&m, RF_K_MS, logu(100, 1000)); set(&m, RF_K_MU, logu(15, 150));
        set(&m, RF_K_KS, logu(5e3, 6e4));  set(&m, RF_K_CS, logu(300, 6000));
        set(&m, RF_K_KT, logu(8e4, 8e5));
        if (urand() < 0.5) set(&m, RF_K_CT, logu(10, 1000));
        return m;
    }
    set(&m, RF_K_MS, logu(300, 3000));
    set(&m, RF_K_IY, logu(300, 5000));
    do {
        set(&m, RF_K_A, logu(0.7, 2.0));
        set(&m, RF_K_B, logu(0.7, 2.0));
    } while (fabs(m.v[RF_K_A] - m.v[RF_K_B]) < 0.05);
    set(&m, RF_K_MUF, logu(15, 150)); set(&m, RF_K_MUR, logu(15, 150));
    set(&m, RF_K_KSF, logu(8e3, 8e4)); set(&m, RF_K_KSR, logu(8e3, 8e4));
    set(&m, RF_K_CSF, logu(400, 6000)); set(&m, RF_K_CSR, logu(400, 6000));
    set(&m, RF_K_KTF, logu(1e5, 6e5)); set(&m, RF_K_KTR, logu(1e5, 6e5));
    if (urand() < 0.5) set(&m, RF_K_CTF, maybe(10, 1000));
    if (urand() < 0.5) set(&m, RF_K_CTR, maybe(10, 1000));
    if (kind == RF_FULL) {
        set(&m, RF_K_IX, logu(150, 1500));
        do {
            set(&m, RF_K_TF, logu(1.1, 2.0));
            set(&m, RF_K_TR, logu(1.1, 2.0));
        } while (fabs(m.v[RF_K_TF] - m.v[RF_K_TR]) < 0.03);
        if (urand() < 0.6) set(&m, RF_K_KARBF, maybe(2e3, 5e4));
        if (urand() < 0.6) set(&m, RF_K_KARBR, maybe(2e3, 5e4));
    }
    return m;
}

static const char *seed_txt[] = {
    "model = quarter\nms = 240\nmu = 43\nks = 12000\ncs = 950\nkt = 200000\n",
    "model = quarter\nms = 329\nmu = 31\nks = 23622\ncs = 2000\nkt = 212108\n"
    "ct = 207  # tire damping\n",
    "model = quarter\nms = 250\nmu = 25\nks = 20000\ncs = 1000\nkt = 100000\n",
    "model = half\nms = 635\niy = 768.35\na = 1.015\nb = 1.895\nmuf = 35.5\n"
    "mur = 35.5\nksf = 27000\nksr = 30000\ncsf = 2570\ncsr = 2570\n"
    "ktf = 268000\nktr = 268000\n",
    "model = half\nms = 575\niy = 768\na = 1.38\nb = 1.36\nmuf = 60\nmur = 60\n"
    "ksf = 16812\nksr = 16812\ncsf = 1500\ncsr = 1500\nktf = 190000\n"
    "ktr = 190000\nctf = 150\nctr = 90\n",
    "model = full\nms = 1350\nix = 500\niy = 2400\na = 1.20\nb = 1.50\n"
    "tf = 1.55\ntr = 1.53\nmuf = 45\nmur = 40\nksf = 23000\nksr = 22000\n"
    "csf = 1800\ncsr = 1500\nktf = 190000\nktr = 190000\nctf = 200\nctr = 200\n"
    "karbf = 9000\nkarbr = 3000\n",
    "model = full\nms = 1500\nix = 460\niy = 2160\na = 1.3\nb = 1.5\n"
    "tf = 1.6\ntr = 1.55\nmuf = 59\nmur = 50\nksf = 35000\nksr = 38000\n"
    "csf = 2500\ncsr = 2200\nktf = 190000\nktr = 210000\n",
};

/* Undamped quarter car: fn against the roots of
 * ms mu w^4 − (ms(ks+kt) + mu ks) w^2 + ks kt = 0. */
static void test_undamped_quarter(double ms, double mu, double ks, double kt)
{
    rf_model m;
    rf_system s;
    rf_mode md[RF_MAX_MODE];
    size_t nm = 0;
    long double B = (long double)ms * (ks + kt) + (long double)mu * ks;
    long double disc = sqrtl(B * B - 4.0L * ms * mu * ks * kt);
    long double w1 = sqrtl((B - disc) / (2.0L * ms * mu));
    long double w2 = sqrtl(2.0L * ks * kt / (B - disc));   /* = (B+disc)/(2 ms mu) */
    memset(&m, 0, sizeof m);
    m.kind = RF_QUARTER;
    set(&m, RF_K_MS, ms); set(&m, RF_K_MU, mu); set(&m, RF_K_KS, ks);
    set(&m, RF_K_CS, 0); set(&m, RF_K_KT, kt);
    if (!CHECK(rf_system_assemble(&m, &s) == RF_OK)) return;
    if (!CHECK(rf_modal_analyze(&s, 0, md, &nm) == RF_OK)) return;
    if (!CHECK(nm == 2)) return;
    CHECK_CLOSE(md[0].fn_hz, (double)(w1 / (2 * PI_L)), 0, 1e-10);
    CHECK_CLOSE(md[1].fn_hz, (double)(w2 / (2 * PI_L)), 0, 1e-10);
    CHECK_CLOSE(md[0].fd_hz, md[0].fn_hz, 0, 1e-10);
    CHECK_CLOSE(md[1].fd_hz, md[1].fn_hz, 0, 1e-10);
    CHECK_CLOSE(md[0].zeta, 0, 1e-10, 0);
    CHECK_CLOSE(md[1].zeta, 0, 1e-10, 0);
    test_vehicle("undamped quarter", &m, 10, 25);
}

/* Every damping set to zero: modes all undamped, n of them. */
static rf_model undamped(rf_model m)
{
    static const rf_key dk[] = {RF_K_CS, RF_K_CT, RF_K_CSF, RF_K_CSR, RF_K_CTF,
                                RF_K_CTR};
    size_t i;
    for (i = 0; i < sizeof dk / sizeof dk[0]; i++)
        if (rf_model_key_valid(m.kind, dk[i])) set(&m, dk[i], 0);
    return m;
}

int main(void)
{
    char err[256], label[64];
    size_t i;
    int r, kind;
    const int nf = 49;   /* log grid 0.05–200 Hz */

    /* seed-like vehicles, through the parser */
    for (i = 0; i < sizeof seed_txt / sizeof seed_txt[0]; i++) {
        rf_model m;
        rf_status st = rf_model_parse(seed_txt[i], strlen(seed_txt[i]), "seed.car",
                                      &m, err, sizeof err);
        if (!CHECK(st == RF_OK)) { fprintf(stderr, "  %s\n", err); continue; }
        snprintf(label, sizeof label, "seed %zu (%s)", i, rf_model_kind_name(m.kind));
        test_vehicle(label, &m, 22.0, nf);
        snprintf(label, sizeof label, "seed %zu undamped", i);
        {
            rf_model u = undamped(m);
            test_vehicle(label, &u, 22.0, 13);
        }
    }

    /* random asymmetric vehicles of every model, filled directly */
    for (kind = RF_QUARTER; kind <= RF_FULL; kind++)
        for (r = 0; r < 24; r++) {
            rf_model m = random_model((rf_model_kind)kind);
            double speed = logu(3, 50);
            CHECK(rf_model_validate(&m, NULL, err, sizeof err) == RF_OK);
            snprintf(label, sizeof label, "random %s #%d",
                     rf_model_kind_name((rf_model_kind)kind), r);
            test_vehicle(label, &m, speed, nf);
            if (r < 4) {               /* and its undamped twin */
                rf_model u = undamped(m);
                snprintf(label, sizeof label, "random %s #%d undamped",
                         rf_model_kind_name((rf_model_kind)kind), r);
                test_vehicle(label, &u, speed, 13);
            }
        }

    /* overdamped quarter cars: real poles are their own modes */
    {
        static const double od[][5] = {{240, 43, 12000, 60000, 200000},
                                       {329, 31, 23622, 20000, 212108},
                                       {100, 100, 5000, 200000, 80000}};
        for (i = 0; i < 3; i++) {
            rf_model m;
            memset(&m, 0, sizeof m);
            m.kind = RF_QUARTER;
            set(&m, RF_K_MS, od[i][0]); set(&m, RF_K_MU, od[i][1]);
            set(&m, RF_K_KS, od[i][2]); set(&m, RF_K_CS, od[i][3]);
            set(&m, RF_K_KT, od[i][4]);
            snprintf(label, sizeof label, "overdamped quarter %zu", i);
            test_vehicle(label, &m, 10, 25);
        }
    }

    test_undamped_quarter(240, 43, 12000, 200000);
    test_undamped_quarter(329, 31, 23622, 212108);

    printf("vehicles: %d quarter, %d half, %d full; modes compared %d "
           "(%d real poles)\n", nveh[0], nveh[1], nveh[2], nmodes_checked,
           nreal_checked);
    printf("worst relative FRF error: quarter %.3Lg, half %.3Lg, full %.3Lg; "
           "closed forms %.3Lg\n",
           worst_frf[0], worst_frf[1], worst_frf[2], worst_closed);
    return check_summary();
}
