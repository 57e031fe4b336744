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

#endif
