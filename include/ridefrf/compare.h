/* ridefrf — two settings of one vehicle compared output by output (the dual-damping
 * paper, ASAT-14 2011, §4.2-4.3: soft versus hard damping, the ideal switching damper).
 *
 * A side is one setting: an FRF workspace with the input and output built
 * for that setting's own system (outputs such as tire_force depend on its
 * kt). For one output and one input,
 *     d(f) = ln|H_A(f)| − ln|H_B(f)|
 * is negative where A gives the smaller response ("A is better") and
 * positive where B does. A crossover is a sign change of d: it is bracketed
 * between neighbouring points of a frequency grid and refined by bisection
 * until the bracket is below RF_COMPARE_XTOL relative, or |d| is below
 * RF_COMPARE_TIE. A crossing that falls between two grid points and back
 * again is missed; a finer grid finds it. Nothing here allocates or prints. */
#ifndef RIDEFRF_COMPARE_H
#define RIDEFRF_COMPARE_H

#include <stddef.h>
#include "ridefrf/frf.h"
#include "ridefrf/grid.h"
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* |d| at or below this is a tie: |H_A| and |H_B| agree to about 1e-12
 * relative, the level at which two LU solves of the same system differ. */
#define RF_COMPARE_TIE 1e-12
/* Bisection stops when the bracket is narrower than this fraction of f. */
#define RF_COMPARE_XTOL 1e-14
#define RF_COMPARE_MAX_BISECT 200

typedef struct {
    rf_frf *frf;             /* workspace of this setting's system */
    const rf_input *in;      /* the input, built for that system */
    const rf_output *out;    /* the output, built for that system */
} rf_compare_side;

/* |H| of one side at f_hz (NaN when the solve is singular). */
double rf_compare_mag(const rf_compare_side *x, double f_hz);

/* d(f) = ln|H_A| − ln|H_B|; NaN when either is NaN or zero. */
double rf_compare_log_ratio(const rf_compare_side *a, const rf_compare_side *b,
                            double f_hz);

/* One crossover: at f_hz the sides swap; below names the side with the
 * smaller |H| just below f_hz (0 = A, 1 = B), the other side wins above. */
typedef struct {
    double f_hz;
    int below;
} rf_compare_cross;

/* Every crossover on grid g (ties, where |d| <= RF_COMPARE_TIE, are skipped
 * over: a crossing is a change between two non-tied signs), in increasing
 * frequency. At most max are stored in cross; *ncross receives how many
 * were found (may exceed max). *first (may be NULL) receives the side
 * better at the first grid point that is not a tie (0 = A, 1 = B, −1 when
 * the sides tie everywhere). Returns RF_OK or RF_EINVAL. */
rf_status rf_compare_crossings(const rf_compare_side *a, const rf_compare_side *b,
                               const rf_grid *g, rf_compare_cross *cross, size_t max,
                               size_t *ncross, int *first);

/* Mean-square gain over a band on a logarithmic frequency axis,
 *     (1 / ln(f_hi/f_lo)) ∫ |H(f)|² d(ln f),
 * by rf_road_integrate_log with n (even) intervals: the measure used to say
 * which setting wins a region. NaN for a bad band or n. */
double rf_compare_band_ms(const rf_compare_side *x, double f_lo_hz, double f_hi_hz,
                          size_t n);

/* The four regions of the dual-damping paper (ASAT-14 2011, sect. 4.3,
 * doc/references.md): below_body (fmin..fb), between
 * (fb..fw/√2), wheel_hop (fw/√2..fw·√2), above (fw·√2..fmax), from the body
 * and wheel-hop natural frequencies fb, fw (Hz) and the grid's range
 * (fmin: its first frequency > 0). Fills edge[0..RF_COMPARE_NREGION] and
 * returns 1; returns 0 (edges filled all the same) when fb or fw is not
 * finite or the two are not half an octave apart. */
#define RF_COMPARE_NREGION 4
#define RF_COMPARE_HOP_HALF_WIDTH 1.41421356237309504880   /* √2: half an octave */
/* Simpson intervals per region for rf_compare_band_db: the regions span at
 * most a few decades, and 400 intervals resolve a peak of damping ratio
 * 0.02 (half-power width 4 % of f) with about 10 points. */
#define RF_COMPARE_BAND_N 400
int rf_compare_regions(const rf_grid *g, double fb_hz, double fw_hz,
                       double edge[RF_COMPARE_NREGION + 1]);
/* Name of region i (below_body, between, wheel_hop, above), NULL beyond. */
const char *rf_compare_region_name(size_t i);
/* 10 log10(ms_A / ms_B) of the mean-square gains over [f_lo_hz, f_hi_hz]
 * (rf_compare_band_ms, RF_COMPARE_BAND_N intervals): negative when A is
 * smaller; NaN when the band is empty or a gain is not finite. */
double rf_compare_band_db(const rf_compare_side *a, const rf_compare_side *b, double f_lo_hz,
                          double f_hi_hz);

#ifdef __cplusplus
}
#endif

#endif
