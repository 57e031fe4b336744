/* ridefrf — stepped-sine and swept-sine fundamentals of a rig time series
 * (read by ridefrf/timeseries.h) as the rows of a MEASURED table
 * (doc/interface.md §11).
 *
 * Extraction (rf_sines_extract):
 *   1. Cycles: upward crossings of zr minus its mean (on a centred moving
 *      average of zr when the road is noisy, see SN_SMOOTH_TARGET in
 *      sines.c; the fits below use the raw samples), with hysteresis (a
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
 *      {1, sin kφ(t), cos kφ(t)} for the road's amplitude, each output's
 *      mean and harmonics (quasi-steady). The fundamentals (amp, phase_deg)
 *      are not quasi-steady: they are the local rational estimate of the
 *      frequency response (rf_estimate_lrm: exact at a resonance sharper
 *      than its window, where the local polynomial one is biased by a dB
 *      and more on a lab rig's chirp) on the DFT of the whole
 *      record, from the measured road (and the `actuator` column as a
 *      second input, whose part is so separated), interpolated linearly
 *      between the two DFT bins around the window's frequency, times the
 *      window's road amplitude. That estimate assumes nothing about the
 *      sweep rate (a response lagging a fast sweep is exactly what a
 *      frequency response predicts), so no sweep is too fast; rel_err of
 *      the estimate is the row's amplitude uncertainty. The first
 *      settle_cycles cycles are dropped; leftover cycles that do not fill a
 *      window are unused; a window below the estimate's lowest bin
 *      ((RF_EST_LRM_HALF_WIDTH + 1) / record length), or within twice
 *      RF_EST_LRM_HALF_WIDTH bins of the lowest or highest cycle frequency
 *      of the road (the estimate there would lean on bins the sweep never
 *      reached, and the record's start and end transients sit there), loses
 *      its rows with a warning.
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
 * An actuator column is a second input only in sweeps (above); stepped
 * sines hold both paths' sum at each frequency, said in a warning.
 *
 * Quality: RF_EPARSE with "SOURCE: t = A-B s (line L): ..." when a segment is
 * too short, when the road is too noisy (RMS of zr minus its fitted offset,
 * fundamental and harmonics above max_road_noise times the fundamental's
 * RMS: a distorted road plate is measured, its harmonics are no noise), when
 * a sweep is too short, when no segment is found, or two segments repeat a
 * test point; for a broadband road (random, multisine: no sine test points
 * to tabulate; use ridefrf/estimate.h or ridefrf/welch.h).
 *
 * Mode detection (rf_sines_detect, and RF_SINES_AUTO):
 *   - broadband when the road is no sine from crossing to crossing: over
 *     each pair of consecutive cycles the RMS of zr beyond a fitted offset
 *     and sine at that pair's frequency is above RF_SINES_BROADBAND_RESID of
 *     zr's RMS there, for the median pair (a sine with 10 % sample noise
 *     leaves 0.14, with 40 % 0.49; a random road 0.86, a multisine of 40
 *     tones with random phases 0.73);
 *   - else a sweep when the cycle frequencies drift rather than hold: over
 *     every run of 2H + 1 consecutive cycles (H = RF_SINES_TREND_HALF, fewer
 *     for short records) a quadratic in time is fitted to ln f; a run whose
 *     residual RMS is within RF_SINES_TREND_RESID times the cycle-to-cycle
 *     jitter of ln f (from its second differences) and whose slope differs
 *     from 0 by more than RF_SINES_TREND_Z standard errors drifts; at least
 *     RF_SINES_DRIFT_FRACTION of the runs drift, nearly all one way. Runs
 *     on a plateau of a stepped record have no slope, runs across a step do
 *     not fit a quadratic (residual also above a tenth of the run's range
 *     of ln f, which a smooth curve does not leave). A 1.7 % jitter of the
 *     cycle periods (a noisy road) hides no sweep of 0.3 Hz/s at 10 Hz;
 *   - else broadband when fewer than half of the cycles keep the previous
 *     cycle's frequency within the step tolerance of stepped sines, or when
 *     runs of 7 cycles drift in at least 40 % of their places while the long
 *     runs hold steps: the frequency sweeps over and over (a periodic chirp;
 *     a multisine with Schroeder phases, which is locally such a sine);
 *   - else stepped. An output whose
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

/* Mode detection (above). */
#define RF_SINES_BROADBAND_RESID 0.55
#define RF_SINES_TREND_HALF 12
#define RF_SINES_TREND_RESID 3.0
#define RF_SINES_TREND_Z 4.0
#define RF_SINES_DRIFT_FRACTION 0.7

typedef enum {
    RF_SINES_AUTO = 0,   /* detected from the data (rf_sines_detect) */
    RF_SINES_STEPPED,
    RF_SINES_SWEEP,
    RF_SINES_BROADBAND   /* random or multisine: no sine test points */
} rf_sines_mode;

typedef struct {
    rf_sines_mode mode;
    double settle_frac;        /* fraction of each stepped segment dropped (0.5) */
    double settle_cycles;      /* at least this many cycles dropped (2) */
    double min_cycles;         /* whole cycles needed after the settle part (3) */
    double max_road_noise;     /* residual RMS beyond offset, fundamental and
                                  harmonics / fundamental RMS of zr (0.3) */
    double max_amp_uncert;     /* relative standard error of an output's amp (0.05) */
    double sweep_window_cycles;/* cycles per sweep window, >= 2 (4) */
    double level_tol;          /* road amplitudes merged into one level (0.02) */
    double freq_tol;           /* frequencies merged across segments (1e-3: the
                                  scatter of f from 5 noisy cycles at 15 Hz is 1e-4) */
} rf_sines_options;

/* The defaults given in brackets above. */
rf_sines_options rf_sines_options_default(void);

/* "auto", "stepped", "sweep", "broadband" (NULL for another value). */
const char *rf_sines_mode_name(rf_sines_mode m);

/* The excitation of ts's road (stepped, sweep or broadband, as above) in
 * *mode, and in why one sentence of the evidence ("median sine residual
 * 0.021 of the road's RMS; 96 % of 160 runs of 25 cycles drift upwards",
 * may be NULL). RF_EPARSE with the message in err when the road completes
 * fewer than two cycles (then nothing can be told), RF_EINVAL, RF_ENOMEM. */
rf_status rf_sines_detect(const rf_timeseries *ts, rf_sines_mode *mode, char *why,
                          size_t whylen, char *err, size_t errlen);

/* Extract one row per (segment or sweep window, output) into *out (owned by
 * the caller afterwards: rf_measured_free), rows in time order, outputs in
 * column order, has = every column of rf_column. s names the outputs. Warnings (skipped transitions, dropped noisy rows) are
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
