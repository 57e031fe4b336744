/* ridefrf — ISO 2631-1:1997 Annex A frequency weightings (analytic filters).
 *
 * With s = j·2πf and ωi = 2π fi, each weighting is the product
 *   W(s) = K · Hh(s) · Hl(s) · Ht(s) · Hs(s)
 * of
 *   band limiting, 2nd-order Butterworth (Q = 1/√2) high-pass at f1 and
 *   low-pass at f2:
 *     Hh(s) = s² / (s² + √2 ω1 s + ω1²)
 *     Hl(s) = ω2² / (s² + √2 ω2 s + ω2²)
 *   acceleration–velocity transition (proportional to acceleration below f3,
 *   to velocity above f4):
 *     Ht(s) = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)
 *   upward step (gain (f5/f6)² at low frequency, 1 at high frequency):
 *     Hs(s) = (1 + s/(Q5 ω5) + s²/ω5²) / (1 + s/(Q6 ω6) + s²/ω6²) · ω5²/ω6²
 * An infinite f3 drops the numerator term s/ω3; infinite f5 and f6 make
 * Hs = 1. Parameters are those of ISO 2631-1:1997 Table A.2 (identical to
 * ISO 8041:2005 Table B.1). The weightings are real-valued gains applied to
 * acceleration in m/s² (rotational We to rad/s²); they are dimensionless.
 *
 * Reference: ISO 2631-1:1997, Annex A; ISO 8041-1:2017, Annex B. */
#ifndef RIDEFRF_WEIGHTING_H
#define RIDEFRF_WEIGHTING_H

#include "ridefrf/cplx.h"
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    RF_WEIGHT_WK,   /* vertical z, seated/standing/recumbent (health, comfort) */
    RF_WEIGHT_WD,   /* horizontal x, y */
    RF_WEIGHT_WC,   /* seat-back x */
    RF_WEIGHT_WE,   /* rotational (roll, pitch, yaw), rad/s² */
    RF_WEIGHT_WJ,   /* vertical, head of a recumbent person */
    RF_WEIGHT_WF,   /* motion sickness, vertical, 0.1–0.5 Hz */
    RF_WEIGHT_COUNT /* number of weightings, not a weighting */
} rf_weight;

/* Table A.2 parameters of one weighting (frequencies in Hz; INFINITY where
 * the table has no entry). */
typedef struct {
    double f1_hz, f2_hz, f3_hz, f4_hz, q4, f5_hz, q5, f6_hz, q6, k;
} rf_weighting_params;

/* The Table A.2 parameters of w. RF_EINVAL if w is not a weighting or p is
 * NULL. */
rf_status rf_weighting_params_get(rf_weight w, rf_weighting_params *p);

/* Parse a weighting name "Wk", "Wd", "Wc", "We", "Wj", "Wf" (exactly as
 * written, the W upper case, the letter lower case). RF_EINVAL otherwise or
 * if a pointer is NULL. */
rf_status rf_weighting_from_name(const char *name, rf_weight *w);

/* The canonical name of w ("Wk", ...), or "?" if w is not a weighting. */
const char *rf_weighting_name(rf_weight w);

/* Complex weighting W(j2πf) of the formula above at f_hz ≥ 0 (W(0) = 0,
 * finite for every finite f). NaN + jNaN if w is not a weighting or f_hz is
 * negative or NaN; 0 at f_hz = +inf. */
RF_CPLX_RETURNS_BEGIN
rf_complex rf_weighting_response(rf_weight w, double f_hz);
RF_CPLX_RETURNS_END

/* |W(j2πf)|, the weighting factor tabulated in ISO 2631-1 Tables 3 and 4.
 * Same domain as rf_weighting_response. */
double rf_weighting_gain(rf_weight w, double f_hz);

#ifdef __cplusplus
}
#endif

#endif
