/* ridefrf — frequency response: a dense complex LU per frequency (the
 * reference), and a batch path that eliminates the wheel blocks and
 * vectorises across frequencies (frf.h). */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/frf.h"
#include "ridefrf/linalg.h"
#include "internal.h"

/* Below this reciprocal pivot ratio the solve has lost more than ~12 of the
 * 16 decimal digits, so results are reported as ill-conditioned. */
#define RF_FRF_RCOND_WARN 1e-12

/* Batch path data; the code is at the end of the file. */
/* See frf.h for the method. The LU of A(ω) in a fixed order is compiled,
 * once per workspace, into a list of operations on "slots": each slot is
 * one complex quantity for RF_FRF_LANES frequencies (re[L] then im[L]).
 * Every operation is  d = (d or 0) − Σ a_t·b_t, optionally followed by a
 * threshold check, a scaling by a reciprocal pivot, the reciprocal itself
 * and a finiteness test; the inner loops run over the lanes. */

#define LANES RF_FRF_LANES
#define NSLOT 120          /* fixed slots + 49 matrix + 28 right-hand sides */
#define NOP_LU 64          /* at most n² entries */
#define NOP_SOLVE 128      /* forward and back substitution, n·nw each */
#define NTERM 640          /* (a, b) pairs over all operations */

enum { F_INIT = 1, F_SCALE = 2, F_CHECK = 4, F_RECIP = 8, F_FIN = 16 };
/* fixed slots */
enum { S_OM = 0, S_Q = 1, S_PR = 2, S_SCALE = 3, S_RECIP = S_SCALE + RF_MAX_DOF,
       S_U = S_RECIP + RF_MAX_DOF, S_FREE = S_U + RF_MAX_WHEEL };

typedef struct {
    unsigned char d, r, flags, si, sk, piv;
    unsigned short t0, nt;
} bop;

typedef struct {
    size_t nops, nterms;
    bop ops[NOP_SOLVE];
    unsigned char terms[2 * NTERM];
} bprog;

typedef struct {
    int structured;
    size_t nbody, nslot;
    size_t ord[RF_MAX_DOF], pos[RF_MAX_DOF];  /* position -> DOF, DOF -> position */
    unsigned char as[RF_MAX_DOF][RF_MAX_DOF]; /* slot of L\U entry (positions), 0 = none */
    unsigned char orig[RF_MAX_DOF][RF_MAX_DOF];
    size_t nent;                              /* assembled entries of A */
    unsigned char ent_slot[RF_MAX_DOF * RF_MAX_DOF], ent_row[RF_MAX_DOF * RF_MAX_DOF];
    unsigned short ent_src[RF_MAX_DOF * RF_MAX_DOF];
    bprog lu;
} bplan;

struct rf_frf {
    rf_system s;
    double complex a[RF_MAX_DOF * RF_MAX_DOF];
    double complex x[RF_MAX_DOF * RF_MAX_WHEEL];
    size_t perm[RF_MAX_DOF];
    double rcond;
    bplan plan;          /* batch path: elimination order and LU program */
    bprog solve;         /* its current solve program */
    int solve_dofs;      /* solve holds rf_frf_batch's program */
    unsigned char dofs_bs[RF_MAX_DOF][RF_MAX_WHEEL];
    unsigned char scat[RF_MAX_DOF * RF_MAX_WHEEL]; /* slot of x[d·nw + q] */
    size_t fallbacks;
    double *arena;       /* NSLOT slots of 2·LANES doubles */
};

static void plan_build(rf_frf *w);

rf_frf *rf_frf_alloc(const rf_system *s)
{
    rf_frf *w;
    if (!s || s->n == 0 || s->n > RF_MAX_DOF || s->nw > RF_MAX_WHEEL) return NULL;
    w = calloc(1, sizeof *w);
    if (!w) return NULL;
    w->s = *s;
    w->arena = calloc(NSLOT * 2 * LANES, sizeof(double));
    if (!w->arena) { free(w); return NULL; }
    plan_build(w);
    return w;
}

void rf_frf_free(rf_frf *w)
{
    if (w) free(w->arena);
    free(w);
}

double rf_frf_rcond(const rf_frf *w) { return w->rcond; }

/* Factor K − ω²M + jωC into the workspace. */
static rf_status factor(rf_frf *w, double om)
{
    const rf_system *s = &w->s;
    size_t i, nn = s->n * s->n;
    rf_status st;
    for (i = 0; i < nn; i++)
        w->a[i] = CMPLX(s->k[i] - om * om * s->m[i], om * s->c[i]);
    st = rf_linalg_lu_decomp(s->n, w->a, w->perm, &w->rcond);
    if (st == RF_OK && w->rcond < RF_FRF_RCOND_WARN) st = RF_EILLCOND;
    return st;
}

rf_status rf_frf_dofs(rf_frf *w, double f_hz, double complex *x)
{
    const rf_system *s = &w->s;
    double om = RF_TWO_PI * f_hz;
    size_t i, n = s->n * s->nw;
    rf_status st = factor(w, om);
    if (st == RF_ESINGULAR) {
        for (i = 0; i < n; i++) x[i] = CMPLX(NAN, NAN);
        return st;
    }
    for (i = 0; i < n; i++) x[i] = CMPLX(s->kr[i], om * s->cr[i]);
    rf_linalg_lu_solve(s->n, w->a, w->perm, s->nw, x);
    return st;
}

rf_status rf_frf_eval(rf_frf *w, const rf_input *in, const rf_output *outs,
                      size_t nout, double f_hz, double complex *h)
{
    const rf_system *s = &w->s;
    double om = RF_TWO_PI * f_hz;
    double complex u[RF_MAX_WHEEL] = {0}, xd[RF_MAX_DOF] = {0};
    size_t i, j, q, n = s->n, nw = s->nw;
    rf_status st;

    if (in->force_dof >= 0) {
        st = factor(w, om);
        if (st != RF_ESINGULAR) {
            xd[in->force_dof] = 1.0;
            rf_linalg_lu_solve(n, w->a, w->perm, 1, xd);
        }
    } else {
        st = rf_frf_dofs(w, f_hz, w->x);
        for (q = 0; q < nw; q++)
            if (in->active[q]) u[q] = cexp(CMPLX(0.0, -om * in->delay_s[q]));
        for (i = 0; i < n; i++)
            for (q = 0; q < nw; q++) xd[i] += w->x[i * nw + q] * u[q];
    }
    for (j = 0; j < nout; j++) {
        const rf_output *o = &outs[j];
        double complex y = 0, jw = CMPLX(0.0, om);
        if (st == RF_ESINGULAR) { h[j] = CMPLX(NAN, NAN); continue; }
        for (i = 0; i < n; i++)
            if (o->ck[i] != 0 || o->cc[i] != 0) y += CMPLX(o->ck[i], om * o->cc[i]) * xd[i];
        for (q = 0; q < nw; q++)
            if (o->dk[q] != 0 || o->dc[q] != 0) y += CMPLX(o->dk[q], om * o->dc[q]) * u[q];
        for (i = 0; i < (size_t)o->deriv; i++) y *= jw;
        h[j] = y;
    }
    return st;
}

/* ======================================================= batch path ==== */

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

#define SLOT(ar, k) ((ar) + (size_t)2 * LANES * (k))

/* Structural pattern of A: entry (i, j) of M, C or K non-zero, or i == j. */
static int nz(const rf_system *s, size_t i, size_t j)
{
    size_t k = i * s->n + j;
    return i == j || s->m[k] != 0 || s->c[k] != 0 || s->k[k] != 0;
}

static int op_begin(bprog *g, size_t d, size_t r, unsigned flags, size_t si, size_t sk,
                    size_t piv)
{
    bop *o;
    if (g->nops >= NOP_SOLVE) return -1;
    o = &g->ops[g->nops++];
    o->d = (unsigned char)d;
    o->r = (unsigned char)r;
    o->flags = (unsigned char)flags;
    o->si = (unsigned char)si;
    o->sk = (unsigned char)sk;
    o->piv = (unsigned char)piv;
    o->t0 = (unsigned short)g->nterms;
    o->nt = 0;
    return 0;
}

static int op_term(bprog *g, size_t a, size_t b)
{
    if (g->nterms >= NTERM) return -1;
    g->terms[2 * g->nterms] = (unsigned char)a;
    g->terms[2 * g->nterms + 1] = (unsigned char)b;
    g->nterms++;
    g->ops[g->nops - 1].nt++;
    return 0;
}

/* Doolittle LU of A in the order pl->ord without pivoting, symbolically:
 * entry (i, j) (positions) is computed once, at step min(i, j), as
 *   u_kj = a_kj − Σ_{p<k} l_kp u_pj,   l_ik = (a_ik − Σ_{p<k} l_ip u_pk) / u_kk,
 * keeping only structurally non-zero terms; fill-in gets a fresh slot.
 * Returns the program's cost (operations plus terms), SIZE_MAX on overflow. */
static size_t plan_lu(const rf_system *s, bplan *pl)
{
    size_t n = s->n, i, j, k, p, next = S_FREE;
    bprog *g = &pl->lu;
    int bad = 0;
    memset(pl->as, 0, sizeof pl->as);
    memset(pl->orig, 0, sizeof pl->orig);
    g->nops = g->nterms = 0;
    pl->nent = 0;
    for (i = 0; i < n; i++) pl->pos[pl->ord[i]] = i;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            if (nz(s, pl->ord[i], pl->ord[j])) {
                pl->as[i][j] = (unsigned char)next++;
                pl->orig[i][j] = 1;
                pl->ent_slot[pl->nent] = pl->as[i][j];
                pl->ent_row[pl->nent] = (unsigned char)i;
                pl->ent_src[pl->nent] = (unsigned short)(pl->ord[i] * n + pl->ord[j]);
                pl->nent++;
            }
    for (k = 0; k < n; k++) {
        for (j = k; j < n; j++) {
            size_t nt = 0;
            unsigned flags;
            for (p = 0; p < k; p++) nt += pl->as[k][p] && pl->as[p][j];
            if (j > k && nt == 0) continue;   /* zero, or the original entry */
            if (!pl->as[k][j]) pl->as[k][j] = (unsigned char)next++;
            flags = (pl->orig[k][j] ? F_INIT : 0) | (j == k ? F_RECIP : 0);
            bad |= op_begin(g, pl->as[k][j], S_RECIP + k, flags, 0, 0, 0);
            for (p = 0; p < k; p++)
                if (pl->as[k][p] && pl->as[p][j]) bad |= op_term(g, pl->as[k][p], pl->as[p][j]);
        }
        for (i = k + 1; i < n; i++) {
            size_t nt = 0;
            for (p = 0; p < k; p++) nt += pl->as[i][p] && pl->as[p][k];
            if (!pl->as[i][k] && nt == 0) continue;
            if (!pl->as[i][k]) pl->as[i][k] = (unsigned char)next++;
            bad |= op_begin(g, pl->as[i][k], S_RECIP + k,
                            (pl->orig[i][k] ? F_INIT : 0) | F_SCALE | F_CHECK, S_SCALE + i,
                            S_SCALE + k, pl->as[k][k]);
            for (p = 0; p < k; p++)
                if (pl->as[i][p] && pl->as[p][k]) bad |= op_term(g, pl->as[i][p], pl->as[p][k]);
        }
    }
    pl->nslot = next;
    return bad ? SIZE_MAX : g->nops + g->nterms;
}

/* Forward (unit L) and back (U) substitution for nrhs right-hand sides whose
 * non-zero initial entries (positions) are bpat; bs receives each entry's
 * slot (0: structurally zero). Back substitution computes only the
 * positions in need and those they depend on (need is updated). Slots are
 * taken from *next. Returns the cost, SIZE_MAX on overflow. */
static size_t plan_solve(const bplan *pl, size_t n, size_t nrhs,
                         unsigned char bpat[RF_MAX_DOF][RF_MAX_WHEEL],
                         unsigned char need[RF_MAX_DOF],
                         unsigned char bs[RF_MAX_DOF][RF_MAX_WHEEL], size_t *next, bprog *g)
{
    size_t i, j, k, q;
    int bad = 0;
    g->nops = g->nterms = 0;
    for (i = 0; i < n; i++)
        for (q = 0; q < nrhs; q++) bs[i][q] = bpat[i][q] ? (unsigned char)(*next)++ : 0;
    for (i = 0; i < n; i++)
        for (q = 0; q < nrhs; q++) {
            size_t nt = 0;
            for (j = 0; j < i; j++) nt += pl->as[i][j] && bs[j][q];
            if (nt == 0) continue;
            if (!bs[i][q] && nt) bs[i][q] = (unsigned char)(*next)++;
            bad |= op_begin(g, bs[i][q], 0, bpat[i][q] ? F_INIT : 0, 0, 0, 0);
            for (j = 0; j < i; j++)
                if (pl->as[i][j] && bs[j][q]) bad |= op_term(g, pl->as[i][j], bs[j][q]);
        }
    for (k = 0; k < n; k++)
        if (need[k])
            for (j = k + 1; j < n; j++)
                if (pl->as[k][j]) need[j] = 1;
    for (k = n; k-- > 0;) {
        if (!need[k]) continue;
        for (q = 0; q < nrhs; q++) {
            size_t nt = 0;
            unsigned flags = F_SCALE | F_FIN;
            for (j = k + 1; j < n; j++) nt += pl->as[k][j] && bs[j][q];
            if (!bs[k][q] && nt == 0) continue;
            if (bs[k][q]) flags |= F_INIT;
            else bs[k][q] = (unsigned char)(*next)++;
            bad |= op_begin(g, bs[k][q], S_RECIP + k, flags, 0, 0, 0);
            for (j = k + 1; j < n; j++)
                if (pl->as[k][j] && bs[j][q]) bad |= op_term(g, pl->as[k][j], bs[j][q]);
        }
    }
    if (*next > NSLOT) bad = 1;
    return bad ? SIZE_MAX : g->nops + g->nterms;
}

/* Right-hand-side pattern of rf_frf_batch: column q of Kr + jωCr. */
static void dofs_pattern(const rf_system *s, const bplan *pl,
                         unsigned char bpat[RF_MAX_DOF][RF_MAX_WHEEL])
{
    size_t i, q;
    memset(bpat, 0, sizeof(unsigned char) * RF_MAX_DOF * RF_MAX_WHEEL);
    for (i = 0; i < s->n; i++)
        for (q = 0; q < s->nw; q++)
            bpat[pl->pos[i]][q] = s->kr[i * s->nw + q] != 0 || s->cr[i * s->nw + q] != 0;
}

/* Choose the wheel set W: every DOF of W has at most one neighbour in W (so
 * W falls into 1- and 2-DOF blocks) and at most RF_FRF_MAX_BODY DOFs remain.
 * Most blocks first; among those the cheapest LU plus solve for every wheel
 * input, then fewer 2-DOF blocks, then higher DOF numbers (the quarter car
 * eliminates zu, not zs). All 2ⁿ subsets are tried (n <= 7). */
static void plan_build(rf_frf *w)
{
    const rf_system *s = &w->s;
    size_t n = s->n, best_cost = SIZE_MAX, best_pair = 0, best_nw = 0, best_blocks = 0;
    unsigned best_mask = 0, mask;
    static const unsigned char all[RF_MAX_DOF] = {1, 1, 1, 1, 1, 1, 1};
    bplan cand;
    bprog scratch;
    w->plan.structured = 0;
    w->plan.nbody = n;
    for (mask = 1; mask < (1u << n); mask++) {
        size_t nwh = 0, npair = 0, i, j, o = 0, cost, next;
        unsigned char placed[RF_MAX_DOF] = {0}, bpat[RF_MAX_DOF][RF_MAX_WHEEL],
                      need[RF_MAX_DOF], bs[RF_MAX_DOF][RF_MAX_WHEEL];
        size_t partner[RF_MAX_DOF];
        int ok = 1;
        for (i = 0; i < n; i++) {
            size_t deg = 0;
            if (!(mask >> i & 1u)) continue;
            nwh++;
            partner[i] = n;
            for (j = 0; j < n; j++)
                if (j != i && (mask >> j & 1u) && (nz(s, i, j) || nz(s, j, i))) {
                    deg++;
                    partner[i] = j;
                }
            if (deg > 1) ok = 0;
            npair += deg;
        }
        npair /= 2;
        if (!ok || n - nwh > RF_FRF_MAX_BODY) continue;
        for (i = 0; i < n; i++) {
            if (!(mask >> i & 1u) || placed[i]) continue;
            cand.ord[o++] = i;
            placed[i] = 1;
            if (partner[i] < n && !placed[partner[i]]) {
                cand.ord[o++] = partner[i];
                placed[partner[i]] = 1;
            }
        }
        for (i = 0; i < n; i++)
            if (!(mask >> i & 1u)) cand.ord[o++] = i;
        cost = plan_lu(s, &cand);
        if (cost == SIZE_MAX) continue;
        dofs_pattern(s, &cand, bpat);
        memcpy(need, all, sizeof need);
        next = cand.nslot;
        j = plan_solve(&cand, n, s->nw, bpat, need, bs, &next, &scratch);
        if (j == SIZE_MAX) continue;
        cost += j;
        /* blocks = nwh − npair */
        if (nwh - npair > best_blocks ||
            (nwh - npair == best_blocks &&
             (cost < best_cost || (cost == best_cost && npair <= best_pair)))) {
            best_blocks = nwh - npair;
            best_cost = cost;
            best_pair = npair;
            best_nw = nwh;
            best_mask = mask;
            w->plan = cand;
        }
    }
    if (best_mask) {
        w->plan.structured = 1;
        w->plan.nbody = n - best_nw;
    }
}

size_t rf_frf_batch_order(const rf_frf *w) { return w->plan.nbody; }
size_t rf_frf_batch_fallbacks(const rf_frf *w) { return w->fallbacks; }

/* ---------------------------------------------------------- kernels ---- */

/* Lane loops. Each is a function of restrict pointers so that the
 * compiler knows the slots are disjoint and vectorises it; they are inlined
 * into the kernels (and into each of their target clones). */
static inline void k_entry(double *restrict d, double *restrict sc, const double *restrict om,
                           double kk, double mm, double cc)
{
    size_t v;
    for (v = 0; v < LANES; v++) {
        double re = kk - om[v] * om[v] * mm, im = om[v] * cc;
        double a = fabs(re) + fabs(im);
        d[v] = re;
        d[LANES + v] = im;
        sc[v] = a > sc[v] ? a : sc[v];
    }
}

/* The helpers below work on CHUNK lanes starting at lane c: x (xr, xi) is
 * the chunk's accumulator, slot pointers are already offset by c, and a0 is
 * the arena offset by c (for the fixed slots S_Q and S_PR). */
#define CHUNK 8

/* x −= a·b */
static inline void k_dot(double *restrict xr, double *restrict xi, const double *restrict a,
                         const double *restrict b)
{
    size_t v;
    for (v = 0; v < CHUNK; v++) {
        double pre = a[v] * b[v] - a[LANES + v] * b[LANES + v];
        double pim = a[v] * b[LANES + v] + a[LANES + v] * b[v];
        xr[v] -= pre;
        xi[v] -= pim;
    }
}

/* threshold test: q = min(q, |p|·s_i − τ·|x|·s_k), −1 if that is NaN */
static inline void k_check(double *restrict a0, const double *restrict p,
                           const double *restrict si, const double *restrict sk,
                           const double *restrict xr, const double *restrict xi)
{
    double *q = SLOT(a0, S_Q);
    size_t v;
    for (v = 0; v < CHUNK; v++) {
        double m = (fabs(p[v]) + fabs(p[LANES + v])) * si[v] -
                   RF_FRF_PIVOT_THRESHOLD * (fabs(xr[v]) + fabs(xi[v])) * sk[v];
        double qq = m < q[v] ? m : q[v];
        q[v] = m == m ? qq : -1.0;
    }
}

/* x ·= r */
static inline void k_scale(double *restrict xr, double *restrict xi, const double *restrict r)
{
    size_t v;
    for (v = 0; v < CHUNK; v++) {
        double re = xr[v] * r[v] - xi[v] * r[LANES + v];
        double im = xr[v] * r[LANES + v] + xi[v] * r[v];
        xr[v] = re;
        xi[v] = im;
    }
}

/* r = 1/x; a pivot whose |x|² is not a normal double fails the check; the
 * pivot range (S_PR) gets |x| */
static inline void k_recip(double *restrict r, double *restrict a0,
                           const double *restrict xr, const double *restrict xi)
{
    double *q = SLOT(a0, S_Q), *pr = SLOT(a0, S_PR);
    size_t v;
    for (v = 0; v < CHUNK; v++) {
        double den = xr[v] * xr[v] + xi[v] * xi[v];
        double inv = 1.0 / den, m = fabs(xr[v]) + fabs(xi[v]);
        int fine = den >= DBL_MIN && den <= DBL_MAX;
        r[v] = xr[v] * inv;
        r[LANES + v] = -xi[v] * inv;
        q[v] = fine ? q[v] : -1.0;
        pr[v] = m < pr[v] ? m : pr[v];
        pr[LANES + v] = m > pr[LANES + v] ? m : pr[LANES + v];
    }
}

/* fin (the imaginary half of S_Q) += (x − x): stays 0 while x is finite */
static inline void k_fin(double *restrict a0, const double *restrict xr,
                         const double *restrict xi)
{
    double *fin = SLOT(a0, S_Q) + LANES;
    size_t v;
    for (v = 0; v < CHUNK; v++) fin[v] += (xr[v] - xr[v]) + (xi[v] - xi[v]);
}

/* ω per lane, A's entries, row scales s_i = max_j |re a_ij| + |im a_ij|, and
 * the check accumulators. */
RF_HOT static void blk_assemble(const rf_system *s, const bplan *pl, double *restrict ar)
{
    double *q = SLOT(ar, S_Q), *pr = SLOT(ar, S_PR);
    size_t e, v, i;
    for (i = 0; i < s->n; i++) {
        double *sc = SLOT(ar, S_SCALE + i);
        for (v = 0; v < LANES; v++) sc[v] = 0.0;
    }
    for (e = 0; e < pl->nent; e++)
        k_entry(SLOT(ar, pl->ent_slot[e]), SLOT(ar, S_SCALE + pl->ent_row[e]), SLOT(ar, S_OM),
                s->k[pl->ent_src[e]], s->m[pl->ent_src[e]], s->c[pl->ent_src[e]]);
    for (v = 0; v < LANES; v++) {
        q[v] = INFINITY;        /* smallest threshold margin */
        q[LANES + v] = 0.0;     /* sum of (x − x): 0 while all results are finite */
        pr[v] = INFINITY;       /* smallest pivot */
        pr[LANES + v] = 0.0;    /* largest pivot */
    }
}

/* Run a program: for each operation d = (d or 0) − Σ a_t·b_t, then the
 * threshold test, the scaling by a reciprocal pivot, the reciprocal of a
 * pivot (with the pivot range) and the finiteness test its flags ask for. */
RF_HOT static void blk_run(double *restrict ar, const bprog *g)
{
    size_t o, t, v, c;
    for (o = 0; o < g->nops; o++) {
        const bop *op = &g->ops[o];
        const unsigned char *tm = g->terms + 2 * op->t0;
        unsigned flags = op->flags;
        double *d = SLOT(ar, op->d), *r = SLOT(ar, op->r);
        const double *piv = SLOT(ar, op->piv), *si = SLOT(ar, op->si), *sk = SLOT(ar, op->sk);
        /* CHUNK lanes at a time, so the sums stay in registers */
        for (c = 0; c < LANES; c += CHUNK) {
            double xr[CHUNK], xi[CHUNK];
            if (flags & F_INIT)
                for (v = 0; v < CHUNK; v++) { xr[v] = d[c + v]; xi[v] = d[LANES + c + v]; }
            else
                for (v = 0; v < CHUNK; v++) xr[v] = xi[v] = 0.0;
            for (t = 0; t < op->nt; t++)
                k_dot(xr, xi, SLOT(ar, tm[2 * t]) + c, SLOT(ar, tm[2 * t + 1]) + c);
            if (flags & F_CHECK) k_check(ar + c, piv + c, si + c, sk + c, xr, xi);
            if (flags & F_SCALE) k_scale(xr, xi, r + c);
            for (v = 0; v < CHUNK; v++) { d[c + v] = xr[v]; d[LANES + c + v] = xi[v]; }
            if (flags & F_RECIP) k_recip(r + c, ar + c, xr, xi);
            if (flags & F_FIN) k_fin(ar + c, xr, xi);
        }
    }
}

/* Did the fast path succeed on lane v? */
static int lane_ok(const double *ar, size_t v)
{
    const double *q = SLOT(ar, S_Q), *pr = SLOT(ar, S_PR);
    return q[v] >= 0.0 && q[LANES + v] == 0.0 &&
           pr[v] >= RF_FRF_PIVOT_RATIO_MIN * pr[LANES + v];
}

/* Load ω for frequencies f[0..cnt) into the lanes, repeating the last. */
static void blk_omega(double *ar, const double *f, size_t cnt)
{
    double *om = SLOT(ar, S_OM);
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

/* Column q of Kr + jωCr into the right-hand-side slots. */
RF_HOT static void blk_rhs_dofs(const rf_system *s, const bplan *pl,
                                unsigned char bs[RF_MAX_DOF][RF_MAX_WHEEL],
                                double *restrict ar)
{
    const double *om = SLOT(ar, S_OM);
    size_t i, q, v;
    for (i = 0; i < s->n; i++)
        for (q = 0; q < s->nw; q++) {
            double kr = s->kr[i * s->nw + q], cr = s->cr[i * s->nw + q], *d;
            if (kr == 0 && cr == 0) continue;
            d = SLOT(ar, bs[pl->pos[i]][q]);
            for (v = 0; v < LANES; v++) { d[v] = kr; d[LANES + v] = om[v] * cr; }
        }
}

/* Lanes to interleaved complex output: out[v·ne + e] = slot sl[e], lane v
 * (0 for slot 0), for the first cnt lanes. */
RF_HOT static void blk_scatter(const double *restrict ar, const unsigned char *sl, size_t ne,
                               size_t cnt, double complex *restrict out)
{
    size_t v, e;
    for (v = 0; v < cnt; v++)
        for (e = 0; e < ne; e++) {
            const double *src = SLOT(ar, sl[e]);
            out[v * ne + e] = sl[e] ? CMPLX(src[v], src[LANES + v]) : 0.0;
        }
}

rf_status rf_frf_batch(rf_frf *w, const double *f_hz, size_t nf, double complex *x,
                       rf_status *st)
{
    const rf_system *s;
    rf_status worst = RF_OK;
    size_t i0, n, nw;
    if (nf == 0) return RF_OK;
    if (!w || !f_hz || !x || !all_finite(f_hz, nf)) return RF_EINVAL;
    s = &w->s;
    n = s->n;
    nw = s->nw;
    if (!w->plan.structured) {
        for (i0 = 0; i0 < nf; i0++) {
            rf_status r = rf_frf_dofs(w, f_hz[i0], x + i0 * n * nw);
            if (st) st[i0] = r;
            worst = worse(worst, r);
        }
        return worst;
    }
    if (!w->solve_dofs) {
        unsigned char bpat[RF_MAX_DOF][RF_MAX_WHEEL], need[RF_MAX_DOF];
        size_t next = w->plan.nslot, d, q;
        memset(need, 1, sizeof need);
        dofs_pattern(s, &w->plan, bpat);
        plan_solve(&w->plan, n, nw, bpat, need, w->dofs_bs, &next, &w->solve);
        for (d = 0; d < n; d++)
            for (q = 0; q < nw; q++) w->scat[d * nw + q] = w->dofs_bs[w->plan.pos[d]][q];
        w->solve_dofs = 1;
    }
    for (i0 = 0; i0 < nf; i0 += LANES) {
        size_t cnt = nf - i0 < LANES ? nf - i0 : LANES, v;
        double *ar = w->arena;
        blk_omega(ar, f_hz + i0, cnt);
        blk_assemble(s, &w->plan, ar);
        blk_run(ar, &w->plan.lu);
        blk_rhs_dofs(s, &w->plan, w->dofs_bs, ar);
        blk_run(ar, &w->solve);
        blk_scatter(ar, w->scat, n * nw, cnt, x + i0 * n * nw);
        for (v = 0; v < cnt; v++) {
            rf_status r = RF_OK;
            if (!lane_ok(ar, v)) {
                r = rf_frf_dofs(w, f_hz[i0 + v], x + (i0 + v) * n * nw);
                w->fallbacks++;
            }
            if (st) st[i0 + v] = r;
            worst = worse(worst, r);
        }
    }
    return worst;
}

/* The input's right-hand side Σ_q u_q (Kr + jωCr)[:, q] (or e_d for a
 * force), with u_q = exp(−jω delay_q) in the S_U slots (1 when undelayed). */
RF_HOT static void blk_rhs_input(const rf_system *s, const bplan *pl, const rf_input *in,
                                 unsigned char bs[RF_MAX_DOF][RF_MAX_WHEEL],
                                 double *restrict ar)
{
    const double *om = SLOT(ar, S_OM);
    size_t i, q, v;
    for (i = 0; i < s->n; i++) {
        double *d;
        if (!bs[pl->pos[i]][0]) continue;
        d = SLOT(ar, bs[pl->pos[i]][0]);
        for (v = 0; v < LANES; v++) d[v] = d[LANES + v] = 0.0;
    }
    if (in->force_dof >= 0) {
        double *d = SLOT(ar, bs[pl->pos[in->force_dof]][0]);
        for (v = 0; v < LANES; v++) d[v] = 1.0;
        return;
    }
    for (q = 0; q < s->nw; q++) {
        const double *u = SLOT(ar, S_U + q);
        if (!in->active[q]) continue;
        for (i = 0; i < s->n; i++) {
            double kr = s->kr[i * s->nw + q], cr = s->cr[i * s->nw + q], *d;
            if (kr == 0 && cr == 0) continue;
            d = SLOT(ar, bs[pl->pos[i]][0]);
            if (in->delay_s[q] == 0)
                for (v = 0; v < LANES; v++) { d[v] += kr; d[LANES + v] += om[v] * cr; }
            else
                for (v = 0; v < LANES; v++) {
                    double im = om[v] * cr;
                    d[v] += kr * u[v] - im * u[LANES + v];
                    d[LANES + v] += kr * u[LANES + v] + im * u[v];
                }
        }
    }
}

/* y = (jω)^deriv [(ck + jω cc)·x + (dk + jω dc)·u] for one output, into the
 * lanes of slot y; its finiteness joins the check. */
RF_HOT static void blk_output(const rf_system *s, const bplan *pl, const rf_input *in,
                              const rf_output *o,
                              unsigned char bs[RF_MAX_DOF][RF_MAX_WHEEL],
                              double *restrict ar, double *restrict y)
{
    const double *om = SLOT(ar, S_OM);
    double *fin = SLOT(ar, S_Q) + LANES;
    size_t i, q, v;
    int k;
    for (v = 0; v < LANES; v++) y[v] = y[LANES + v] = 0.0;
    for (i = 0; i < s->n; i++) {
        const double *x;
        double ck = o->ck[i], cc = o->cc[i];
        if ((ck == 0 && cc == 0) || !bs[pl->pos[i]][0]) continue;
        x = SLOT(ar, bs[pl->pos[i]][0]);
        for (v = 0; v < LANES; v++) {
            double ci = om[v] * cc;
            y[v] += ck * x[v] - ci * x[LANES + v];
            y[LANES + v] += ck * x[LANES + v] + ci * x[v];
        }
    }
    for (q = 0; in->force_dof < 0 && q < s->nw; q++) {
        const double *u = SLOT(ar, S_U + q);
        double dk = o->dk[q], dc = o->dc[q];
        if ((dk == 0 && dc == 0) || !in->active[q]) continue;
        if (in->delay_s[q] == 0)
            for (v = 0; v < LANES; v++) { y[v] += dk; y[LANES + v] += om[v] * dc; }
        else
            for (v = 0; v < LANES; v++) {
                double ci = om[v] * dc;
                y[v] += dk * u[v] - ci * u[LANES + v];
                y[LANES + v] += dk * u[LANES + v] + ci * u[v];
            }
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
    rf_status worst = RF_OK;
    unsigned char bpat[RF_MAX_DOF][RF_MAX_WHEEL] = {{0}}, need[RF_MAX_DOF] = {0},
                  bs[RF_MAX_DOF][RF_MAX_WHEEL];
    size_t i0, i, j, q, next;
    if (nf == 0) return RF_OK;
    if (!w || !in || (nout && (!outs || !h)) || !f_hz || !all_finite(f_hz, nf))
        return RF_EINVAL;
    s = &w->s;
    if (in->force_dof >= (int)s->n) return RF_EINVAL;
    if (!w->plan.structured) {
        for (i0 = 0; i0 < nf; i0++) {
            rf_status r = rf_frf_eval(w, in, outs, nout, f_hz[i0], h + i0 * nout);
            if (st) st[i0] = r;
            worst = worse(worst, r);
        }
        return worst;
    }
    for (i = 0; i < s->n; i++) {
        for (j = 0; j < nout; j++)
            if (outs[j].ck[i] != 0 || outs[j].cc[i] != 0) need[w->plan.pos[i]] = 1;
        if (in->force_dof < 0) {
            for (q = 0; q < s->nw; q++)
                if (in->active[q] && (s->kr[i * s->nw + q] != 0 || s->cr[i * s->nw + q] != 0))
                    bpat[w->plan.pos[i]][0] = 1;
        }
    }
    if (in->force_dof >= 0) bpat[w->plan.pos[in->force_dof]][0] = 1;
    next = w->plan.nslot;
    plan_solve(&w->plan, s->n, 1, bpat, need, bs, &next, &w->solve);
    w->solve_dofs = 0;
    for (i0 = 0; i0 < nf; i0 += LANES) {
        size_t cnt = nf - i0 < LANES ? nf - i0 : LANES, v;
        double *ar = w->arena, y[2 * LANES];
        blk_omega(ar, f_hz + i0, cnt);
        for (q = 0; in->force_dof < 0 && q < s->nw; q++) {
            double *u = SLOT(ar, S_U + q);
            const double *om = SLOT(ar, S_OM);
            if (!in->active[q] || in->delay_s[q] == 0) continue;
            for (v = 0; v < LANES; v++) {
                double ph = -om[v] * in->delay_s[q];
                u[v] = cos(ph);
                u[LANES + v] = sin(ph);
            }
        }
        blk_assemble(s, &w->plan, ar);
        blk_run(ar, &w->plan.lu);
        blk_rhs_input(s, &w->plan, in, bs, ar);
        blk_run(ar, &w->solve);
        for (j = 0; j < nout; j++) {
            double *out = (double *)(h + i0 * nout + j);
            blk_output(s, &w->plan, in, &outs[j], bs, ar, y);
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
            }
            if (st) st[i0 + v] = r;
            worst = worse(worst, r);
        }
    }
    return worst;
}
