/* ridefrf — frequency response, the batch path: wheel blocks eliminated
 * and frequencies vectorised in structure-of-arrays lanes (frf.h; the
 * workspace and the dense reference are frf.c). */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/frf.h"
#include "ridefrf/linalg.h"
#include "frf_impl.h"
#include "internal.h"

/* ======================================================= batch path ==== */

/* See frf.h for the method. rf_frf_plan_build reads the wheel blocks and the body
 * block into tables of (k, m, c) coefficients once per workspace. Per block
 * of LANES frequencies a kernel specialised at compile time for the body
 * order NB and the number of right-hand sides R (kern_NB_R) assembles each
 * entry k − ω²m + jωc in registers, eliminates every wheel block into the
 * Schur complement, factors and solves the body block and back-substitutes
 * into the wheel blocks: the LU of A in the fixed order (wheel blocks
 * first), written out. Each step is one loop over the lanes with a
 * straight-line body (the small loops inside are unrolled), so the
 * compiler vectorises it across frequencies; the lane data is structure of
 * arrays (re[LANES] then im[LANES]). Structurally zero coefficients are
 * carried as zeros: exact, 0·finite = 0, and a non-finite value fails the
 * checks anyway. */

/* The kernels are also compiled for AVX2 and AVX-512 and picked at load
 * time where the toolchain supports it (GNU ifunc on x86-64 ELF); define
 * RF_NO_TARGET_CLONES to build the portable code only. */
#if defined(__GNUC__) && defined(__x86_64__) && defined(__ELF__) && \
    !defined(RF_NO_TARGET_CLONES) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define RF_HOT __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
#endif
#ifndef RF_HOT
#define RF_HOT
#endif
/* The lane loops are inlined into each kernel, where NB and R are
 * constants, and the loops over them unrolled before vectorisation. */
#if defined(__GNUC__)
#define RF_INLINE inline __attribute__((always_inline))
#define RF_UNROLL _Pragma("GCC unroll 8")
#else
#define RF_INLINE inline
#define RF_UNROLL
#endif

/* The arena, in vectors of LANES doubles. Solution rows (V_X) hold, per
 * DOF, R complex lane vectors (re then im): first the right-hand side,
 * then the solution, in place. */
enum {
    V_OM = 0,                          /* ω */
    V_CHK = 1,                         /* C_Q, C_FIN, C_PMIN, C_PMAX */
    V_Y = 5,                           /* one output (re, im) */
    V_SB = 7,                          /* body row scales */
    V_S = V_SB + NBMAX,                /* Schur complement, NB × NB complex */
    V_U = V_S + 2 * NBMAX * NBMAX,     /* exp(−jω delay) per wheel */
    V_PIV = V_U + 2 * RF_MAX_WHEEL,    /* per wheel block: 1/u11, 1/u22, l21 */
    V_M = V_PIV + 6 * NBLK,            /* per wheel row: its multipliers (see k_fwd) */
    V_X = V_M + 2 * NBMAX * NBLK,
    V_END = V_X + 2 * RF_MAX_WHEEL * RF_MAX_DOF
};
/* the per-lane checks: smallest threshold margin (−1: failed), sum of
 * (x − x) over the results (0 while all are finite), smallest pivot and
 * largest pivot or row scale */
enum { C_Q, C_FIN, C_PMIN, C_PMAX };
#define VEC(ar, k) ((ar) + (size_t)LANES * (size_t)(k))

size_t rf_frf_arena_bytes(void) { return (size_t)V_END * LANES * sizeof(double); }

static kcoef coef(const rf_system *s, size_t i, size_t j)
{
    kcoef e;
    e.k = s->k[i * s->n + j];
    e.m = s->m[i * s->n + j];
    e.c = s->c[i * s->n + j];
    return e;
}

/* Structural pattern of A: entry (i, j) of M, C or K non-zero, or i == j. */
static int nz(const rf_system *s, size_t i, size_t j)
{
    size_t k = i * s->n + j;
    return i == j || s->m[k] != 0 || s->c[k] != 0 || s->k[k] != 0;
}

/* Choose the wheel set W: every DOF of W has at most one neighbour in W (so
 * W falls into 1- and 2-DOF blocks) and 1 to RF_FRF_MAX_BODY DOFs remain.
 * Most blocks first, then fewer 2-DOF blocks, then higher DOF numbers (the
 * quarter car eliminates zu, not zs). All 2ⁿ subsets are tried (n <= 7). */
void rf_frf_plan_build(rf_frf *w)
{
    const rf_system *s = &w->s;
    kplan *pl = &w->plan;
    size_t n = s->n, best_pair = 0, best_blocks = 0, i, j, t, nb = 0, nrow = 0;
    size_t partner[RF_MAX_DOF];
    unsigned best_mask = 0, mask;
    unsigned char placed[RF_MAX_DOF] = {0};
    memset(pl, 0, sizeof *pl);
    pl->nbody = n;
    for (mask = 1; mask < (1u << n); mask++) {
        size_t nwh = 0, npair = 0;
        int ok = 1;
        for (i = 0; i < n; i++) {
            size_t deg = 0;
            if (!(mask >> i & 1u)) continue;
            nwh++;
            for (j = 0; j < n; j++)
                if (j != i && (mask >> j & 1u) && (nz(s, i, j) || nz(s, j, i))) deg++;
            if (deg > 1) ok = 0;
            npair += deg;
        }
        npair /= 2;
        if (!ok || nwh == n || n - nwh > NBMAX) continue;
        if (nwh - npair > best_blocks || (nwh - npair == best_blocks && npair <= best_pair)) {
            best_blocks = nwh - npair;
            best_pair = npair;
            best_mask = mask;
        }
    }
    if (!best_mask) return;
    for (i = 0; i < n; i++) {
        partner[i] = n;
        for (j = 0; j < n; j++)
            if (j != i && (best_mask >> i & best_mask >> j & 1u) && (nz(s, i, j) || nz(s, j, i)))
                partner[i] = j;
        if (!(best_mask >> i & 1u)) pl->body[nb++] = i;
    }
    pl->nbody = nb;
    for (i = 0; i < n; i++) {
        kblock *b = &pl->blk[pl->nblk];
        if (!(best_mask >> i & 1u) || placed[i]) continue;
        b->size = partner[i] < n ? 2 : 1;
        b->dof[0] = i;
        b->dof[1] = partner[i] < n ? partner[i] : i;
        b->row = nrow;
        for (t = 0; t < b->size; t++) {
            placed[b->dof[t]] = 1;
            pl->row[b->dof[t]] = nrow++;
            for (j = 0; j < b->size; j++) b->a[t][j] = coef(s, b->dof[t], b->dof[j]);
            for (j = 0; j < nb; j++) {
                b->wb[t][j] = coef(s, b->dof[t], pl->body[j]);
                b->bw[j][t] = coef(s, pl->body[j], b->dof[t]);
            }
        }
        pl->nblk++;
    }
    for (i = 0; i < n; i++)
        for (t = 0; t < s->nw && pl->row[i] < nrow; t++)
            if (s->kr[i * s->nw + t] != 0 || s->cr[i * s->nw + t] != 0) {
                pl->fwd_row[pl->nfwd] = pl->row[i];
                pl->fwd_q[pl->nfwd++] = t;
            }
    for (i = 0; i < nb; i++) {
        pl->row[pl->body[i]] = nrow + i;
        for (j = 0; j < nb; j++) pl->bb[i][j] = coef(s, pl->body[i], pl->body[j]);
        for (j = 0; j < n; j++) pl->brow[i][j] = coef(s, pl->body[i], j);
    }
    pl->structured = 1;
}

size_t rf_frf_batch_order(const rf_frf *w) { return w->plan.nbody; }
size_t rf_frf_batch_fallbacks(const rf_frf *w) { return w->fallbacks; }

/* ---------------------------------------------------------- kernels ---- */

/* Lane v of complex vector t of a solution row (or of S) */
#define RE(p, t) (p)[(size_t)LANES * (2 * (t)) + v]
#define IM(p, t) (p)[(size_t)LANES * (2 * (t) + 1) + v]

static RF_INLINE double l1(double re, double im) { return fabs(re) + fabs(im); }

/* 1/p for a pivot p: the lane fails (q = −1) unless |p|² is a normal
 * double; the pivot range gets |p|₁, which is returned. */
static RF_INLINE double k_pivot(double pr, double pi, double *rr, double *ri, double *q,
                                double *pmin, double *pmax)
{
    double den = pr * pr + pi * pi, inv = 1.0 / den, m = l1(pr, pi);
    *rr = pr * inv;
    *ri = -pi * inv;
    *q = den >= DBL_MIN && den <= DBL_MAX ? *q : -1.0;
    *pmin = m < *pmin ? m : *pmin;
    *pmax = m > *pmax ? m : *pmax;
    return m;
}

/* Threshold test (frf.h) of l_ik = x / u_kk: q = min(q, |u_kk|·s_i − τ·|x|·s_k),
 * −1 if that is NaN. pa = |u_kk|₁. */
static RF_INLINE void k_thresh(double pa, double si, double xr, double xi, double sk,
                               double *q)
{
    double m = pa * si - RF_FRF_PIVOT_THRESHOLD * l1(xr, xi) * sk;
    *q = m == m ? (m < *q ? m : *q) : -1.0;
}

/* Body rows: their scales s_i = max_j |re a_ij| + |im a_ij| and S = A_BB;
 * the checks start. */
static RF_INLINE void k_init(const kplan *restrict kp, const double *restrict om,
                             double *restrict sb, double *restrict S, double *restrict chk,
                             size_t NB)
{
    size_t v, i, j;
    for (v = 0; v < LANES; v++) {
        double w = om[v], w2 = w * w, pmax = 0.0;
        RF_UNROLL
        for (i = 0; i < NB; i++) {
            double sc = 0;
            RF_UNROLL
            for (j = 0; j < RF_MAX_DOF; j++) {
                double a = l1(kp->brow[i][j].k - w2 * kp->brow[i][j].m, w * kp->brow[i][j].c);
                sc = a > sc ? a : sc;
            }
            sb[(size_t)LANES * i + v] = sc;
            pmax = sc > pmax ? sc : pmax;
            RF_UNROLL
            for (j = 0; j < NB; j++) {
                RE(S, i * NB + j) = kp->bb[i][j].k - w2 * kp->bb[i][j].m;
                IM(S, i * NB + j) = w * kp->bb[i][j].c;
            }
        }
        chk[LANES * C_Q + v] = INFINITY;
        chk[LANES * C_FIN + v] = 0.0;
        chk[LANES * C_PMIN + v] = INFINITY;
        chk[LANES * C_PMAX + v] = pmax;
    }
}

/* Eliminate a 1-DOF wheel block: u = a_ww, l_iw = a_iw/u for the body rows
 * i, S −= l·a_wB, and either (SP = 0) the body right-hand sides yb −= l·yw
 * or (SP) the multipliers l_iw into mult for k_fwd. piv gets 1/u. */
static RF_INLINE void k_blk1(const kblock *restrict b, const double *restrict om,
                             const double *restrict sb, double *restrict S,
                             double *restrict yb, const double *restrict yw,
                             double *restrict piv, double *restrict mult,
                             double *restrict chk, size_t NB, size_t R, int SP)
{
    size_t v, i, j, t;
    for (v = 0; v < LANES; v++) {
        double w = om[v], w2 = w * w, ur[NBMAX], ui[NBMAX];
        double ar = b->a[0][0].k - w2 * b->a[0][0].m, ai = w * b->a[0][0].c, sw = l1(ar, ai);
        double q = chk[LANES * C_Q + v], pmin = chk[LANES * C_PMIN + v],
               pmax = chk[LANES * C_PMAX + v], rr, ri, pa;
        RF_UNROLL
        for (j = 0; j < NB; j++) {
            double a;
            ur[j] = b->wb[0][j].k - w2 * b->wb[0][j].m;
            ui[j] = w * b->wb[0][j].c;
            a = l1(ur[j], ui[j]);
            sw = a > sw ? a : sw;
        }
        pmax = sw > pmax ? sw : pmax;
        pa = k_pivot(ar, ai, &rr, &ri, &q, &pmin, &pmax);
        RF_UNROLL
        for (i = 0; i < NB; i++) {
            double xr = b->bw[i][0].k - w2 * b->bw[i][0].m, xi = w * b->bw[i][0].c, lr, li;
            k_thresh(pa, sb[(size_t)LANES * i + v], xr, xi, sw, &q);
            lr = xr * rr - xi * ri;
            li = xr * ri + xi * rr;
            RF_UNROLL
            for (j = 0; j < NB; j++) {
                RE(S, i * NB + j) -= lr * ur[j] - li * ui[j];
                IM(S, i * NB + j) -= lr * ui[j] + li * ur[j];
            }
            if (SP) {
                RE(mult, i) = lr;
                IM(mult, i) = li;
                continue;
            }
            RF_UNROLL
            for (t = 0; t < R; t++) {
                double yr = RE(yw, t), yi = IM(yw, t);
                RE(yb, i * R + t) -= lr * yr - li * yi;
                IM(yb, i * R + t) -= lr * yi + li * yr;
            }
        }
        RE(piv, 0) = rr;
        IM(piv, 0) = ri;
        chk[LANES * C_Q + v] = q;
        chk[LANES * C_PMIN + v] = pmin;
        chk[LANES * C_PMAX + v] = pmax;
    }
}

/* Eliminate a 2-DOF wheel block (rows yw and yw + R): LU of the block,
 * u22 = a22 − l21·a12, then the body rows as k_blk1 with y2 = b2 − l21·b1;
 * the multipliers of b1 and b2 are l_i1 − l_i2·l21 and l_i2. piv gets
 * 1/u11, 1/u22, l21. */
static RF_INLINE void k_blk2(const kblock *restrict b, const double *restrict om,
                             const double *restrict sb, double *restrict S,
                             double *restrict yb, const double *restrict yw,
                             double *restrict piv, double *restrict mult,
                             double *restrict chk, size_t NB, size_t R, int SP)
{
    size_t v, i, j, t;
    for (v = 0; v < LANES; v++) {
        double w = om[v], w2 = w * w;
        double u1r[NBMAX], u1i[NBMAX], u2r[NBMAX], u2i[NBMAX], y1r[RF_MAX_WHEEL],
            y1i[RF_MAX_WHEEL], y2r[RF_MAX_WHEEL], y2i[RF_MAX_WHEEL];
        double a11r = b->a[0][0].k - w2 * b->a[0][0].m, a11i = w * b->a[0][0].c;
        double a12r = b->a[0][1].k - w2 * b->a[0][1].m, a12i = w * b->a[0][1].c;
        double a21r = b->a[1][0].k - w2 * b->a[1][0].m, a21i = w * b->a[1][0].c;
        double a22r = b->a[1][1].k - w2 * b->a[1][1].m, a22i = w * b->a[1][1].c;
        double s1 = l1(a11r, a11i), s2 = l1(a22r, a22i), a12 = l1(a12r, a12i),
               a21 = l1(a21r, a21i);
        double q = chk[LANES * C_Q + v], pmin = chk[LANES * C_PMIN + v],
               pmax = chk[LANES * C_PMAX + v];
        double r1r, r1i, r2r, r2i, lr, li, pa1, pa2, u22r, u22i;
        s1 = a12 > s1 ? a12 : s1;
        s2 = a21 > s2 ? a21 : s2;
        RF_UNROLL
        for (j = 0; j < NB; j++) {
            double a;
            u1r[j] = b->wb[0][j].k - w2 * b->wb[0][j].m;
            u1i[j] = w * b->wb[0][j].c;
            u2r[j] = b->wb[1][j].k - w2 * b->wb[1][j].m;
            u2i[j] = w * b->wb[1][j].c;
            a = l1(u1r[j], u1i[j]);
            s1 = a > s1 ? a : s1;
            a = l1(u2r[j], u2i[j]);
            s2 = a > s2 ? a : s2;
        }
        pmax = s1 > pmax ? s1 : pmax;
        pmax = s2 > pmax ? s2 : pmax;
        pa1 = k_pivot(a11r, a11i, &r1r, &r1i, &q, &pmin, &pmax);
        k_thresh(pa1, s2, a21r, a21i, s1, &q);
        lr = a21r * r1r - a21i * r1i;                       /* l21 */
        li = a21r * r1i + a21i * r1r;
        u22r = a22r - (lr * a12r - li * a12i);
        u22i = a22i - (lr * a12i + li * a12r);
        pa2 = k_pivot(u22r, u22i, &r2r, &r2i, &q, &pmin, &pmax);
        RF_UNROLL
        for (j = 0; j < NB; j++) {                          /* u_2B = a_2B − l21·a_1B */
            double tr = u2r[j] - (lr * u1r[j] - li * u1i[j]);
            u2i[j] -= lr * u1i[j] + li * u1r[j];
            u2r[j] = tr;
        }
        RF_UNROLL
        for (t = 0; t < R && !SP; t++) {                    /* y2 = b2 − l21·b1 */
            y1r[t] = RE(yw, t);
            y1i[t] = IM(yw, t);
            y2r[t] = RE(yw, R + t) - (lr * y1r[t] - li * y1i[t]);
            y2i[t] = IM(yw, R + t) - (lr * y1i[t] + li * y1r[t]);
        }
        RE(piv, 0) = r1r;
        IM(piv, 0) = r1i;
        RE(piv, 1) = r2r;
        IM(piv, 1) = r2i;
        RE(piv, 2) = lr;
        IM(piv, 2) = li;
        RF_UNROLL
        for (i = 0; i < NB; i++) {
            double si = sb[(size_t)LANES * i + v];
            double x1r = b->bw[i][0].k - w2 * b->bw[i][0].m, x1i = w * b->bw[i][0].c;
            double x2r = b->bw[i][1].k - w2 * b->bw[i][1].m, x2i = w * b->bw[i][1].c;
            double l1r, l1i, l2r, l2i;
            k_thresh(pa1, si, x1r, x1i, s1, &q);
            l1r = x1r * r1r - x1i * r1i;
            l1i = x1r * r1i + x1i * r1r;
            x2r -= l1r * a12r - l1i * a12i;
            x2i -= l1r * a12i + l1i * a12r;
            k_thresh(pa2, si, x2r, x2i, s2, &q);
            l2r = x2r * r2r - x2i * r2i;
            l2i = x2r * r2i + x2i * r2r;
            RF_UNROLL
            for (j = 0; j < NB; j++) {
                RE(S, i * NB + j) -= (l1r * u1r[j] - l1i * u1i[j]) + (l2r * u2r[j] - l2i * u2i[j]);
                IM(S, i * NB + j) -= (l1r * u1i[j] + l1i * u1r[j]) + (l2r * u2i[j] + l2i * u2r[j]);
            }
            if (SP) {
                RE(mult, i) = l1r - (l2r * lr - l2i * li);
                IM(mult, i) = l1i - (l2r * li + l2i * lr);
                RE(mult, NBMAX + i) = l2r;
                IM(mult, NBMAX + i) = l2i;
                continue;
            }
            RF_UNROLL
            for (t = 0; t < R; t++) {
                RE(yb, i * R + t) -= (l1r * y1r[t] - l1i * y1i[t]) + (l2r * y2r[t] - l2i * y2i[t]);
                IM(yb, i * R + t) -= (l1r * y1i[t] + l1i * y1r[t]) + (l2r * y2i[t] + l2i * y2r[t]);
            }
        }
        chk[LANES * C_Q + v] = q;
        chk[LANES * C_PMIN + v] = pmin;
        chk[LANES * C_PMAX + v] = pmax;
    }
}

/* LU of the Schur complement S (Doolittle order, no pivoting, checked) and
 * the solve of the body rows yb, in place. */
static RF_INLINE void k_body(const double *restrict sb, const double *restrict S,
                             double *restrict yb, double *restrict chk, size_t NB, size_t R)
{
    size_t v, i, j, k, t, kk;
    for (v = 0; v < LANES; v++) {
        double sr[NBMAX][NBMAX], si[NBMAX][NBMAX], yr[NBMAX][RF_MAX_WHEEL],
            yi[NBMAX][RF_MAX_WHEEL], rr[NBMAX], ri[NBMAX];
        double q = chk[LANES * C_Q + v], pmin = chk[LANES * C_PMIN + v],
               pmax = chk[LANES * C_PMAX + v], fin = chk[LANES * C_FIN + v];
        RF_UNROLL
        for (i = 0; i < NB; i++) {
            RF_UNROLL
            for (j = 0; j < NB; j++) {
                sr[i][j] = RE(S, i * NB + j);
                si[i][j] = IM(S, i * NB + j);
            }
            RF_UNROLL
            for (t = 0; t < R; t++) {
                yr[i][t] = RE(yb, i * R + t);
                yi[i][t] = IM(yb, i * R + t);
            }
        }
        RF_UNROLL
        for (k = 0; k < NB; k++) {
            double pa = k_pivot(sr[k][k], si[k][k], &rr[k], &ri[k], &q, &pmin, &pmax);
            RF_UNROLL
            for (i = 0; i < NB; i++) {   /* i > k: bounds kept constant for unrolling */
                double lr, li;
                if (i <= k) continue;
                k_thresh(pa, sb[(size_t)LANES * i + v], sr[i][k], si[i][k],
                         sb[(size_t)LANES * k + v], &q);
                lr = sr[i][k] * rr[k] - si[i][k] * ri[k];
                li = sr[i][k] * ri[k] + si[i][k] * rr[k];
                RF_UNROLL
                for (j = 0; j < NB; j++) {
                    double tr = sr[i][j] - (lr * sr[k][j] - li * si[k][j]);
                    if (j <= k) continue;
                    si[i][j] -= lr * si[k][j] + li * sr[k][j];
                    sr[i][j] = tr;
                }
                RF_UNROLL
                for (t = 0; t < R; t++) {
                    double tr = yr[i][t] - (lr * yr[k][t] - li * yi[k][t]);
                    yi[i][t] -= lr * yi[k][t] + li * yr[k][t];
                    yr[i][t] = tr;
                }
            }
        }
        RF_UNROLL
        for (kk = 0; kk < NB; kk++) {
            k = NB - 1 - kk;
            RF_UNROLL
            for (t = 0; t < R; t++) {
                double tr = yr[k][t], ti = yi[k][t];
                RF_UNROLL
                for (j = 0; j < NB; j++) {
                    if (j <= k) continue;
                    tr -= sr[k][j] * yr[j][t] - si[k][j] * yi[j][t];
                    ti -= sr[k][j] * yi[j][t] + si[k][j] * yr[j][t];
                }
                yr[k][t] = tr * rr[k] - ti * ri[k];
                yi[k][t] = tr * ri[k] + ti * rr[k];
                fin += (yr[k][t] - yr[k][t]) + (yi[k][t] - yi[k][t]);
                RE(yb, k * R + t) = yr[k][t];
                IM(yb, k * R + t) = yi[k][t];
            }
        }
        chk[LANES * C_Q + v] = q;
        chk[LANES * C_PMIN + v] = pmin;
        chk[LANES * C_PMAX + v] = pmax;
        chk[LANES * C_FIN + v] = fin;
    }
}

/* Back substitution into a 1-DOF wheel block: x = (y − a_wB·x_B)/u. */
static RF_INLINE void k_back1(const kblock *restrict b, const double *restrict om,
                              const double *restrict xb, double *restrict yw,
                              const double *restrict piv, double *restrict chk, size_t NB,
                              size_t R)
{
    size_t v, j, t;
    for (v = 0; v < LANES; v++) {
        double w = om[v], w2 = w * w, rr = RE(piv, 0), ri = IM(piv, 0),
               fin = chk[LANES * C_FIN + v];
        RF_UNROLL
        for (t = 0; t < R; t++) {
            double tr = RE(yw, t), ti = IM(yw, t), xr, xi;
            RF_UNROLL
            for (j = 0; j < NB; j++) {
                double ur = b->wb[0][j].k - w2 * b->wb[0][j].m, ui = w * b->wb[0][j].c;
                tr -= ur * RE(xb, j * R + t) - ui * IM(xb, j * R + t);
                ti -= ur * IM(xb, j * R + t) + ui * RE(xb, j * R + t);
            }
            xr = tr * rr - ti * ri;
            xi = tr * ri + ti * rr;
            fin += (xr - xr) + (xi - xi);
            RE(yw, t) = xr;
            IM(yw, t) = xi;
        }
        chk[LANES * C_FIN + v] = fin;
    }
}

/* Back substitution into a 2-DOF wheel block: with y2 = b2 − l21·b1,
 * x2 = (y2 − u_2B·x_B)/u22, x1 = (b1 − a12·x2 − a_1B·x_B)/u11. */
static RF_INLINE void k_back2(const kblock *restrict b, const double *restrict om,
                              const double *restrict xb, double *restrict yw,
                              const double *restrict piv, double *restrict chk, size_t NB,
                              size_t R)
{
    size_t v, j, t;
    for (v = 0; v < LANES; v++) {
        double w = om[v], w2 = w * w, u1r[NBMAX], u1i[NBMAX], u2r[NBMAX], u2i[NBMAX];
        double r1r = RE(piv, 0), r1i = IM(piv, 0), r2r = RE(piv, 1), r2i = IM(piv, 1),
               lr = RE(piv, 2), li = IM(piv, 2), fin = chk[LANES * C_FIN + v];
        double a12r = b->a[0][1].k - w2 * b->a[0][1].m, a12i = w * b->a[0][1].c;
        RF_UNROLL
        for (j = 0; j < NB; j++) {
            u1r[j] = b->wb[0][j].k - w2 * b->wb[0][j].m;
            u1i[j] = w * b->wb[0][j].c;
            u2r[j] = b->wb[1][j].k - w2 * b->wb[1][j].m - (lr * u1r[j] - li * u1i[j]);
            u2i[j] = w * b->wb[1][j].c - (lr * u1i[j] + li * u1r[j]);
        }
        RF_UNROLL
        for (t = 0; t < R; t++) {
            double t1r = RE(yw, t), t1i = IM(yw, t);
            double t2r = RE(yw, R + t) - (lr * t1r - li * t1i);
            double t2i = IM(yw, R + t) - (lr * t1i + li * t1r);
            double x1r, x1i, x2r, x2i;
            RF_UNROLL
            for (j = 0; j < NB; j++) {
                double xr = RE(xb, j * R + t), xi = IM(xb, j * R + t);
                t2r -= u2r[j] * xr - u2i[j] * xi;
                t2i -= u2r[j] * xi + u2i[j] * xr;
                t1r -= u1r[j] * xr - u1i[j] * xi;
                t1i -= u1r[j] * xi + u1i[j] * xr;
            }
            x2r = t2r * r2r - t2i * r2i;
            x2i = t2r * r2i + t2i * r2r;
            t1r -= a12r * x2r - a12i * x2i;
            t1i -= a12r * x2i + a12i * x2r;
            x1r = t1r * r1r - t1i * r1i;
            x1i = t1r * r1i + t1i * r1r;
            fin += (x1r - x1r) + (x1i - x1i) + (x2r - x2r) + (x2i - x2i);
            RE(yw, t) = x1r;
            IM(yw, t) = x1i;
            RE(yw, R + t) = x2r;
            IM(yw, R + t) = x2i;
        }
        chk[LANES * C_FIN + v] = fin;
    }
}

/* Forward substitution of one wheel-row right-hand side b (column q) into
 * the body rows (column q, yq): yq_i −= m_i·b with the row's multipliers
 * m from k_blk1/k_blk2 (SP). For rf_frf_batch, whose wheel rows carry one
 * or two of the nw inputs each, this is a few times cheaper than the dense
 * update over all columns. */
static RF_INLINE void k_fwd(const double *restrict m, const double *restrict bq,
                            double *restrict yq, size_t NB, size_t R)
{
    size_t v, i;
    for (v = 0; v < LANES; v++) {
        double br = bq[v], bi = bq[LANES + v];
        RF_UNROLL
        for (i = 0; i < NB; i++) {
            RE(yq, i * R) -= RE(m, i) * br - IM(m, i) * bi;
            IM(yq, i * R) -= RE(m, i) * bi + IM(m, i) * br;
        }
    }
}

/* The steps of the solve as separate functions per (NB, R), so that each
 * lane loop is vectorised on its own. */
typedef void blk_fn(const kblock *restrict b, const double *restrict om,
                    const double *restrict sb, double *restrict S, double *restrict yb,
                    const double *restrict yw, double *restrict piv, double *restrict mult,
                    double *restrict chk);
typedef void fwd_fn(const double *restrict m, const double *restrict bq, double *restrict yq);
typedef void back_fn(const kblock *restrict b, const double *restrict om,
                     const double *restrict xb, double *restrict yw,
                     const double *restrict piv, double *restrict chk);
typedef void body_fn(const double *restrict sb, const double *restrict S,
                     double *restrict yb, double *restrict chk);

/* The whole solve for one block of lanes: right-hand sides in the solution
 * rows on entry, solutions on return (wheel blocks with need[i] == 0 are
 * left as they were; need NULL: all). fwd NULL: the wheel blocks update
 * the body right-hand sides densely, else through k_fwd. */
static RF_INLINE void k_solve(const kplan *kp, double *ar, const unsigned char *need,
                              size_t NB, size_t R, blk_fn *blk1, blk_fn *blk2, fwd_fn *fwd,
                              body_fn *body, back_fn *back1, back_fn *back2)
{
    double *x = VEC(ar, V_X), *xb = x + (size_t)LANES * 2 * R * (kp->row[kp->body[0]]);
    size_t i;
    k_init(kp, VEC(ar, V_OM), VEC(ar, V_SB), VEC(ar, V_S), VEC(ar, V_CHK), NB);
    for (i = 0; i < kp->nblk; i++) {
        const kblock *b = &kp->blk[i];
        (b->size == 1 ? blk1 : blk2)(b, VEC(ar, V_OM), VEC(ar, V_SB), VEC(ar, V_S), xb,
                                     x + (size_t)LANES * 2 * R * b->row,
                                     VEC(ar, V_PIV + 6 * i), VEC(ar, V_M + 2 * NBMAX * b->row),
                                     VEC(ar, V_CHK));
    }
    for (i = 0; fwd && i < kp->nfwd; i++)
        fwd(VEC(ar, V_M + 2 * NBMAX * kp->fwd_row[i]),
            x + (size_t)LANES * 2 * (R * kp->fwd_row[i] + kp->fwd_q[i]),
            xb + (size_t)LANES * 2 * kp->fwd_q[i]);
    body(VEC(ar, V_SB), VEC(ar, V_S), xb, VEC(ar, V_CHK));
    for (i = 0; i < kp->nblk; i++) {
        const kblock *b = &kp->blk[i];
        if (need && !need[i]) continue;
        (b->size == 1 ? back1 : back2)(b, VEC(ar, V_OM), xb, x + (size_t)LANES * 2 * R * b->row,
                                       VEC(ar, V_PIV + 6 * i), VEC(ar, V_CHK));
    }
}

/* The steps that depend on NB and R only. */
#define RF_STEPS(NB, R)                                                                     \
    RF_HOT static void fwd_##NB##_##R(const double *restrict m, const double *restrict bq, \
                                      double *restrict yq)                                 \
    {                                                                                       \
        k_fwd(m, bq, yq, NB, R);                                                            \
    }                                                                                       \
    RF_HOT static void body_##NB##_##R(const double *restrict sb, const double *restrict S, \
                                       double *restrict yb, double *restrict chk)          \
    {                                                                                       \
        k_body(sb, S, yb, chk, NB, R);                                                      \
    }                                                                                       \
    RF_HOT static void back1_##NB##_##R(const kblock *restrict b, const double *restrict om, \
                                        const double *restrict xb, double *restrict yw,     \
                                        const double *restrict piv, double *restrict chk)  \
    {                                                                                       \
        k_back1(b, om, xb, yw, piv, chk, NB, R);                                            \
    }                                                                                       \
    RF_HOT static void back2_##NB##_##R(const kblock *restrict b, const double *restrict om, \
                                        const double *restrict xb, double *restrict yw,     \
                                        const double *restrict piv, double *restrict chk)  \
    {                                                                                       \
        k_back2(b, om, xb, yw, piv, chk, NB, R);                                            \
    }
/* A kernel: kern_NB_R_s (SP = 1, forward substitution by k_fwd: rf_frf_batch)
 * or kern_NB_R_d (SP = 0, dense: rf_frf_batch_eval, R = 1). */
typedef void kern_fn(const kplan *kp, double *ar, const unsigned char *need);
#define RF_KERNEL(NB, R, SP, X)                                                             \
    RF_HOT static void blk1_##NB##_##R##_##X(                                               \
        const kblock *restrict b, const double *restrict om, const double *restrict sb,    \
        double *restrict S, double *restrict yb, const double *restrict yw,                \
        double *restrict piv, double *restrict mult, double *restrict chk)                 \
    {                                                                                       \
        k_blk1(b, om, sb, S, yb, yw, piv, mult, chk, NB, R, SP);                            \
    }                                                                                       \
    RF_HOT static void blk2_##NB##_##R##_##X(                                               \
        const kblock *restrict b, const double *restrict om, const double *restrict sb,    \
        double *restrict S, double *restrict yb, const double *restrict yw,                \
        double *restrict piv, double *restrict mult, double *restrict chk)                 \
    {                                                                                       \
        k_blk2(b, om, sb, S, yb, yw, piv, mult, chk, NB, R, SP);                            \
    }                                                                                       \
    RF_HOT static void kern_##NB##_##R##_##X(const kplan *kp, double *ar,                  \
                                             const unsigned char *need)                    \
    {                                                                                       \
        k_solve(kp, ar, need, NB, R, blk1_##NB##_##R##_##X, blk2_##NB##_##R##_##X,          \
                SP ? fwd_##NB##_##R : NULL, body_##NB##_##R, back1_##NB##_##R,              \
                back2_##NB##_##R);                                                          \
    }
RF_STEPS(1, 1)
RF_STEPS(1, 2)
RF_STEPS(1, 3)
RF_STEPS(1, 4)
RF_STEPS(2, 1)
RF_STEPS(2, 2)
RF_STEPS(2, 3)
RF_STEPS(2, 4)
RF_STEPS(3, 1)
RF_STEPS(3, 2)
RF_STEPS(3, 3)
RF_STEPS(3, 4)
RF_KERNEL(1, 1, 1, s)
RF_KERNEL(1, 2, 1, s)
RF_KERNEL(1, 3, 1, s)
RF_KERNEL(1, 4, 1, s)
RF_KERNEL(2, 1, 1, s)
RF_KERNEL(2, 2, 1, s)
RF_KERNEL(2, 3, 1, s)
RF_KERNEL(2, 4, 1, s)
RF_KERNEL(3, 1, 1, s)
RF_KERNEL(3, 2, 1, s)
RF_KERNEL(3, 3, 1, s)
RF_KERNEL(3, 4, 1, s)
RF_KERNEL(1, 1, 0, d)
RF_KERNEL(2, 1, 0, d)
RF_KERNEL(3, 1, 0, d)
/* rf_frf_batch's kernels by body order and number of wheels, and
 * rf_frf_batch_eval's by body order */
static kern_fn *const kernels[NBMAX][RF_MAX_WHEEL] = {
    {kern_1_1_s, kern_1_2_s, kern_1_3_s, kern_1_4_s},
    {kern_2_1_s, kern_2_2_s, kern_2_3_s, kern_2_4_s},
    {kern_3_1_s, kern_3_2_s, kern_3_3_s, kern_3_4_s}};
static kern_fn *const kernels_eval[NBMAX] = {kern_1_1_d, kern_2_1_d, kern_3_1_d};

/* Did the fast path succeed on lane v? */
static int lane_ok(const double *ar, size_t v)
{
    const double *c = VEC(ar, V_CHK);
    return c[LANES * C_Q + v] >= 0.0 && c[LANES * C_FIN + v] == 0.0 &&
           c[LANES * C_PMIN + v] >= RF_FRF_PIVOT_RATIO_MIN * c[LANES * C_PMAX + v];
}

/* Load ω for frequencies f[0..cnt) into the lanes, repeating the last. */
static void blk_omega(double *ar, const double *f, size_t cnt)
{
    double *om = VEC(ar, V_OM);
    size_t v;
    for (v = 0; v < LANES; v++) om[v] = RF_TWO_PI * f[v < cnt ? v : cnt - 1];
}

static rf_status worse(rf_status a, rf_status b)
{
    if (a == RF_ESINGULAR || b == RF_ESINGULAR) return RF_ESINGULAR;
    if (a == RF_EILLCOND || b == RF_EILLCOND) return RF_EILLCOND;
    return a != RF_OK ? a : b;
}

static int all_finite(const double *f, size_t nf)
{
    size_t i;
    for (i = 0; i < nf; i++)
        if (!isfinite(f[i])) return 0;
    return 1;
}

/* d = kr + jω·cr */
static RF_INLINE void k_set(double *restrict d, const double *restrict om, double kr, double cr)
{
    size_t v;
    for (v = 0; v < LANES; v++) {
        d[v] = kr;
        d[LANES + v] = om[v] * cr;
    }
}

/* d += (kr + jω·cr)·u, u a lane vector (NULL: 1) */
static RF_INLINE void k_add(double *restrict d, const double *restrict om, double kr, double cr,
                            const double *restrict u)
{
    size_t v;
    if (!u)
        for (v = 0; v < LANES; v++) {
            d[v] += kr;
            d[LANES + v] += om[v] * cr;
        }
    else
        for (v = 0; v < LANES; v++) {
            double im = om[v] * cr;
            d[v] += kr * u[v] - im * u[LANES + v];
            d[LANES + v] += kr * u[LANES + v] + im * u[v];
        }
}

/* The solution rows of rf_frf_batch: Kr + jωCr, R = nw. */
RF_HOT static void blk_rhs_dofs(const rf_system *s, const kplan *kp, double *ar)
{
    size_t i, q, nw = s->nw;
    for (i = 0; i < s->n; i++)
        for (q = 0; q < nw; q++)
            k_set(VEC(ar, V_X + 2 * (nw * kp->row[i] + q)), VEC(ar, V_OM), s->kr[i * nw + q],
                  s->cr[i * nw + q]);
}

/* Lanes to interleaved complex output: out[v·ne + e] = vector off[e] (re,
 * then im at +LANES) of lane v, for the first cnt lanes. */
RF_HOT static void blk_scatter(const double *restrict ar, const size_t *off, size_t ne,
                               size_t cnt, double complex *restrict out)
{
    size_t v, e;
    for (e = 0; e < ne; e++) {   /* this order is 2-4 times faster than lane by lane */
        const double *src = ar + off[e];
        for (v = 0; v < cnt; v++) out[v * ne + e] = CMPLX(src[v], src[LANES + v]);
    }
}

rf_status rf_frf_batch(rf_frf *w, const double *f_hz, size_t nf, double complex *x,
                       rf_status *st)
{
    const rf_system *s;
    rf_status worst = RF_OK;
    size_t i0, n, nw, d, q, off[RF_MAX_DOF * RF_MAX_WHEEL];
    kern_fn *kern;
    if (nf == 0) return RF_OK;
    if (!w || !f_hz || !x || !all_finite(f_hz, nf)) return RF_EINVAL;
    s = &w->s;
    n = s->n;
    nw = s->nw;
    if (!w->plan.structured || nw == 0) {
        for (i0 = 0; i0 < nf; i0++) {
            rf_status r = rf_frf_dofs(w, f_hz[i0], x + i0 * n * nw);
            if (st) st[i0] = r;
            worst = worse(worst, r);
        }
        return worst;
    }
    kern = kernels[w->plan.nbody - 1][nw - 1];
    for (d = 0; d < n; d++)
        for (q = 0; q < nw; q++)
            off[d * nw + q] = (size_t)LANES * (V_X + 2 * (nw * w->plan.row[d] + q));
    for (i0 = 0; i0 < nf; i0 += LANES) {
        size_t cnt = nf - i0 < LANES ? nf - i0 : LANES, v;
        double *ar = w->arena;
        blk_omega(ar, f_hz + i0, cnt);
        blk_rhs_dofs(s, &w->plan, ar);
        kern(&w->plan, ar, NULL);
        blk_scatter(ar, off, n * nw, cnt, x + i0 * n * nw);
        for (v = 0; v < cnt; v++) {
            rf_status r = RF_OK;
            if (!lane_ok(ar, v)) {
                r = rf_frf_dofs(w, f_hz[i0 + v], x + (i0 + v) * n * nw);
                w->fallbacks++;
            } else if (rf_frf_lowfreq(w, RF_TWO_PI * f_hz[i0 + v])) {   /* not a failed check */
                r = rf_frf_dofs(w, f_hz[i0 + v], x + (i0 + v) * n * nw);
            }
            if (st) st[i0 + v] = r;
            worst = worse(worst, r);
        }
    }
    return worst;
}

/* The input's right-hand side Σ_q u_q (Kr + jωCr)[:, q] (or e_d for a
 * force), with u_q = exp(−jω delay_q) in the V_U vectors (1 when
 * undelayed), R = 1. */
RF_HOT static void blk_rhs_input(const rf_system *s, const kplan *kp, const rf_input *in,
                                 double *ar)
{
    size_t i, q, nw = s->nw;
    for (i = 0; i < s->n; i++) k_set(VEC(ar, V_X + 2 * kp->row[i]), VEC(ar, V_OM), 0.0, 0.0);
    if (rf_input_is_force(in)) {
        double fv[RF_MAX_DOF];
        rf_input_force_vector(s, in, fv);
        for (i = 0; i < s->n; i++)
            if (fv[i] != 0) k_set(VEC(ar, V_X + 2 * kp->row[i]), VEC(ar, V_OM), fv[i], 0.0);
        return;
    }
    for (q = 0; q < nw; q++) {
        if (!in->active[q]) continue;
        for (i = 0; i < s->n; i++) {
            double kr = s->kr[i * nw + q], cr = s->cr[i * nw + q];
            if (kr == 0 && cr == 0) continue;
            k_add(VEC(ar, V_X + 2 * kp->row[i]), VEC(ar, V_OM), kr, cr,
                  in->delay_s[q] == 0 ? NULL : VEC(ar, V_U + 2 * q));
        }
    }
}

/* y += (ck + jω cc)·x */
static RF_INLINE void k_term(double *restrict y, const double *restrict om,
                             const double *restrict x, double ck, double cc)
{
    size_t v;
    for (v = 0; v < LANES; v++) {
        double ci = om[v] * cc;
        y[v] += ck * x[v] - ci * x[LANES + v];
        y[LANES + v] += ck * x[LANES + v] + ci * x[v];
    }
}

/* y = (jω)^deriv [(ck + jω cc)·x + (dk + jω dc)·u] for one output, into the
 * lanes of V_Y; its finiteness joins the check. */
RF_HOT static void blk_output(const rf_system *s, const kplan *kp, const rf_input *in,
                              const rf_output *o, double *ar)
{
    const double *om = VEC(ar, V_OM);
    double *y = VEC(ar, V_Y), *fin = VEC(ar, V_CHK + C_FIN);
    size_t i, q, v;
    int k;
    for (v = 0; v < LANES; v++) y[v] = y[LANES + v] = 0.0;
    for (i = 0; i < s->n; i++)
        if (o->ck[i] != 0 || o->cc[i] != 0)
            k_term(y, om, VEC(ar, V_X + 2 * kp->row[i]), o->ck[i], o->cc[i]);
    for (q = 0; !rf_input_is_force(in) && q < s->nw; q++) {
        double dk = o->dk[q], dc = o->dc[q];
        if ((dk == 0 && dc == 0) || !in->active[q]) continue;
        if (in->delay_s[q] == 0)
            for (v = 0; v < LANES; v++) { y[v] += dk; y[LANES + v] += om[v] * dc; }
        else
            k_term(y, om, VEC(ar, V_U + 2 * q), dk, dc);
    }
    for (k = 0; k < o->deriv; k++)
        for (v = 0; v < LANES; v++) {
            double re = -y[LANES + v] * om[v];
            y[LANES + v] = y[v] * om[v];
            y[v] = re;
        }
    for (v = 0; v < LANES; v++) fin[v] += (y[v] - y[v]) + (y[LANES + v] - y[LANES + v]);
}

rf_status rf_frf_batch_eval(rf_frf *w, const rf_input *in, const rf_output *outs,
                            size_t nout, const double *f_hz, size_t nf,
                            double complex *h, rf_status *st)
{
    const rf_system *s;
    const kplan *kp;
    rf_status worst = RF_OK;
    unsigned char need[NBLK] = {0};
    size_t i0, i, j, t, q;
    kern_fn *kern;
    if (nf == 0) return RF_OK;
    if (!w || !in || (nout && (!outs || !h)) || !f_hz || !all_finite(f_hz, nf))
        return RF_EINVAL;
    s = &w->s;
    kp = &w->plan;
    if (in->force_dof >= (int)s->n || in->force_dof < RF_INPUT_FORCES || !w->arena)
        return RF_EINVAL;
    if (!kp->structured) {
        for (i0 = 0; i0 < nf; i0++) {
            rf_status r = rf_frf_eval(w, in, outs, nout, f_hz[i0], h + i0 * nout);
            if (st) st[i0] = r;
            worst = worse(worst, r);
        }
        return worst;
    }
    /* only the wheel blocks some output reads are back-substituted */
    for (i = 0; i < kp->nblk; i++)
        for (t = 0; t < kp->blk[i].size; t++)
            for (j = 0; j < nout; j++)
                if (outs[j].ck[kp->blk[i].dof[t]] != 0 || outs[j].cc[kp->blk[i].dof[t]] != 0)
                    need[i] = 1;
    kern = kernels_eval[kp->nbody - 1];
    for (i0 = 0; i0 < nf; i0 += LANES) {
        size_t cnt = nf - i0 < LANES ? nf - i0 : LANES, v;
        double *ar = w->arena;
        const double *y = VEC(ar, V_Y);
        blk_omega(ar, f_hz + i0, cnt);
        for (q = 0; !rf_input_is_force(in) && q < s->nw; q++) {
            double *u = VEC(ar, V_U + 2 * q);
            const double *om = VEC(ar, V_OM);
            if (!in->active[q] || in->delay_s[q] == 0) continue;
            for (v = 0; v < LANES; v++) {
                double ph = -om[v] * in->delay_s[q];
                u[v] = cos(ph);
                u[LANES + v] = sin(ph);
            }
        }
        blk_rhs_input(s, kp, in, ar);
        kern(kp, ar, need);
        for (j = 0; j < nout; j++) {
            double *out = (double *)(h + i0 * nout + j);
            blk_output(s, kp, in, &outs[j], ar);
            for (v = 0; v < cnt; v++) {
                out[2 * nout * v] = y[v];
                out[2 * nout * v + 1] = y[LANES + v];
            }
        }
        for (v = 0; v < cnt; v++) {
            rf_status r = RF_OK;
            if (!lane_ok(ar, v)) {
                r = rf_frf_eval(w, in, outs, nout, f_hz[i0 + v], h + (i0 + v) * nout);
                w->fallbacks++;
            } else if (!rf_input_is_force(in) && rf_frf_lowfreq(w, RF_TWO_PI * f_hz[i0 + v])) {
                r = rf_frf_eval(w, in, outs, nout, f_hz[i0 + v], h + (i0 + v) * nout);
            }
            if (st) st[i0 + v] = r;
            worst = worse(worst, r);
        }
    }
    return worst;
}
