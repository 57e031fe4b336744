/* Test helpers: synthetic rig time series (stepped sines with known
 * amplitudes, phases, harmonics and means; deterministic Gaussian noise,
 * noise.h),
 * written as text in the format of ridefrf/timeseries.h. */
#ifndef RIDEFRF_TEST_SYNTH_H
#define RIDEFRF_TEST_SYNTH_H

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/model.h"
#include "ridefrf/system.h"

#define NOISE_SEED 12345
#include "noise.h"


/* The quarter car the synthetic records are measured on (exits on error). */
static void synth_quarter(rf_system *sys)
{
    static const char text[] = "model = quarter\nms = 329\nmu = 31\nks = 23622\ncs = 2000\n"
                               "kt = 212108\nct = 207\n";
    rf_model m;
    char err[256];
    if (rf_model_parse(text, strlen(text), "test", &m, err, sizeof err) != RF_OK ||
        rf_system_assemble(&m, sys) != RF_OK) {
        fprintf(stderr, "model: %s\n", err);
        exit(2);
    }
}

/* ---- a growing text buffer ---------------------------------------------- */
typedef struct {
    char *p;
    size_t n, cap;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    int r;
    if (b->cap - b->n < 512) {
        b->cap = b->cap ? 2 * b->cap : 1 << 16;
        b->p = realloc(b->p, b->cap);
        if (!b->p) exit(2);
    }
    va_start(ap, fmt);
    r = vsnprintf(b->p + b->n, b->cap - b->n, fmt, ap);
    va_end(ap);
    if (r > 0) b->n += (size_t)r;
}


/* One synthetic output: mean + B sin(φ+θ) + h2 sin(2φ+θ2) + h3 sin(3φ+θ3). */
typedef struct {
    double mean, amp, phase_deg, h2, ph2, h3, ph3;
} harm;

static double harm_at(const harm *h, double phi)
{
    return h->mean + h->amp * sin(phi + h->phase_deg * PI / 180) + h->h2 * sin(2 * phi + h->ph2) +
           h->h3 * sin(3 * phi + h->ph3);
}

/* A stepped segment. */
typedef struct {
    double f_hz, road_amp, cycles;   /* cycles need not be whole */
    harm y[2];                       /* zs_acc, travel */
} seg;

/* Writes t zr zs_acc travel at fs; each segment starts at road phase 0 and
 * carries a start transient that dies within its first half; noise_rel is
 * the sample noise relative to each signal's fundamental amplitude. */
static void write_stepped(sbuf *b, const seg *sg, size_t nseg, double fs, double noise_rel)
{
    double t0 = 0;
    size_t k = 0, i;
    sb_printf(b, "# synthetic stepped sine\n# units: t s, zr m\n# t zr zs_acc travel\n");
    for (i = 0; i < nseg; i++) {
        double dur = sg[i].cycles / sg[i].f_hz;
        for (;; k++) {
            double t = (double)k / fs, tau = t - t0, phi, tr;
            if (t >= t0 + dur) break;
            phi = 2 * PI * sg[i].f_hz * tau;
            tr = exp(-tau * sg[i].f_hz * 3) * sin(2 * PI * 1.3 * tau);   /* transient */
            sb_printf(b, "%.12g %.12g %.12g %.12g\n", t,
                      sg[i].road_amp * (sin(phi) + noise_rel * gauss()),
                      harm_at(&sg[i].y[0], phi) + 0.3 * sg[i].y[0].amp * tr +
                          noise_rel * sg[i].y[0].amp * gauss(),
                      harm_at(&sg[i].y[1], phi) + 0.2 * sg[i].y[1].amp * tr +
                          noise_rel * sg[i].y[1].amp * gauss());
        }
        t0 += dur;
    }
}

static const seg segs[] = {
    {1.37, 0.0031, 12.3, {{0.0, 0.212, 37.5, 0.0061, 0.3, 0.0093, -1.1},
                          {0.00041, 0.0018, -12.25, 0.00005, 1.0, 0.00002, 2.0}}},
    {4.1, 0.0031, 30.7, {{0.0, 1.73, 171.2, 0.0, 0.0, 0.041, 0.4},
                         {-0.00013, 0.0049, -151.5, 0.00011, -2.0, 0.0, 0.0}}},
    {1.37, 0.0067, 11.6, {{0.0, 0.431, 36.1, 0.0151, 0.5, 0.021, -1.3},
                          {0.0012, 0.0036, -13.0, 0.00021, 1.1, 0.00005, 2.2}}},
    {0.83, 0.0067, 9.2, {{0.0, 0.17, 8.5, 0.002, 0.0, 0.001, 0.0},
                         {0.0011, 0.0008, -3.3, 0.0001, 0.0, 0.00001, 0.0}}},
};
#define NSEG (sizeof segs / sizeof segs[0])

#endif
