/* ridefrf — modal analysis of the free, damped system (doc/interface.md §5).
 *
 * Eigenvalues λ of the 2n-by-2n state matrix
 *     A = [ 0  I ; −M⁻¹K  −M⁻¹C ]
 * give, per complex pair, fn = |λ|/2π, fd = |Im λ|/2π, zeta = −Re λ/|λ|;
 * each real (overdamped) pole is its own mode with fd = 0, zeta = 1 (as the
 * interface states; its fn is |λ|/2π). */
#ifndef RIDEFRF_MODAL_H
#define RIDEFRF_MODAL_H

#include "ridefrf/cplx.h"
#include <stddef.h>
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_MAX_MODE (2 * RF_MAX_DOF)

typedef struct {
    double fn_hz, fd_hz, zeta;
    rf_complex lambda;             /* the eigenvalue with Im λ >= 0 */
    rf_complex shape[RF_MAX_DOF];  /* DOF amplitudes, largest = 1 */
} rf_mode;

/* Modes sorted by fn_hz; *nmodes receives their count (<= RF_MAX_MODE).
 * Shapes are computed when want_shapes is non-zero (inverse iteration on
 * K + λC + λ²M). */
rf_status rf_modal_analyze(const rf_system *s, int want_shapes,
                           rf_mode *modes, size_t *nmodes);

#ifdef __cplusplus
}
#endif

#endif
