/* ridefrf — the frequency-response workspace shared by the engine's two
 * paths: the dense reference (frf.c) and the structured batch kernels
 * (frf_batch.c). Private to src/engine. */
#ifndef RIDEFRF_ENGINE_FRF_IMPL_H
#define RIDEFRF_ENGINE_FRF_IMPL_H

#include <complex.h>
#include <stddef.h>
#include "ridefrf/frf.h"

/* Batch path data (frf_batch.c). */
#define LANES RF_FRF_LANES
#define NBMAX RF_FRF_MAX_BODY
#define NBLK (RF_MAX_DOF - 1)   /* wheel blocks: at least one body DOF remains */

/* One entry of A(ω) = K − ω²M + jωC: k − ω²m + jωc. */
typedef struct {
    double k, m, c;
} kcoef;

/* A wheel block of one or two DOFs and its coupling to the body. */
typedef struct {
    size_t size, dof[2];
    size_t row;              /* its first row in the solution rows (V_X) */
    kcoef a[2][2];           /* the block */
    kcoef wb[2][NBMAX];      /* its rows, body columns */
    kcoef bw[NBMAX][2];      /* body rows, its columns */
} kblock;

typedef struct {
    int structured;
    size_t nbody, nblk;
    size_t body[NBMAX];              /* body DOFs, in elimination order */
    kblock blk[NBLK];
    kcoef bb[NBMAX][NBMAX];          /* body block */
    kcoef brow[NBMAX][RF_MAX_DOF];   /* body rows, every column (row scales) */
    size_t row[RF_MAX_DOF];          /* DOF -> solution row: wheel rows, then body */
    size_t nfwd;                     /* wheel rows and wheel inputs with Kr, Cr != 0 */
    size_t fwd_row[RF_MAX_DOF * RF_MAX_WHEEL], fwd_q[RF_MAX_DOF * RF_MAX_WHEEL];
} kplan;

struct rf_frf {
    rf_system s;
    double complex a[RF_MAX_DOF * RF_MAX_DOF];
    double complex x[RF_MAX_DOF * RF_MAX_WHEEL];
    size_t perm[RF_MAX_DOF];
    double rcond;
    kplan plan;          /* batch path: wheel blocks and body block */
    size_t fallbacks;
    double *arena;       /* the batch path's lanes, V_END vectors of LANES doubles */
    /* low-frequency path: static influence R = K⁻¹Kr (long double and
     * double, n-by-nw), G = Cr − C R (rounded to 0 where it is zero but for
     * the rounding of the assembly), and the ω² below which it is used
     * (0: off, K singular or ill-conditioned) */
    long double r0l[RF_MAX_DOF * RF_MAX_WHEEL];
    double r0[RF_MAX_DOF * RF_MAX_WHEEL], g0[RF_MAX_DOF * RF_MAX_WHEEL];
    double om2_low;
};

/* The batch path's arena size in bytes and its plan (wheel blocks and body
 * block of w->s), built once per workspace by rf_frf_alloc. */
size_t rf_frf_arena_bytes(void);
void rf_frf_plan_build(rf_frf *w);

/* The low-frequency regime (relative coordinates, see frf.c) at ω. */
static inline int rf_frf_lowfreq(const rf_frf *w, double om) { return om * om < w->om2_low; }

#endif
