/* ridefrf — rig time series: the reader (doc/interface.md §11). The
 * stepped-sine and swept-sine fundamentals are extracted from what it reads
 * by the sines module (ridefrf/sines.h).
 *
 * File format. A whitespace table, '#' comments, one sample per line. The
 * last comment line before the first data row names the columns: `t zr`
 * first (time in s, road displacement in m), then one or more outputs of the
 * model (rf_system_output names: zs_acc, travel, tire_force, ...), each once,
 * and optionally, anywhere among them, `actuator`: the recorded force of an
 * actuator between body and wheel (N, as recorded: sign and gain may be off).
 * A half or full car has one road column per wheel pad instead of `zr`,
 * `zr_WHEEL` (`zr_f zr_r`; `zr_fl zr_fr zr_rl zr_rr`), anywhere after `t`,
 * and outputs by its rf_system names (z, pitch, zu_f, travel_fl, ...).
 * `ridefrf rig --timeseries` and `rig --series` write this format. Values are taken as
 * measured from the static equilibrium (the rig writes them so; a real rig's
 * transducers are zeroed at rest): the `mean` column of the extraction is the
 * mean of the signal itself. Sampling must be uniform (the fits use the time
 * stamps, so jitter below RF_TS_DT_TOL is harmless; the check catches
 * dropped samples and spliced records). */
#ifndef RIDEFRF_TIMESERIES_H
#define RIDEFRF_TIMESERIES_H

#include <stddef.h>
#include "ridefrf/measured.h"
#include "ridefrf/status.h"
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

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

/* A read time series: n samples of t, the road under each wheel and nout
 * outputs. */
typedef struct {
    size_t n, nout;
    size_t out[RF_TS_MAX_OUT];   /* rf_system output index of each output column */
    double *t;                   /* n, owned */
    size_t nroad;                /* the system's wheels: 1 (quarter car), 2 or 4 */
    double *road[RF_MAX_WHEEL];  /* n each, owned: the road under wheel w (rf_system
                                    wheel order: f r; fl fr rl rr) */
    double *zr;                  /* road[0]: the quarter car's zr (half/full: the f or fl pad) */
    double *act;                 /* recorded actuator force, N (NULL: no such column) */
    double *y[RF_TS_MAX_OUT];    /* n each, owned */
    size_t *brk_sample, *brk_line, nbrk;  /* sample brk_sample[i] is on line
                                    brk_line[i]; later samples follow line by
                                    line until the next break (owned) */
    char source[256];            /* file name for messages (cut if longer) */
} rf_timeseries;

/* Parse text against system s. On error returns RF_EPARSE (RF_ENOMEM,
 * RF_EINVAL for NULL arguments) with "SOURCE:LINE: column 'C': problem" (or
 * "SOURCE:LINE: problem") in err, and *ts empty. Checks: header present with
 * t and zr first (half/full: t first and every pad's zr_WHEEL, no `zr`, no pad
 * of another model, no `actuator`: not yet read for them), known and
 * unrepeated outputs (nearest name suggested),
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

/* The same for a file of inputs: outputs may be absent (t zr [actuator]
 * and any outputs, which are read as usual). */
rf_status rf_timeseries_load_inputs(const char *path, const rf_system *s, rf_timeseries *ts,
                                    char *err, size_t errlen);

void rf_timeseries_free(rf_timeseries *ts);

/* 1 if the text's column header (the last comment line before the first
 * data line) starts with the words `t zr` or `t zr_...`, else 0. */
int rf_timeseries_sniff(const char *text, size_t len);
/* The same for a file, reading only up to its first data line: *yes = 0/1;
 * RF_EIO if it cannot be opened. */
rf_status rf_timeseries_sniff_file(const char *path, int *yes, char *err, size_t errlen);

/* Line of sample k in the source. */
size_t rf_timeseries_line(const rf_timeseries *ts, size_t k);

/* 1 when every road column of ts holds one value throughout (the road is
 * still: with no actuator, a free-decay record), else 0. */
int rf_timeseries_road_still(const rf_timeseries *ts);

#ifdef __cplusplus
}
#endif

#endif
