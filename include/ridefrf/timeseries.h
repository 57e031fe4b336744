/* ridefrf — rig time series: read them and extract the stepped-sine (or
 * swept-sine) fundamentals into the rows of a MEASURED table (contract §2.5,
 * issue 4 §3).
 *
 * File format. A whitespace table, '#' comments, one sample per line. The
 * last comment line before the first data row names the columns: `t zr`
 * first (time in s, road displacement in m), then one or more outputs of the
 * model (rf_system_output names: zs_acc, travel, tire_force, ...), each once.
 * `ridefrf rig --timeseries` writes this format. Values are taken as
 * measured from the static equilibrium (the rig writes them so; a real rig's
 * transducers are zeroed at rest): the `mean` column of the extraction is the
 * mean of the signal itself. Sampling must be uniform (the fits use the time
 * stamps, so jitter below RF_TS_DT_TOL is harmless; the check catches
 * dropped samples and spliced records).
 *
 * Extraction (rf_timeseries_extract):
 *   1. Cycles: upward crossings of zr minus its mean, with hysteresis (a
 *      crossing counts once the road has been at or below −θ and reaches +θ,
 *      θ = RF_TS_HYST_SIGMA times the sample noise of zr estimated from its
 *      second differences, at most 0.3 of its median |value|); its time is
 *      the linear interpolation across the last sign change in between. A
 *      record that starts on a rising zero, or ends one sample before one (as
 *      the rig's do), starts or ends a cycle there.
 *   2. Stepped sine: consecutive cycles whose frequency (1/period) and
 *      amplitude (√2 · RMS over the cycle) stay within a tolerance of the
 *      running mean of the segment form one segment; the frequency tolerance
 *      is max(RF_TS_STEP_FREQ_TOL, 4 × the per-cycle scatter) plus one sample
 *      per cycle (the crossing at a step, where the road's slope jumps, is
 *      that uncertain), the amplitude tolerance max(RF_TS_STEP_AMP_TOL,
 *      4 × scatter); smaller steps are not seen (the road's fit residual
 *      then flags the mixed segment as too noisy).
 *      A run of fewer than RF_TS_MIN_RUN cycles is a transition (a ramp, the
 *      cycle where the step happens) and is skipped with a warning. Each
 *      segment drops a settle part, max(settle_frac × its cycles,
 *      settle_cycles), and keeps the largest whole number of cycles of the
 *      rest that ends at the segment's end (less 2 samples, which may belong
 *      to the next segment); fewer than min_cycles is an error ("too
 *      short"). Over that window the frequency is refined by
 *      Gauss–Newton on zr ≈ c + a sin ωt + b cos ωt, then every column is
 *      fitted by least squares on {1, sin kωt, cos kωt, k = 1..RF_TS_HARMONICS}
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
#ifndef RIDEFRF_TIMESERIES_H
#define RIDEFRF_TIMESERIES_H

#include <stddef.h>
#include "ridefrf/measured.h"
#include "ridefrf/status.h"
#include "ridefrf/system.h"

/* Stated limits (not allocation failures). */
#define RF_TS_MAX_SAMPLES 10000000u      /* 10^7 samples: 83 min at 2 kHz */
#define RF_TS_MAX_LINE 4096u             /* bytes per line */
#define RF_TS_MAX_OUT (2 * RF_MAX_DOF + 2 * RF_MAX_WHEEL)
#define RF_TS_MIN_SAMPLES 16u            /* fewer cannot hold two cycles */
/* Largest |dt − median dt| / median dt accepted: values printed with 6
 * significant digits jitter by 1e-5 of t, i.e. up to ~1e-3 of dt at 100
 * samples per second over 100 s; one dropped sample is an error of 1. */
#define RF_TS_DT_TOL 0.01
/* Largest magnitude accepted in a sample. */
#define RF_TS_MAX_ABS 1e30
/* Harmonics in the least-squares basis (2 and 3 are reported; 4 and 5 are
 * there so that they do not leak into the others). */
#define RF_TS_HARMONICS 5
/* Hysteresis of the crossing detector, in units of zr's sample noise. */
#define RF_TS_HYST_SIGMA 4.0
/* Segmentation: smallest frequency change taken as a new step (relative),
 * smallest amplitude change (relative), and the shortest run of cycles that
 * is a segment rather than a transition. */
#define RF_TS_STEP_FREQ_TOL 2e-3
#define RF_TS_STEP_AMP_TOL 0.03
#define RF_TS_MIN_RUN 2

typedef enum {
    RF_TS_AUTO = 0,   /* a sweep when the frequency of at least 80 % of the cycles
                         differs from the previous cycle's beyond 4 times its
                         noise, in one direction (no plateaus); else stepped */
    RF_TS_STEPPED,
    RF_TS_SWEEP
} rf_ts_mode;

typedef struct {
    rf_ts_mode mode;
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
} rf_timeseries_options;

rf_timeseries_options rf_timeseries_options_default(void);

/* A read time series: n samples of t, zr and nout outputs. */
typedef struct {
    size_t n, nout;
    size_t out[RF_TS_MAX_OUT];   /* rf_system output index of each output column */
    double *t, *zr;              /* n each, owned */
    double *y[RF_TS_MAX_OUT];    /* n each, owned */
    size_t *brk_sample, *brk_line, nbrk;  /* sample brk_sample[i] is on line
                                    brk_line[i]; later samples follow line by
                                    line until the next break (owned) */
    char source[256];            /* file name for messages (cut if longer) */
} rf_timeseries;

/* Parse text against system s. On error returns RF_EPARSE (RF_ENOMEM,
 * RF_EINVAL for NULL arguments) with "SOURCE:LINE: column 'C': problem" (or
 * "SOURCE:LINE: problem") in err, and *ts empty. Checks: header present with
 * t and zr first, known and unrepeated outputs (nearest name suggested),
 * column count per line, plain decimal numbers, no nan/inf, t strictly
 * increasing, uniform sampling (RF_TS_DT_TOL), at least RF_TS_MIN_SAMPLES and
 * at most RF_TS_MAX_SAMPLES samples, lines of at most RF_TS_MAX_LINE bytes,
 * no NUL bytes. */
rf_status rf_timeseries_parse(const char *text, size_t len, const char *source,
                              const rf_system *s, rf_timeseries *ts, char *err,
                              size_t errlen);

/* Read a file line by line (no size limit beyond RF_TS_MAX_SAMPLES) and
 * parse it; RF_EIO "PATH: cannot open: ..." when it cannot be read. */
rf_status rf_timeseries_load(const char *path, const rf_system *s, rf_timeseries *ts,
                             char *err, size_t errlen);

void rf_timeseries_free(rf_timeseries *ts);

/* 1 if the text's column header (the last comment line before the first
 * data line) starts with the words `t zr`, else 0. */
int rf_timeseries_sniff(const char *text, size_t len);
/* The same for a file, reading only up to its first data line: *yes = 0/1;
 * RF_EIO if it cannot be opened. */
rf_status rf_timeseries_sniff_file(const char *path, int *yes, char *err, size_t errlen);

/* Line of sample k in the source. */
size_t rf_timeseries_line(const rf_timeseries *ts, size_t k);

/* Extract one row per (segment or sweep window, output) into *out (owned by
 * the caller afterwards: rf_measured_free), rows in time order, outputs in
 * column order, has = every column of rf_column. s gives the modes for the
 * sweep-rate limit. Warnings (skipped transitions, dropped noisy rows) are
 * appended to warn, one per line, cut with "..." when warnlen is too small
 * (warn may be NULL). Returns RF_OK, RF_EPARSE (message as described at the
 * top), RF_EINVAL (NULL arguments, bad options), RF_ENOMEM. */
rf_status rf_timeseries_extract(const rf_timeseries *ts, const rf_system *s,
                                const rf_timeseries_options *opt, rf_measured *out,
                                char *err, size_t errlen, char *warn, size_t warnlen);

#endif
