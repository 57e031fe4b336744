/* Test helpers: building models in code. */
#ifndef RIDEFRF_TEST_VEHICLE_H
#define RIDEFRF_TEST_VEHICLE_H

#include <string.h>
#include "ridefrf/model.h"

static inline void set_key(rf_model *m, rf_key k, double v)
{
    m->v[k] = v;
    m->set[k] = 1;
}

static inline rf_model quarter_car(double ms, double mu, double ks, double cs, double kt,
                                   double ct)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_QUARTER;
    set_key(&m, RF_K_MS, ms); set_key(&m, RF_K_MU, mu); set_key(&m, RF_K_KS, ks);
    set_key(&m, RF_K_CS, cs); set_key(&m, RF_K_KT, kt); set_key(&m, RF_K_CT, ct);
    return m;
}

/* The full car of the four-poster suites (anti-roll bars, no tire damping). */
static inline rf_model fourposter_full_car(void)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_FULL;
    set_key(&m, RF_K_MS, 1385); set_key(&m, RF_K_IX, 512); set_key(&m, RF_K_IY, 2140);
    set_key(&m, RF_K_A, 1.185); set_key(&m, RF_K_B, 1.515); set_key(&m, RF_K_TF, 1.55);
    set_key(&m, RF_K_TR, 1.53); set_key(&m, RF_K_MUF, 42); set_key(&m, RF_K_MUR, 38);
    set_key(&m, RF_K_KSF, 27400); set_key(&m, RF_K_KSR, 23100); set_key(&m, RF_K_CSF, 2150);
    set_key(&m, RF_K_CSR, 1880); set_key(&m, RF_K_KTF, 212000); set_key(&m, RF_K_KTR, 205000);
    set_key(&m, RF_K_KARBF, 9100); set_key(&m, RF_K_KARBR, 4300);
    return m;
}

#endif
