/* ridefrf — measured road profiles: read a longitudinal profile file and
 * stream it into a road spectrum (spectrum.h), never holding the whole
 * profile in memory.
 *
 * File: a whitespace table, '#' starts a comment (also after values); the
 * last comment line before the first data row names the columns:
 *     x z                  one track: distance (m), elevation (m)
 *     x z_left z_right     two tracks (left and right wheel paths)
 * Names may carry a unit: x or x_m (metres); elevations z, z_m (metres) or
 * z_mm (millimetres, converted); every elevation column in the same unit
 * (a mix of units is an error). Distances strictly increase. Spacing:
 * uniform when every step is within RF_PROFILE_UNIFORM_TOL of the mean step
 * dx = (x_last − x_first)/(N − 1) (the samples are then taken on the exact
 * grid x_first + i·dx); otherwise the profile is resampled on that grid by
 * linear interpolation (resampled = 1, a warning for the caller to show),
 * unless a step exceeds RF_PROFILE_MAX_GAP·dx (a gap: refused). At least
 * RF_PROFILE_MIN_POINTS points (a spectrum needs 4 segments of 32).
 *
 * Errors (RF_EPARSE, RF_EIO for an unreadable file) write one line to err:
 *   "FILE:LINE: column 'z': value 'nan' is not finite"
 *   "FILE:LINE: distance 3.2 m is not greater than 3.4 m on line 9"
 *   "FILE:LINE: 2 values, the header (line 3) names 3 columns"
 *   "FILE:LINE: column 'zz': unknown column (did you mean 'z'?)"
 *   "FILE:LINE: columns 'z_left_mm' and 'z_right_m': mixed units"
 *   "FILE: one point: a profile needs at least 128 points"
 *   "FILE: no header line naming the columns (# x z or # x z_left z_right)"
 * Never prints. */
#ifndef RIDEFRF_PROFILE_H
#define RIDEFRF_PROFILE_H

#include <stddef.h>
#include "ridefrf/spectrum.h"
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_PROFILE_UNIFORM_TOL 0.01   /* relative step deviation still uniform */
#define RF_PROFILE_MAX_GAP 4.0        /* largest step, in mean steps */
#define RF_PROFILE_MIN_POINTS 128
#define RF_PROFILE_MAX_LINE 4096      /* bytes per line */
#define RF_PROFILE_MAX_ABS 1e9        /* largest |value| accepted, in file units */

typedef struct {
    size_t npoints;        /* data rows */
    size_t ntrack;         /* 1 or 2 */
    double x_first_m, x_last_m, dx_m;
    double step_min_m, step_max_m;
    int resampled;         /* spacing uneven: resampled on the uniform grid */
    size_t nsamples;       /* samples streamed (npoints unless resampled) */
    double z_scale;        /* 1 (m) or 1e-3 (mm) */
} rf_profile_info;

/* First pass: validate the whole file and fill *info. */
rf_status rf_profile_scan(const char *path, rf_profile_info *info, char *err, size_t errlen);

/* Second pass: stream the (resampled) profile into a new spectrum with the
 * segment length rf_spectrum_segment(nsamples), finished. *out is the
 * caller's (rf_spectrum_free). RF_EIO/RF_EPARSE if the file changed since
 * the scan, RF_ENOMEM, RF_EINVAL for bad arguments. */
rf_status rf_profile_spectrum(const char *path, const rf_profile_info *info,
                              rf_spectrum **out, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
