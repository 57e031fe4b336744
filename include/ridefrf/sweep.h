/* ridefrf — parameter studies: the values of one or two model parameters,
 * applied to a base model point by point, and the partition of a study into
 * shards.
 *
 * A parameter is any key of the model's kind (rf_model_key_find) or one of
 * three derived quarter-car parameters, each of which sets one key from the
 * point's other keys:
 *     zeta             body damping ratio cs/(2√(ks·ms))   sets cs = 2ζ√(ks·ms)
 *     mass_ratio       ms/mu                               sets mu = ms/r
 *     stiffness_ratio  kt/ks                               sets kt = r·ks
 * The derived parameters are defined for quarter models only: a half or full
 * car has no single body mass per corner or damping ratio to refer to, so a
 * derived name on those models is an RF_EPARSE error that says which keys to
 * sweep instead (csf/csr, muf/mur, ktf/ktr).
 *
 * Specs (the CLI's --param):
 *     KEY=v1,v2,...          listed values, used as given (at most
 *                            RF_SWEEP_MAX_LIST)
 *     KEY1,KEY2,...=VALUES   linked model keys (at most RF_SWEEP_MAX_LINKED,
 *                            no derived parameters): KEY1 takes the values
 *                            and every other key is scaled by the same
 *                            factor, value / KEY1's base value, so their
 *                            ratios stay those of the base model
 *                            (csf,csr=1000:3000:5 keeps the front/rear
 *                            damping balance); when KEY1's base value is 0
 *                            they all take the value
 *     KEY=start:stop:count   count values, both ends included, linear, or
 *                            geometric when log is set (start, stop > 0);
 *                            count 1 gives start alone
 * Numbers: [+-]digits[.digits][(e|E)[+-]digits], finite; no hex, nan, inf.
 *
 * Two parameters make a grid; point index idx runs the first (outer)
 * parameter slowest: idx = i0·count1 + i1. At each point model keys are set
 * first and derived parameters after them, so zeta always refers to the
 * point's own ks and ms. Nothing here prints or allocates. */
#ifndef RIDEFRF_SWEEP_H
#define RIDEFRF_SWEEP_H

#include <stddef.h>
#include "ridefrf/model.h"
#include "ridefrf/modal.h"
#include "ridefrf/status.h"
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_SWEEP_MAX_PARAM 2          /* one parameter, or a grid of two */
#define RF_SWEEP_MAX_LINKED 4         /* keys moved together by one parameter */
#define RF_SWEEP_MAX_LIST 4096        /* listed values per parameter */
#define RF_SWEEP_MAX_COUNT 100000000u /* values per parameter, and grid points */

typedef enum {
    RF_SWEEP_KEY = 0,          /* a model key, set directly */
    RF_SWEEP_ZETA,             /* cs = 2·zeta·√(ks·ms) */
    RF_SWEEP_MASS_RATIO,       /* mu = ms / mass_ratio */
    RF_SWEEP_STIFFNESS_RATIO   /* kt = stiffness_ratio · ks */
} rf_sweep_kind;

typedef struct {
    char name[RF_NAME_MAX];   /* as written: "cs", "zeta", ... */
    rf_sweep_kind kind;
    rf_key key;               /* the model key the parameter sets */
    size_t nlinked;           /* linked keys after the first (KEY1,KEY2,...=) */
    rf_key linked[RF_SWEEP_MAX_LINKED - 1];
    int range;                /* 1: start:stop:count; 0: a list */
    int log;                  /* range spaced geometrically */
    double start, stop;       /* range ends */
    size_t count;             /* number of values (range or list) */
    double list[RF_SWEEP_MAX_LIST];
} rf_sweep_param;

typedef struct {
    size_t np;                            /* 1 or 2 */
    rf_sweep_param p[RF_SWEEP_MAX_PARAM]; /* p[0] is the outer loop */
    size_t npoints;                       /* product of the counts */
} rf_sweep;

/* Parse one spec for a model of this kind; log makes ranges geometric.
 * Returns RF_OK, RF_EINVAL for NULL pointers or a bad kind, or RF_EPARSE
 * (leaving *p unspecified) with one line in err, e.g.
 *   --param 'csx=1,2': unknown parameter 'csx' for a quarter model (did you mean 'cs'?)
 *   --param 'cs=1:2:0': count must be a whole number from 1 to 100000000
 *   --param 'cs=0:10:5': --log needs start and stop > 0
 *   --param 'zeta=0.2': zeta is defined for quarter models (on a half car sweep csf or csr)
 * Value ranges are not checked here: rf_sweep_point validates each model. */
rf_status rf_sweep_param_parse(rf_model_kind kind, const char *spec, int log,
                               rf_sweep_param *p, char *err, size_t errlen);

/* The i-th value of p (i < p->count): the listed value, or
 *   linear     start + (stop − start)·i/(count − 1)
 *   geometric  start·(stop/start)^(i/(count − 1))
 * exact at both ends. NaN for i out of range or NULL p. */
double rf_sweep_param_value(const rf_sweep_param *p, size_t i);

/* Parse nspec (1 or 2) specs into *s. Besides rf_sweep_param_parse's
 * errors: a key swept twice, or swept both directly and through a derived
 * parameter ("zeta sets cs, which --param cs also sweeps"), or more than
 * RF_SWEEP_MAX_COUNT grid points: RF_EPARSE. */
rf_status rf_sweep_init(rf_sweep *s, rf_model_kind kind, const char *const *specs,
                        size_t nspec, int log, char *err, size_t errlen);

/* The model at grid point idx (< s->npoints): base with the point's values
 * applied, then validated (rf_model_validate with source). values (may be
 * NULL) receives the s->np parameter values; the key a parameter set is
 * out->v[s->p[j].key]. Returns RF_OK, RF_EINVAL (NULL, idx out of range,
 * base of another kind), or RF_EPARSE with e.g.
 *   "ms = -5: model.car: key 'ms': must be > 0 (got -5)"
 *   "mass_ratio = 0: must be > 0 (it sets mu = ms/mass_ratio)"
 * naming the point's values. */
rf_status rf_sweep_point(const rf_sweep *s, const rf_model *base, const char *source,
                         size_t idx, rf_model *out, double *values, char *err,
                         size_t errlen);

/* Shard i of n (1-based: i = 1..n) of total items, as the half-open range
 * [*begin, *end): contiguous, disjoint, in order, covering 0..total−1, sizes
 * differing by at most one (the first total mod n shards get one more).
 * Shards beyond total are empty (n > total is allowed). RF_EINVAL for
 * n == 0, i outside 1..n or NULL pointers. */
rf_status rf_sweep_shard(size_t total, size_t i, size_t n, size_t *begin, size_t *end);

/* Parse "i/n" (whole numbers, 1 <= i <= n <= RF_SWEEP_MAX_SHARDS). RF_EPARSE
 * with "--shard '0/3': ..." otherwise. */
#define RF_SWEEP_MAX_SHARDS 1000000000u
rf_status rf_sweep_shard_parse(const char *text, size_t *i, size_t *n, char *err,
                               size_t errlen);

/* The body and wheel-hop modes of a system, from rf_modal_analyze with
 * shapes. A mode's kinetic-energy share on the body (a seat counts with it) is
 *     Σ_body m_ii |φ_i|² / Σ_all m_ii |φ_i|²
 * (M is diagonal). Only oscillatory modes (fd > 0) count. body receives the
 * lowest-fn mode with body share > 1/2 (bounce for the half and full car),
 * hop the lowest-fn mode with body share < 1/2 (the first wheel hop).
 * A mode not found has fn_hz = fd_hz = zeta = NaN. Returns
 * rf_modal_analyze's status. */
rf_status rf_sweep_modes(const rf_system *s, rf_mode *body, rf_mode *hop);

#ifdef __cplusplus
}
#endif

#endif
