/* ridefrf — frequency response of a vehicle system.
 *
 * For excitation frequency ω = 2π f the DOF response to the road inputs is
 *     X(ω) = (K − ω²M + jωC)⁻¹ (Kr + jωCr)      (n-by-nw)
 * and to a unit force on DOF d it is the d-th column of (K − ω²M + jωC)⁻¹.
 * A workspace holds the system and the factorisation; evaluation allocates
 * nothing. */
#ifndef RIDEFRF_FRF_H
#define RIDEFRF_FRF_H

#include <complex.h>
#include <stddef.h>
#include "ridefrf/system.h"

typedef struct rf_frf rf_frf;

/* Workspace for one system; returns NULL on allocation failure. The system
 * is copied. */
rf_frf *rf_frf_alloc(const rf_system *s);
void rf_frf_free(rf_frf *w);

/* DOF responses to every wheel input at f_hz: x is n-by-nw row-major.
 * Returns RF_OK, RF_EILLCOND (result computed, digits lost), or RF_ESINGULAR
 * (x filled with NaN). */
rf_status rf_frf_dofs(rf_frf *w, double f_hz, double complex *x);

/* Responses of nout outputs to one input at f_hz, written to h[0..nout).
 * Same return codes as rf_frf_dofs; on RF_ESINGULAR h holds NaN + jNaN
 * except where the output is infinite in a defined way. */
rf_status rf_frf_eval(rf_frf *w, const rf_input *in, const rf_output *outs,
                      size_t nout, double f_hz, double complex *h);

/* Reciprocal condition estimate of the last factorisation (0 = singular). */
double rf_frf_rcond(const rf_frf *w);

#endif
