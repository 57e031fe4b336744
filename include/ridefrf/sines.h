/* ridefrf — stepped-sine and swept-sine fundamentals of a rig time series
 * (read by ridefrf/timeseries.h) as the rows of a MEASURED table
 * (doc/interface.md §11).
 *
 * Extraction (rf_sines_extract):
 *   1. Cycles: upward crossings of zr minus its mean, with hysteresis (a
 *      crossing counts once the road has been at or below −θ and reaches +θ,
 *      θ = RF_SINES_HYST_SIGMA times the sample noise of zr estimated from its
 *      second differences, at most 0.3 of its median |value|); its time is
 *      the linear interpolation across the last sign change in between. A
 *      record that starts on a rising zero, or ends one sample before one (as
 *      the rig's do), starts or ends a cycle there.
 *   2. Stepped sine: consecutive cycles whose frequency (1/period) and
 *      amplitude (√2 · RMS over the cycle) stay within a tolerance of the
 *      running mean of the segment form one segment; the frequency tolerance
 *      is max(RF_SINES_STEP_FREQ_TOL, 4 × the per-cycle scatter) plus one sample
 *      per cycle (the crossing at a step, where the road's slope jumps, is
 *      that uncertain), the amplitude tolerance max(RF_SINES_STEP_AMP_TOL,
 *      4 × scatter); smaller steps are not seen (the road's fit residual
 *      then flags the mixed segment as too noisy).
 *      A run of fewer than RF_SINES_MIN_RUN cycles is a transition (a ramp, the
 *      cycle where the step happens) and is skipped with a warning. Each
 *      segment drops a settle part, max(settle_frac × its cycles,
 *      settle_cycles), and keeps the largest whole number of cycles of the
 *      rest that ends at the segment's end (less 2 samples, which may belong
 *      to the next segment); fewer than min_cycles is an error ("too
 *      short"). Over that window the frequency is refined by
 *      Gauss–Newton on zr ≈ c + a sin ωt + b cos ωt, then every column is
 *      fitted by least squares on {1, sin kωt, cos kωt, k = 1..RF_SINES_HARMONICS}
 *      (exact for any sample phase: no leakage from a window that is not a
 *      whole number of samples per cycle).
 *   3. Sine sweep: windows of sweep_window_cycles consecutive cycles; the
 *      road's phase is a quadratic fitted to the crossing times (local
 *      frequency and rate df/dt), and the same least squares runs on
 *      {1, sin kφ(t), cos kφ(t)}. Each window is a quasi-steady estimate at
 *      its middle frequency. Its bias: a response lags the excitation by its
 *      group delay τg (≤ 1/(ζ ωn) at a mode), so a window reports the
 *      response to the frequency f − τg·df/dt; relative to the mode's
 *      half-power bandwidth 2ζ fn the shift is (df/dt)/(4π ζ² fn²). The sweep
 *      is refused (RF_EPARSE, "sweep too fast") where |df/dt| exceeds
 *      sweep_rate_frac × min over the model's modes of 4π ζ² fn², so the peak
 *      shifts by at most that fraction of its bandwidth (default 0.1: for a
 *      single resonance about 2 % on the peak amplitude, 1/√(1 + (2·0.1)²);
 *      an estimate from this argument, not checked against a simulation). The first settle_cycles cycles of a sweep
 *      are dropped; leftover cycles that do not fill a window are unused.
 *   4. Per window: road_amp_m = the fitted road amplitude, f_hz the frequency;
 *      for each output amp and phase_deg of the fundamental relative to the
 *      road's (response = amp·sin(2πft + phase) when zr = A sin 2πft,
 *      (−180, 180]), mean = the constant of the fit (the mean over whole
 *      cycles), h2_amp, h3_amp. Segments whose road amplitudes agree within
 *      level_tol form one amplitude level: road_amp_m becomes the level's
 *      mean and each row's amp, mean and harmonics are scaled by level/A
 *      (first order; the correction is of the size of the estimation noise),
 *      so that rows of one level share road_amp_m exactly, as diagnose
 *      expects. Frequencies within freq_tol are merged likewise.
 *
 * Quality: RF_EPARSE with "SOURCE: t = A-B s (line L): ..." when a segment is
 * too short, when the road is too noisy or not sinusoidal (RMS of zr minus
 * its fitted offset and fundamental above max_road_noise times the
 * fundamental's RMS), when a sweep is too fast or too short, when no
 * segment is found, or two segments repeat a test point. An output whose
 * fundamental is too noisy (relative standard error of amp above
 * max_amp_uncert) loses that row with a warning. */
#ifndef RIDEFRF_SINES_H
#define RIDEFRF_SINES_H

#include <stddef.h>
#include "ridefrf/measured.h"
#include "ridefrf/status.h"
#include "ridefrf/system.h"
#include "ridefrf/timeseries.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Harmonics in the least-squares basis (2 and 3 are reported; 4 and 5 are
 * there so that they do not leak into the others). */
#define RF_SINES_HARMONICS 5
/* Hysteresis of the crossing detector, in units of zr's sample noise. */
#define RF_SINES_HYST_SIGMA 4.0
/* Segmentation: smallest frequency change taken as a new step (relative),
 * smallest amplitude change (relative), and the shortest run of cycles that
 * is a segment rather than a transition. */
#define RF_SINES_STEP_FREQ_TOL 2e-3
#define RF_SINES_STEP_AMP_TOL 0.03
#define RF_SINES_MIN_RUN 2

typedef enum {
    RF_SINES_AUTO = 0,   /* a sweep when the frequency of at least 80 % of the cycles
                         differs from the previous cycle's beyond 4 times its
                         noise, in one direction (no plateaus); else stepped */
    RF_SINES_STEPPED,
    RF_SINES_SWEEP
} rf_sines_mode;

typedef struct {
    rf_sines_mode mode;
    double settle_frac;        /* fraction of each stepped segment dropped (0.5) */
    double settle_cycles;      /* at least this many cycles dropped (2) */
    double min_cycles;         /* whole cycles needed after the settle part (3) */
    double max_road_noise;     /* residual RMS / fundamental RMS of zr (0.05) */
    double max_amp_uncert;     /* relative standard error of an output's amp (0.05) */
    double sweep_window_cycles;/* cycles per sweep window, >= 2 (4) */
    double sweep_rate_frac;    /* sweep rate limit, fraction of 4π ζ² fn² (0.1) */
    double level_tol;          /* road amplitudes merged into one level (0.02) */
    double freq_tol;           /* frequencies merged across segments (1e-3: the
                                  scatter of f from 5 noisy cycles at 15 Hz is 1e-4) */
} rf_sines_options;

/* The defaults given in brackets above. */
rf_sines_options rf_sines_options_default(void);

/* Extract one row per (segment or sweep window, output) into *out (owned by
 * the caller afterwards: rf_measured_free), rows in time order, outputs in
 * column order, has = every column of rf_column. s gives the modes for the
 * sweep-rate limit. Warnings (skipped transitions, dropped noisy rows) are
 * appended to warn, one per line, cut with "..." when warnlen is too small
 * (warn may be NULL). Returns RF_OK, RF_EPARSE (message as described at the
 * top; opt NULL: the defaults), RF_EINVAL (NULL arguments, bad options), RF_ENOMEM. */
rf_status rf_sines_extract(const rf_timeseries *ts, const rf_system *s,
                           const rf_sines_options *opt, rf_measured *out, char *err,
                           size_t errlen, char *warn, size_t warnlen);

#ifdef __cplusplus
}
#endif

#endif
