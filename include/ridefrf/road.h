/* ridefrf — road excitation: one sinusoid, or an ISO 8608 random road.
 *
 * ISO 8608 classes A..H (class index k = 0..7) have the geometric-mean
 * displacement PSD at the reference spatial frequency n0 = 0.1 cycle/m
 *   Gd(n0) = 16 · 4^k · 1e-6 m³
 * and, with waviness w = 2, the one-sided spatial displacement PSD
 *   Gd(n) = Gd(n0) · (n/n0)^-2                        (m³ = m²/(cycle/m)).
 * At speed V (m/s) a spatial frequency n is the temporal frequency f = nV, so
 * the one-sided temporal PSD is
 *   Gd(f) = Gd(n = f/V) / V = Gd(n0) · n0² · V / f²   (m²/Hz).
 *
 * Reference: ISO 8608:2016, Table 3 and clause 6; doc/interface.md §7. */
#ifndef RIDEFRF_ROAD_H
#define RIDEFRF_ROAD_H

#include <stddef.h>
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_ROAD_ISO8608_N0 0.1        /* reference spatial frequency, cycle/m */
#define RF_ROAD_ISO8608_NCLASS 7      /* highest class index (H) */

typedef enum {
    RF_ROAD_SINE = 1,   /* z(x) = amp · sin(2π x / wavelength) */
    RF_ROAD_ISO8608,    /* random road of one ISO 8608 class */
    RF_ROAD_PROFILE     /* a measured profile's spectrum (spectrum.h) */
} rf_road_kind;

struct rf_spectrum;

typedef struct {
    rf_road_kind kind;
    double amp_m;          /* sine: amplitude (not peak-to-peak), m */
    double wavelength_m;   /* sine: wavelength, m */
    int iso_class;         /* iso8608: class index 0 (A) .. 7 (H) */
    const char *profile_path;            /* profile: the file (points into the spec) */
    const struct rf_spectrum *spectrum;  /* profile: its spectrum, set by the caller */
} rf_road;

/* Class index of an ISO 8608 class name "A".."H" (upper case, one letter).
 * RF_EINVAL for any other name or a NULL pointer; *k untouched then. */
rf_status rf_road_iso8608_class(const char *name, int *k);

/* Class name "A".."H" of index k, or "?" if k is out of range. */
const char *rf_road_iso8608_name(int k);

/* Gd(n0) = 16·4^k·1e-6 m³ for class index k in 0..7; NaN otherwise. */
double rf_road_iso8608_gd_n0(int k);

/* Spatial PSD Gd(n) = Gd(n0)(n/n0)^-2, m³, at n_cpm > 0 cycle/m. NaN for a
 * bad class, n_cpm <= 0 or NaN; 0 at n_cpm = +inf. */
double rf_road_iso8608_psd_n(int k, double n_cpm);

/* Temporal PSD Gd(f) = Gd(f/V)/V, m²/Hz, at f_hz > 0 for a vehicle at
 * speed_mps > 0 (finite). NaN for a bad class, f_hz <= 0, or a speed that is
 * not positive and finite; 0 at f_hz = +inf. */
double rf_road_iso8608_psd_hz(int k, double speed_mps, double f_hz);

/* Excitation frequency V/L (Hz) of a sine road at speed_mps; NaN if r is
 * NULL or not a sine road. */
double rf_road_sine_f_hz(const rf_road *r, double speed_mps);

/* Parse a road spec:
 *   "sine:amp=A,wavelength=L"   A, L > 0 and finite, metres; keys in any
 *                               order, each exactly once
 *   "iso8608:C"                 C one of A..H
 *   "profile:FILE"              a measured profile; sets profile_path (the
 *                               caller reads the file and sets spectrum)
 * On success fills *r (unused fields zero) and returns RF_OK. Otherwise
 * returns RF_EPARSE (RF_EINVAL if spec or r is NULL), leaves *r untouched,
 * and writes a message quoting the spec, e.g.
 *   --road 'sine:amp=0.01': missing 'wavelength'
 * to err (errlen bytes, may be 0/NULL). */
rf_status rf_road_parse(const char *spec, rf_road *r, char *err, size_t errlen);

/* ∫_{f_lo}^{f_hi} fn(f, ctx) df by composite Simpson on a log-spaced grid:
 * with f = e^u the integrand becomes fn(e^u)·e^u on n equal intervals in
 * u ∈ [ln f_lo, ln f_hi], so n+1 calls of fn at geometrically spaced f
 * (both ends exact). Suits PSD integrands spanning decades.
 * Requires 0 < f_lo < f_hi finite and n even, n >= 2; returns NaN otherwise
 * or if fn is NULL. The error is O(h⁴) in h = ln(f_hi/f_lo)/n. */
double rf_road_integrate_log(double (*fn)(double f_hz, void *ctx), void *ctx,
                             double f_lo, double f_hi, size_t n);

#ifdef __cplusplus
}
#endif

#endif
