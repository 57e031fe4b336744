/* ridefrf — diagnosis from records of any excitation (records.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "diagnose/carfric.h"
#include "diagnose/diag_util.h"
#include "ridefrf/estimate.h"
#include "ridefrf/frf.h"
#include "ridefrf/records.h"
#include "ridefrf/rig.h"
#include "ridefrf/rig_car.h"

/* Records whose fit loss on held-out data exceeds the training loss by
 * this factor disagree (a repeat that the fitted model does not predict). */
#define DISAGREE 3.0

/* Non-parametric estimates of one record: per column, the bins; and the
 * inputs they are relative to (pads = 0: the quarter car's road, and its
 * actuator when recorded unless road_only; pads = 1: ni wheel pads of a
 * half or full car). road_only: road and actuator proved collinear, so the
 * estimate is relative to the road with the actuator's part left in (the
 * gaps then compare it with the same estimate from the model's simulated
 * outputs), and cond holds the two-input conditions of the bins. */
typedef struct {
    rf_est_bin *bin[RF_UPDATE_MAX_OUT];
    size_t nbin[RF_UPDATE_MAX_OUT];
    int pads, road_only;
    size_t ni, pad[2];
    double *cond;
    size_t ncond;
} est;

static void est_free(est *e)
{
    size_t j;
    for (j = 0; j < RF_UPDATE_MAX_OUT; j++) free(e->bin[j]);
    memset(e->bin, 0, sizeof e->bin);
    memset(e->nbin, 0, sizeof e->nbin);
    free(e->cond);
    e->cond = NULL;
    e->ncond = 0;
}

/* The model's side of a gap comes from its simulated outputs. */
static int simulated(const est *e)
{
    return e->pads || e->road_only;
}

static size_t inputs(const rf_record *r, const est *e, const double **u)
{
    size_t i;
    if (e->pads) {
        for (i = 0; i < e->ni; i++) u[i] = r->u[e->pad[i]];
        return e->ni;
    }
    u[0] = r->u[0];
    u[1] = r->act;
    return r->act && !e->road_only ? 2 : 1;
}

static double power(const double *u, size_t n)
{
    double m = 0, v = 0;
    size_t k;
    if (!u) return 0;
    for (k = 0; k < n; k++) m += u[k];
    m /= (double)n;
    for (k = 0; k < n; k++) v += (u[k] - m) * (u[k] - m);
    return v / (double)n;
}

/* A half or full car's record: the reference pad is the one that moves
 * most; a half car whose other pad moves too is estimated against both
 * pads (per pad) once they prove independent enough (est_settle), else
 * against the reference alone, the other pad's part then being the same in
 * the measured and the simulated estimates that a gap compares. */
static void est_pads(const rf_record *r, size_t nw, est *e)
{
    double p[RF_MAX_WHEEL] = {0}, best = 0;
    size_t w;
    memset(e, 0, sizeof *e);
    e->pads = 1;
    e->ni = 1;
    for (w = 0; w < nw; w++) {
        p[w] = power(r->u[w], r->ns);
        if (p[w] > best) { best = p[w]; e->pad[0] = w; }
    }
    if (nw == 2 && p[1 - e->pad[0]] > 1e-4 * best) {
        e->ni = 2;
        e->pad[0] = 0;
        e->pad[1] = 1;
    }
}

static rf_status estimate(const rf_record *r, double lo, double hi, est *e)
{
    const double *u[2];
    size_t ni = inputs(r, e, u), j;
    rf_status st;
    for (j = 0; j < r->nout; j++) {
        e->bin[j] = malloc(RF_REC_MAX_BINS * sizeof *e->bin[j]);
        if (!e->bin[j]) return RF_ENOMEM;
        st = rf_estimate_lrm(u, ni, r->y[j], r->ns, r->dt_s, lo, hi, e->bin[j],
                             RF_REC_MAX_BINS, &e->nbin[j]);
        if (st != RF_OK) return st;
    }
    return RF_OK;
}

static double median_of(double *v, size_t m)
{
    size_t i, j;
    for (i = 1; i < m; i++)   /* insertion sort: a few hundred bins */
        for (j = i; j > 0 && v[j] < v[j - 1]; j--) { double t = v[j]; v[j] = v[j - 1]; v[j - 1] = t; }
    return m ? v[m / 2] : 1;
}

/* Bins of e whose estimate is reliable for every input. */
static size_t reliable(const est *e, size_t nout)
{
    size_t j, k, i, n = 0, ni = e->pads ? e->ni : 1;
    for (j = 0; j < nout; j++)
        for (k = 0; k < e->nbin[j]; k++) {
            int ok = 1;
            for (i = 0; i < ni; i++) ok &= e->bin[j][k].rel_err[i] <= RF_REC_BIN_ERR;
            n += (size_t)ok;
        }
    return n;
}

/* estimate() for a quarter car; with an actuator recorded, relative to the
 * road alone (road_only) when the two inputs are nearly collinear over the
 * band (median condition above RF_REC_COLLINEAR): their paths cannot be
 * told apart, and the two-input estimate would be noise. */
static rf_status est_quarter(const rf_record *r, double lo, double hi, est *e)
{
    rf_status st = estimate(r, lo, hi, e);
    double *v, med;
    size_t k, n = e->nbin[0];
    if (st != RF_OK || !r->act || n == 0) return st;
    if (!(v = malloc(n * sizeof *v))) return RF_ENOMEM;
    for (k = 0; k < n; k++) v[k] = e->bin[0][k].cond;
    med = median_of(v, n);
    for (k = 0; k < n; k++) v[k] = e->bin[0][k].cond;   /* median_of sorted them */
    if (!(med > RF_REC_COLLINEAR)) { free(v); return RF_OK; }
    est_free(e);
    e->road_only = 1;
    e->cond = v;
    e->ncond = n;
    return estimate(r, lo, hi, e);
}

/* estimate() for a half car's two pads, falling back to the reference pad
 * alone (the pad that moves most) when they are nearly collinear over the
 * band (a pattern, a delayed road: median condition above
 * RF_REC_COLLINEAR), or when separating them leaves fewer than half as many
 * reliable bins as the reference alone. */
static rf_status est_settle(const rf_record *r, double lo, double hi, est *e)
{
    est one = *e;
    rf_status st;
    double med = INFINITY;
    if (!e->pads) return est_quarter(r, lo, hi, e);
    if (e->ni != 2) return estimate(r, lo, hi, e);
    one.ni = 1;
    one.pad[0] = power(r->u[1], r->ns) > power(r->u[0], r->ns) ? 1 : 0;
    if ((st = estimate(r, lo, hi, &one)) != RF_OK) { est_free(&one); return st; }
    st = estimate(r, lo, hi, e);
    if (st == RF_OK && e->nbin[0]) {
        double *v = malloc(e->nbin[0] * sizeof *v);
        size_t k;
        if (!v) st = RF_ENOMEM;
        for (k = 0; v && k < e->nbin[0]; k++) v[k] = e->bin[0][k].cond;
        if (v) med = median_of(v, e->nbin[0]);
        free(v);
    }
    if (st == RF_ENOMEM) { est_free(&one); return st; }
    if (st == RF_OK && med <= RF_REC_COLLINEAR &&
        2 * reliable(e, r->nout) >= reliable(&one, r->nout)) {
        est_free(&one);
        return RF_OK;
    }
    est_free(e);
    *e = one;
    return RF_OK;
}

/* Squared dB residuals per (system output, pad, band). */
typedef double gap_ss[RF_UPDATE_MAX_OUT][RF_MAX_WHEEL][RF_BAND_COUNT];
typedef size_t gap_cnt[RF_UPDATE_MAX_OUT][RF_MAX_WHEEL][RF_BAND_COUNT];

/* One bin's squared dB residual of model against measured estimate; into
 * sum/count, and per (output, pad, band) when ss/cnt are given. */
static void add_bin(double f_hz, rf_complex model, rf_complex meas, size_t out, size_t pad,
                    const double *band_lo, double *sum, double *count, gap_ss *ss, gap_cnt *cnt)
{
    double d = 20 * log10(cabs(model) / cabs(meas));
    if (!isfinite(d)) return;
    *sum += d * d;
    *count += 1;
    if (ss) {
        rf_band bd = rf_band_of(f_hz, band_lo);
        (*ss)[out][pad][bd] += d * d;
        (*cnt)[out][pad][bd]++;
    }
}

/* Accumulate the squared dB residual of model m on the reliable bins of
 * record r (a quarter car: its exact road response). */
static rf_status gap_sums(const rf_model *m, const rf_record *r, const est *e,
                          const double *band_lo, double *sum, double *count, gap_ss *ss,
                          gap_cnt *cnt)
{
    rf_system s;
    rf_input in;
    rf_frf *w;
    size_t j, k;
    if (rf_system_assemble(m, &s) != RF_OK || rf_system_input(&s, "road", 0, &in) != RF_OK)
        return RF_EINVAL;
    if (!(w = rf_frf_alloc(&s))) return RF_ENOMEM;
    for (j = 0; j < r->nout; j++) {
        rf_output o;
        rf_system_output(&s, r->out[j], &o);
        for (k = 0; k < e->nbin[j]; k++) {
            const rf_est_bin *b = &e->bin[j][k];
            double complex h;
            if (!(b->rel_err[0] <= RF_REC_BIN_ERR)) continue;
            rf_frf_eval(w, &in, &o, 1, b->f_hz, &h);
            add_bin(b->f_hz, h, b->h[0], r->out[j], 0, band_lo, sum, count, ss, cnt);
        }
    }
    rf_frf_free(w);
    return RF_OK;
}

static int has_effect(const rf_rig_effects *fx)
{
    rf_rig_effects none = rf_rig_effects_none();
    return fx && !(fx->friction_body_n == none.friction_body_n &&
                   fx->friction_susp_n == none.friction_susp_n && isnan(fx->c_comp) &&
                   isnan(fx->c_reb) && isinf(fx->kb) && isnan(fx->static_load_n) &&
                   fx->k3 == 0 && !fx->damper);
}

/* The outputs of model (m, fx, gain) on record r from its start (rest, or the
 * released state x0): y (nout·ns). */
static rf_status predict(const rf_model *m, const rf_rig_effects *fx, double gain,
                         const rf_record *r, double *y)
{
    return has_effect(fx) ? rf_nlrec_predict(m, fx, gain, r, 0, y)
                          : rf_update_predict(m, gain, r, 0, y);
}

/* es: empty, with e's estimator and inputs. */
static void est_like(const est *e, est *es)
{
    *es = *e;
    memset(es->bin, 0, sizeof es->bin);
    memset(es->nbin, 0, sizeof es->nbin);
    es->cond = NULL;   /* e's own */
    es->ncond = 0;
}

/* The estimate, by the estimator and inputs of e, of record r's response
 * with the outputs y (nout·ns) in place of the measured ones. */
static rf_status estimate_of_y(const rf_record *r, const double *y, const est *e, double lo,
                               double hi, est *es)
{
    rf_record s = *r;
    size_t j;
    est_like(e, es);
    for (j = 0; j < r->nout; j++) s.y[j] = y + j * r->ns;
    return estimate(&s, lo, hi, es);
}

/* The estimate of the response of model m (with rig effects fx; NULL or
 * none: linear) driven by record r, by the estimator and inputs of e. */
static rf_status sim_estimate(const rf_model *m, const rf_rig_effects *fx, double gain,
                              const rf_record *r, const est *e, double lo, double hi, est *es)
{
    double *y = malloc(r->nout * r->ns * sizeof *y);
    rf_status st;
    est_like(e, es);
    if (!y) return RF_ENOMEM;
    if ((st = predict(m, fx, gain, r, y)) == RF_OK) st = estimate_of_y(r, y, e, lo, hi, es);
    free(y);
    return st;
}

/* gap_sums of the estimate es from a model's simulated outputs against the
 * measured one e: per input of e. */
static rf_status gap_bins(const rf_record *r, const est *e, const est *es, const double *band_lo,
                          double *sum, double *count, gap_ss *ss, gap_cnt *cnt)
{
    size_t j, k, i, ni = e->pads ? e->ni : 1;
    for (j = 0; j < r->nout; j++) {
        if (es->nbin[j] != e->nbin[j]) return RF_EINVAL;
        for (k = 0; k < e->nbin[j]; k++)
            for (i = 0; i < ni; i++) {
                const rf_est_bin *b = &e->bin[j][k];
                if (!(b->rel_err[i] <= RF_REC_BIN_ERR)) continue;
                add_bin(b->f_hz, es->bin[j][k].h[i], b->h[i], r->out[j], e->pads ? e->pad[i] : 0,
                        band_lo, sum, count, ss, cnt);
            }
    }
    return RF_OK;
}

/* gap_sums against the estimate from model m's simulated outputs (a
 * nonlinear effect fx, or a half or full car). */
static rf_status gap_sums_sim(const rf_model *m, const rf_rig_effects *fx, double gain,
                              const rf_record *r, const est *e, double lo, double hi,
                              const double *band_lo, double *sum, double *count, gap_ss *ss,
                              gap_cnt *cnt)
{
    est es;
    rf_status st = sim_estimate(m, fx, gain, r, e, lo, hi, &es);
    if (st == RF_OK) st = gap_bins(r, e, &es, band_lo, sum, count, ss, cnt);
    est_free(&es);
    return st;
}

/* ---- free-decay records ------------------------------------------------ */

typedef struct { size_t k0, k1, kpk; double amp; } half_cycle;

/* Half-cycles of y about its final value *rest, down to RF_REC_DECAY_FLOOR of
 * the first, sign changes beyond 3 noise sigma too; none when the decay is
 * not RF_REC_DECAY_SNR times the noise; hc malloc'd (caller frees). */
static size_t half_cycles(const double *y, size_t ns, double *rest, half_cycle **hc)
{
    size_t k, n = 0, cap = 64, tail = ns / 10 ? ns / 10 : 1;
    double r = 0, a0 = 0, h, sigma;
    int sign = 0;
    *hc = NULL;
    for (k = ns - tail; k < ns; k++) r += y[k];
    r /= (double)tail;
    *rest = r;
    for (k = 0; k < ns; k++) a0 = fmax(a0, fabs(y[k] - r));
    sigma = rf_diag_noise_sigma(y, ns);
    if (!(a0 > RF_REC_DECAY_SNR * sigma) || !(*hc = malloc(cap * sizeof **hc))) return 0;
    h = fmax(RF_REC_DECAY_HYST * a0, 3 * sigma);
    for (k = 0; k < ns; k++) {
        double d = y[k] - r;
        int sg = d > h ? 1 : d < -h ? -1 : 0;
        if (sg && sg != sign) {
            if (n && (*hc)[n - 1].amp < RF_REC_DECAY_FLOOR * (*hc)[0].amp) break;
            if (n == cap) {
                half_cycle *g = realloc(*hc, 2 * cap * sizeof *g);
                if (!g) break;
                *hc = g;
                cap *= 2;
            }
            if (n) (*hc)[n - 1].k1 = k;
            (*hc)[n].k0 = k;
            (*hc)[n].k1 = ns;
            (*hc)[n].kpk = k;
            (*hc)[n].amp = 0;
            n++;
            sign = sg;
        }
        if (n && sg == sign && fabs(d) > (*hc)[n - 1].amp) {
            (*hc)[n - 1].amp = fabs(d);
            (*hc)[n - 1].kpk = k;
        }
    }
    while (n > 1 && (*hc)[n - 1].amp < RF_REC_DECAY_FLOOR * (*hc)[0].amp) n--;
    return n;
}

rf_decay_shape rf_decay_shape_of(const double *y, size_t ns, double dt_s)
{
    rf_decay_shape d;
    half_cycle *hc;
    size_t n, i, m, a, b;
    memset(&d, 0, sizeof d);
    d.f_hz = d.decrement_early = d.decrement_late = NAN;
    if (!y || ns < 4 || !(dt_s > 0)) return d;
    n = half_cycles(y, ns, &d.rest, &hc);
    d.nhalf = n;
    if (n) d.first_amp = hc[0].amp;
    if (n >= 3)   /* the first starts at the release, not at a crossing */
        d.f_hz = (double)(n - 2) / (2.0 * dt_s * (double)(hc[n - 1].k0 - hc[1].k0));
    m = n >= 2 ? n - 2 : 0;   /* decrements ln(A_i / A_{i+2}) */
    if (m >= 3) {
        double se = 0, sl = 0;
        a = m / 3;
        b = m - a;
        for (i = 0; i < a; i++) se += log(hc[i].amp / hc[i + 2].amp);
        for (i = b; i < m; i++) sl += log(hc[i].amp / hc[i + 2].amp);
        d.decrement_early = se / (double)a;
        d.decrement_late = sl / (double)(m - b);
    }
    free(hc);
    return d;
}

int rf_decay_friction(const rf_decay_shape *d)
{
    if (!d || !d->nhalf) return 0;
    return d->decrement_late > RF_REC_DECAY_GROWTH * d->decrement_early ||
           fabs(d->rest) > RF_REC_DECAY_OFFREST * d->first_amp;
}

static void decay_sums_y(const rf_record *r, const double *y, const double *band_lo, double *sum,
                         double *count, gap_ss *ss, gap_cnt *cnt);

/* gap_sums for a free-decay record: per measured half-cycle (header). */
static rf_status decay_sums(const rf_model *m, const rf_rig_effects *fx, double gain,
                            const rf_record *r, const double *band_lo, double *sum,
                            double *count, gap_ss *ss, gap_cnt *cnt)
{
    double *y = malloc(r->nout * r->ns * sizeof *y);
    rf_status st;
    if (!y) return RF_ENOMEM;
    if ((st = predict(m, fx, gain, r, y)) == RF_OK) decay_sums_y(r, y, band_lo, sum, count, ss, cnt);
    free(y);
    return st;
}

/* decay_sums on the model's outputs y (nout·ns). */
static void decay_sums_y(const rf_record *r, const double *y, const double *band_lo, double *sum,
                         double *count, gap_ss *ss, gap_cnt *cnt)
{
    size_t j, i, k;
    {
        for (j = 0; j < r->nout; j++) {
            const double *ym = y + j * r->ns;
            half_cycle *hc;
            double rest, rm = 0, f;
            size_t n = half_cycles(r->y[j], r->ns, &rest, &hc), tail = r->ns / 10 ? r->ns / 10 : 1;
            rf_decay_shape sh = rf_decay_shape_of(r->y[j], r->ns, r->dt_s);
            f = isfinite(sh.f_hz) ? sh.f_hz : 0.0;
            for (k = r->ns - tail; k < r->ns; k++) rm += ym[k];
            rm /= (double)tail;
            for (i = 0; i < n; i++) {   /* the model's gain g onto the measured half-cycle */
                double sxy = 0, sxx = 0;
                for (k = hc[i].k0; k < hc[i].k1; k++) {
                    sxy += (ym[k] - rm) * (r->y[j][k] - rest);
                    sxx += (ym[k] - rm) * (ym[k] - rm);
                }
                add_bin(f, sxy > 0.01 * sxx ? sxx / sxy : 100.0, 1.0, r->out[j], 0, band_lo, sum,
                        count, ss, cnt);
            }
            free(hc);
        }
    }
}

/* Decay shapes of record r (index ri) measured and under the two models. */
static rf_status decay_shapes(const rf_model *bare, const rf_model *fin, const rf_rig_effects *fx,
                              double gain, const rf_record *r, size_t ri,
                              rf_records_diagnosis *out)
{
    double *yb = malloc(2 * r->nout * r->ns * sizeof *yb), *yf;
    size_t j;
    rf_status st;
    if (!yb) return RF_ENOMEM;
    yf = yb + r->nout * r->ns;
    if ((st = predict(bare, NULL, 1.0, r, yb)) == RF_OK &&
        (st = predict(fin, fx, gain, r, yf)) == RF_OK)
        for (j = 0; j < r->nout && out->ndecay < RF_REC_MAX_DECAY; j++) {
            size_t q = out->ndecay++;
            out->decay[q].record = ri;
            out->decay[q].column = j;
            out->decay[q].meas = rf_decay_shape_of(r->y[j], r->ns, r->dt_s);
            out->decay[q].before = rf_decay_shape_of(yb + j * r->ns, r->ns, r->dt_s);
            out->decay[q].after = rf_decay_shape_of(yf + j * r->ns, r->ns, r->dt_s);
        }
    free(yb);
    return st;
}

/* ---- friction on half and full cars' free decays ----------------------- */

rf_status rf_records_car_predict(const rf_model *m, const rf_corner_effect *fx, size_t nfx,
                                 const rf_record *r, double *y)
{
    rf_system s;
    rf_rig_car_record rr;
    double *buf;
    size_t w, j, no;
    rf_status st;
    if (!m || !r || !y || (nfx && !fx) || rf_system_assemble(m, &s) != RF_OK) return RF_EINVAL;
    no = rf_system_output_count(&s);
    memset(&rr, 0, sizeof rr);
    rr.ns = r->ns;
    rr.dt_s = r->dt_s;
    for (w = 0; w < s.nw; w++) rr.zr[w] = r->u[w];
    rr.x0 = r->x0;
    if (!(buf = malloc(no * r->ns * sizeof *buf))) return RF_ENOMEM;
    st = rf_rig_car_drive(m, fx, nfx, NULL, &rr, buf, NULL);
    for (j = 0; st == RF_OK && j < r->nout; j++) {
        if (r->out[j] >= no) { st = RF_EINVAL; break; }
        memcpy(y + j * r->ns, buf + r->out[j] * r->ns, r->ns * sizeof *y);
    }
    free(buf);
    return st;
}

/* The sliding part of a decay: up to the end of the body heave's last
 * half-cycle above CAR_SLIDE of the first. Where friction holds the body,
 * a regularised law (real seals, or a simulator's F·tanh(v/v0)) creeps
 * while the rig's exact stick-slip does not; the amplitude lost per
 * half-cycle while sliding is what fixes F. */
#define CAR_SLIDE 0.1
static size_t slide_end(const rf_record *r)
{
    size_t j, n, i, end = r->ns;
    half_cycle *hc;
    double rest;
    for (j = 0; j < r->nout && r->out[j] != 0; j++) {}
    if (j == r->nout) return r->ns;
    n = half_cycles(r->y[j], r->ns, &rest, &hc);
    for (i = 1; i < n; i++)
        if (hc[i].amp < CAR_SLIDE * hc[0].amp) { end = hc[i].k0; break; }
    free(hc);
    return end;
}

static double rms_db(double sum, double count)
{
    return count > 0 ? sqrt(sum / count) : NAN;
}

static void nrmse_y(const rf_record *r, const double *y, double *nrmse)
{
    size_t j, k;
    for (j = 0; j < r->nout; j++) {
        double mean = 0, e = 0, v = 0;
        for (k = 0; k < r->ns; k++) mean += r->y[j][k] - y[j * r->ns + k];
        mean /= (double)r->ns;
        for (k = 0; k < r->ns; k++) {
            double d = r->y[j][k] - y[j * r->ns + k] - mean;
            e += d * d;
            v += r->y[j][k] * r->y[j][k];
        }
        nrmse[j] = v > 0 ? sqrt(e / v) : NAN;
    }
}

/* The corner model fm's outputs on record R into y, its gap sums (a free
 * decay's per half-cycle, else against R's estimate E over [lo, hi]; into
 * ss/cnt when given) and, when nr is given, its NRMSE. */
static rf_status car_gap(const rf_carfric_model *fm, const rf_record *R, const est *E, double lo,
                         double hi, double *y, const double *band_lo, double *s, double *c,
                         gap_ss *ss, gap_cnt *cnt, double *nr)
{
    est es;
    rf_status st = rf_records_car_predict(&fm->m, fm->fx, fm->nfx, R, y);
    if (st != RF_OK) return st;
    if (R->x0) {
        decay_sums_y(R, y, band_lo, s, c, ss, cnt);
    } else {
        if ((st = estimate_of_y(R, y, E, lo, hi, &es)) == RF_OK)
            st = gap_bins(R, E, &es, band_lo, s, c, ss, cnt);
        est_free(&es);
        if (st != RF_OK) return st;
    }
    if (nr) nrmse_y(R, y, nr);
    return RF_OK;
}

/* Friction fitted jointly with the linear keys on the records of a half or
 * full car (carfric.h; a free decay's sliding part, a forced record whole)
 * and, when kept, the final model's gaps (against the estimates e and eh
 * over [lo, hi] for forced records), NRMSE and decay shapes from the rig
 * with it; the held-out gap of the fit records from the fold fits (each
 * record predicted by the model fitted without it). *val and *noise: the
 * final model's cross-validated loss and the noise's, in the same units as
 * up.loss_after then. */
static rf_status car_friction_after(const rf_model *m, const rf_record *rec, size_t nrec,
                                    const rf_record *holdout, const est *e, const est *eh,
                                    double lo, double hi, const double *band_lo,
                                    rf_records_diagnosis *out, double *val, double *noise)
{
    rf_carfric_result cf;
    rf_status st;
    double s1 = 0, c1 = 0, sq = 0, nq = 0, hs = 0, hc = 0;
    gap_ss *ss = calloc(1, sizeof *ss);
    gap_cnt *cnt = calloc(1, sizeof *cnt);
    size_t *kend = malloc(nrec * sizeof *kend), r, q, nmax = 0;
    double *y = NULL;
    memset(&cf, 0, sizeof cf);
    if (!ss || !cnt || !kend) { st = RF_ENOMEM; goto done; }
    for (r = 0; r < nrec; r++) kend[r] = rec[r].x0 ? slide_end(&rec[r]) : rec[r].ns;
    if ((st = rf_carfric_fit(m, rec, nrec, kend, &out->up, &cf)) != RF_OK || !cf.kept) goto done;
    out->ncorner = cf.final.nfx;
    memcpy(out->corner, cf.final.fx, sizeof out->corner);
    memcpy(out->corner_sigma, cf.sigma, sizeof out->corner_sigma);
    memcpy(out->corner_at_bound, cf.at_bound, sizeof out->corner_at_bound);
    out->corner_sides = cf.sides;
    out->up.loss_after = cf.loss_after;
    *val = cf.val_after;
    *noise = cf.noise_val;
    out->fitted = cf.final.m;
    for (r = 0; r <= nrec; r++) {
        const rf_record *R = r < nrec ? &rec[r] : holdout;
        if (R && R->nout * R->ns > nmax) nmax = R->nout * R->ns;
    }
    if (!(y = malloc((nmax ? nmax : 1) * sizeof *y))) { st = RF_ENOMEM; goto done; }
    for (r = 0; r <= nrec; r++) {
        const rf_record *R = r < nrec ? &rec[r] : holdout;
        double nr[RF_UPDATE_MAX_OUT] = {0}, hb = 0, hd = 0;
        size_t j;
        if (!R) continue;
        if (r < nrec && nrec > 1 &&
            (st = car_gap(&cf.fold[r], R, &e[r], lo, hi, y, band_lo, &hs, &hc, NULL, NULL,
                          NULL)) != RF_OK)
            goto done;
        if ((st = car_gap(&cf.final, R, r < nrec ? &e[r] : eh, lo, hi, y, band_lo,
                          r < nrec ? &s1 : &hb, r < nrec ? &c1 : &hd,
                            r < nrec ? ss : NULL, r < nrec ? cnt : NULL,
                            r < nrec ? nr : out->holdout_nrmse_after)) != RF_OK)
            goto done;
        if (r < nrec)
            for (j = 0; j < R->nout; j++) { sq += nr[j] * nr[j]; nq++; }
        else
            out->holdout_gap_after_db = rms_db(hb, hd);
        for (q = 0; q < out->ndecay; q++)
            if (out->decay[q].record == r)
                out->decay[q].after = rf_decay_shape_of(y + out->decay[q].column * R->ns, R->ns,
                                                        R->dt_s);
    }
    out->gap_after_db = rms_db(s1, c1);
    out->heldout_gap_after_db = nrec > 1 ? rms_db(hs, hc) : out->gap_after_db;
    out->nrmse_after = nq > 0 ? sqrt(sq / nq) : NAN;
    for (q = 0; q < out->ngaps; q++)
        out->gaps[q].after_db = rms_db((*ss)[out->gaps[q].output][out->gaps[q].pad][out->gaps[q].band],
                                       (double)(*cnt)[out->gaps[q].output][out->gaps[q].pad][out->gaps[q].band]);
done:
    rf_carfric_free(&cf);
    free(ss);
    free(cnt);
    free(kend);
    free(y);
    return st;
}

/* gap_sums of model (m, fx, gain). */
static rf_status gap_model(const rf_model *m, const rf_rig_effects *fx, double gain,
                           const rf_record *r, const est *e, const double *band_lo,
                           double lo, double hi, double *sum, double *count, gap_ss *ss,
                           gap_cnt *cnt)
{
    if (r->x0) return decay_sums(m, fx, gain, r, band_lo, sum, count, ss, cnt);
    if (has_effect(fx) || simulated(e))
        return gap_sums_sim(m, fx, gain, r, e, lo, hi, band_lo, sum, count, ss, cnt);
    return gap_sums(m, r, e, band_lo, sum, count, ss, cnt);
}

/* NRMSE per output of the final model on record r. */
static rf_status nrmse_final(const rf_model *m, const rf_rig_effects *fx, double gain,
                             const rf_record *r, double *nrmse)
{
    double *y;
    size_t j, k;
    rf_status st;
    if (!has_effect(fx)) return rf_update_nrmse(m, gain, r, nrmse);
    if (!(y = malloc(r->nout * r->ns * sizeof *y))) return RF_ENOMEM;
    if ((st = rf_nlrec_predict(m, fx, gain, r, 1, y)) == RF_OK)
        for (j = 0; j < r->nout; j++) {
            double e = 0, v = 0;
            for (k = 0; k < r->ns; k++) {
                double d = r->y[j][k] - y[j * r->ns + k];
                e += d * d;
                v += r->y[j][k] * r->y[j][k];
            }
            nrmse[j] = v > 0 ? sqrt(e / v) : NAN;
        }
    free(y);
    return st;
}

rf_status rf_records_final_predict(const rf_records_diagnosis *d, const rf_record *r, double *y)
{
    if (!d || !r || !y) return RF_EINVAL;
    if (d->ncorner) return rf_records_car_predict(&d->fitted, d->corner, d->ncorner, r, y);
    return predict(&d->fitted, &d->fx, d->up.gain, r, y);
}

const char *rf_rec_noise_name(rf_rec_noise how)
{
    static const char *const name[] = {"signal", "residual", "upper_bound", "noise_only",
                                       "not_estimated"};
    return (unsigned)how < sizeof name / sizeof *name ? name[how] : "?";
}

/* Pooled over the fit records, per column: the signal's and the residual's
 * third-difference noise variances, the signal's and the residual's
 * variances, and the loss share of the chosen estimate. */
typedef struct { double sig2, res2, var, rvar, ms, sh_sig, sh_res; } noise_sums;

static rf_status noise_add(const rf_records_diagnosis *d, const rf_record *r, noise_sums *ns)
{
    double *y = malloc((r->nout + 1) * r->ns * sizeof *y), *e;
    size_t j, k;
    rf_status st;
    if (!y) return RF_ENOMEM;
    e = y + r->nout * r->ns;
    if ((st = rf_records_final_predict(d, r, y)) == RF_OK)
        for (j = 0; j < r->nout; j++) {
            double s, q, ms = 0;
            for (k = 0; k < r->ns; k++) {
                e[k] = r->y[j][k] - y[j * r->ns + k];
                ms += r->y[j][k] * r->y[j][k];
            }
            ms /= (double)r->ns;
            s = rf_diag_noise_sigma(r->y[j], r->ns);
            q = rf_diag_noise_sigma(e, r->ns);
            ns[j].sig2 += s * s;
            ns[j].res2 += q * q;
            ns[j].var += power(r->y[j], r->ns);
            ns[j].rvar += power(e, r->ns);
            ns[j].sh_sig += ms > 0 ? s * s / ms : 0;   /* as update.h's noise loss */
            ns[j].sh_res += ms > 0 ? q * q / ms : 0;
        }
    free(y);
    return st;
}

/* The sensor noise of the fit records' columns (records.h: rf_rec_noise):
 * out->noise and noise_nrmse. */
static rf_status noise_estimate(const rf_record *rec, size_t nrec, rf_records_diagnosis *out)
{
    noise_sums ns[RF_UPDATE_MAX_OUT];
    double sum = 0;
    size_t r, j, counted = 0;
    rf_status st = RF_OK;
    memset(ns, 0, sizeof ns);
    for (r = 0; r < nrec && st == RF_OK; r++) st = noise_add(out, &rec[r], ns);
    if (st != RF_OK) return st;
    for (j = 0; j < rec[0].nout; j++) {
        const noise_sums *n = &ns[j];
        int res = n->res2 < RF_REC_NOISE_NYQUIST * RF_REC_NOISE_NYQUIST * n->sig2;
        double sh = res ? n->sh_res : n->sh_sig, n2 = res ? n->res2 : n->sig2;
        rf_rec_noise how = !(n2 > 0) ? RF_REC_NOISE_NONE
                         : n->var <= RF_REC_NOISE_ONLY * RF_REC_NOISE_ONLY * n2
                             ? RF_REC_NOISE_ONLY_NOISE
                         : !res ? RF_REC_NOISE_SIGNAL
                         : n->rvar <= RF_REC_NOISE_WHITE * RF_REC_NOISE_WHITE * n->res2
                             ? RF_REC_NOISE_RESIDUAL
                             : RF_REC_NOISE_UPPER;
        out->noise[j].how = how;
        out->noise[j].nrmse = sqrt(sh / (double)nrec);
        if (how != RF_REC_NOISE_ONLY_NOISE && how != RF_REC_NOISE_NONE) {
            sum += sh / (double)nrec;
            counted++;
        }
    }
    out->noise_nrmse = counted ? sqrt(sum / (double)counted) : NAN;
    return RF_OK;
}

/* Median condition of the two inputs over the records that have two. */
static double median_cond(const est *e, size_t n)
{
    double *v, med;
    size_t i, j, m = 0, tot = 0;
    for (i = 0; i < n; i++)
        if (e[i].road_only) tot += e[i].ncond;
        else if (!e[i].pads || e[i].ni == 2) tot += e[i].nbin[0];
    if (!tot || !(v = malloc(tot * sizeof *v))) return 1;
    for (i = 0; i < n; i++)
        if (e[i].road_only)
            for (j = 0; j < e[i].ncond; j++) v[m++] = e[i].cond[j];
        else
            for (j = 0; j < e[i].nbin[0]; j++)
                if (!e[i].pads || e[i].ni == 2) v[m++] = e[i].bin[0][j].cond;
    med = m ? median_of(v, m) : 1;
    free(v);
    return med;
}

static double rms_nrmse(const rf_model *m, const rf_rig_effects *fx, double gain,
                        const rf_record *rec, size_t nrec)
{
    double s = 0, nr[RF_UPDATE_MAX_OUT];
    size_t r, j, n = 0;
    for (r = 0; r < nrec; r++) {
        if (nrmse_final(m, fx, gain, &rec[r], nr) != RF_OK) return NAN;
        for (j = 0; j < rec[r].nout; j++) { s += nr[j] * nr[j]; n++; }
    }
    return n ? sqrt(s / (double)n) : NAN;
}

static void because(rf_records_diagnosis *out, const char *why)
{
    if (out->unsure) return;   /* the first reason is the one reported */
    out->unsure = 1;
    snprintf(out->why, sizeof out->why, "%s", why);
}

/* Progress stages of rf_records_diagnose, the last one the end. */
enum { REC_STAGES = 6 };

static void stage(const rf_records_options *opt, size_t done, const char *name)
{
    if (opt && opt->progress) opt->progress(opt->ctx, done, REC_STAGES, name);
}

rf_status rf_records_diagnose(const rf_model *m, const rf_record *rec, size_t nrec,
                              const rf_record *holdout, const rf_records_options *opt,
                              rf_records_diagnosis *out)
{
    rf_update_options uo = rf_update_options_default();
    rf_nlrec_options no;
    est *e = NULL, eh;
    double band_lo[RF_BAND_COUNT + 1], lo = INFINITY, hi = 0;
    double s0 = 0, c0 = 0, s1 = 0, c1 = 0, val, cval = 0, cnoise = 0;
    gap_ss *ss = NULL, *ss1 = NULL;
    gap_cnt *cnt = NULL, *cnt1 = NULL;
    size_t r, j, b, t, w, nw;
    const char *names[RF_UPDATE_MAX_PARAMS];
    size_t nnames = 0;
    rf_status st;
    rf_system sys;
    char why[256];
    if (!m || !rec || !nrec || !out) return RF_EINVAL;
    if (rf_system_assemble(m, &sys) != RF_OK) return RF_EINVAL;
    nw = sys.nw;
    memset(out, 0, sizeof *out);
    memset(&eh, 0, sizeof eh);
    if ((st = rf_diag_bands(m, &out->body_hz, &out->wheel_hop_hz, band_lo)) != RF_OK) return st;
    if (!(e = calloc(nrec, sizeof *e)) || !(ss = calloc(2, sizeof *ss)) ||
        !(cnt = calloc(2, sizeof *cnt))) {
        st = RF_ENOMEM;
        goto done;
    }
    ss1 = ss + 1;
    cnt1 = cnt + 1;
    for (r = 0; r < nrec + (holdout ? 1 : 0); r++) {
        const rf_record *R = r < nrec ? &rec[r] : holdout;
        est *E = r < nrec ? &e[r] : &eh;
        const double *u[2];
        double l, h;
        if (R->x0) continue;   /* a free decay: no input, no band */
        if (nw > 1) est_pads(R, nw, E);
        if (nw == 1 && !R->u[0]) { st = RF_EINVAL; goto done; }
        if ((st = rf_estimate_band(u, inputs(R, E, u), R->ns, R->dt_s, &l, &h)) != RF_OK)
            goto done;
        lo = fmin(lo, l);
        hi = fmax(hi, h);
    }
    out->band_lo_hz = hi > 0 ? lo : NAN;
    out->band_hi_hz = hi > 0 ? hi : NAN;
    for (r = 0; r < nrec; r++)
        if (!rec[r].x0 && (st = est_settle(&rec[r], lo, hi, &e[r])) != RF_OK) goto done;
    out->input_cond = rec[0].act || nw > 1 ? median_cond(e, nrec) : 1.0;
    out->pads_separated = nw == 2;
    for (r = 0; r < nrec; r++) out->road_only |= e[r].road_only;
    for (r = nrec; r-- > 0;)
        if (e[r].pads && e[r].ni == 1) {
            out->pads_separated = 0;
            out->ref_pad = e[r].pad[0];
        }

    /* the bare model: gap and where it lies */
    for (r = 0; r < nrec; r++)
        if ((st = gap_model(m, NULL, 1.0, &rec[r], &e[r], band_lo, lo, hi, &s0, &c0, ss, cnt)) !=
            RF_OK)
            goto done;
    out->gap_before_db = out->heldout_gap_before_db = rms_db(s0, c0);
    {
        double best = -1;
        for (j = 0; j < RF_UPDATE_MAX_OUT; j++)
            for (w = 0; w < RF_MAX_WHEEL; w++)
                for (b = 0; b < RF_BAND_COUNT; b++)
                    if ((*cnt)[j][w][b] >= 2 && (*ss)[j][w][b] > best) {
                        best = (*ss)[j][w][b];
                        out->gap_output = j;
                        out->gap_pad = w;
                        out->gap_band = (rf_band)b;
                    }
        out->gap_f_lo_hz = hi > 0 ? fmax(lo, band_lo[out->gap_band]) : band_lo[out->gap_band];
        out->gap_f_hi_hz = hi > 0 ? fmin(hi, band_lo[out->gap_band + 1]) : band_lo[out->gap_band + 1];
    }
    out->nrmse_before = rms_nrmse(m, NULL, 1.0, rec, nrec);

    /* model updating, a nonlinear effect on top (quarter cars), then the
     * gaps of the final model */
    out->fx = rf_rig_effects_none();
    uo.threads = no.threads = opt ? opt->threads : 0;
    stage(opt, 1, "model updating");
    if ((st = rf_update_fit(m, rec, nrec, &uo, &out->up, &out->fitted)) != RF_OK) goto done;
    if (m->kind == RF_QUARTER) {
        stage(opt, 2, "nonlinear effects");
        st = rf_nlrec_fit(m, &out->fitted, &out->up, rec, nrec, &no, &out->nl);
        if (st != RF_OK) goto done;
    }
    if (out->nl.neffect) {
        out->fitted = out->nl.fitted;
        out->fx = out->nl.fx;
    }
    for (r = 0; r < nrec; r++)
        if ((st = gap_model(&out->fitted, &out->fx, out->up.gain, &rec[r], &e[r], band_lo, lo,
                            hi, &s1, &c1, ss1, cnt1)) != RF_OK)
            goto done;
    out->gap_after_db = rms_db(s1, c1);
    for (j = 0; j < RF_UPDATE_MAX_OUT; j++)
        for (w = 0; w < RF_MAX_WHEEL; w++)
            for (b = 0; b < RF_BAND_COUNT; b++)
                if ((*cnt)[j][w][b] > 0) {
                    size_t g = out->ngaps++;
                    out->gaps[g].output = j;
                    out->gaps[g].pad = w;
                    out->gaps[g].band = (rf_band)b;
                    out->gaps[g].before_db = rms_db((*ss)[j][w][b], (double)(*cnt)[j][w][b]);
                    out->gaps[g].after_db = rms_db((*ss1)[j][w][b], (double)(*cnt1)[j][w][b]);
                }
    out->nrmse_after = rms_nrmse(&out->fitted, &out->fx, out->up.gain, rec, nrec);
    for (t = 0; t < out->up.nparam; t++)
        if (out->up.p[t].state == RF_UP_FOUND || out->up.p[t].state == RF_UP_AGREES ||
            out->up.p[t].state == RF_UP_AT_BOUND)
            names[nnames++] = out->up.p[t].name;
    stage(opt, 3, "cross-validation");
    if (nrec > 1 && out->nl.neffect) {   /* the fold fits of the effects */
        double sh = 0, ch = 0;
        const rf_nlrec_model *fm = out->nl.fold;
        for (r = 0; r < nrec && st == RF_OK; r++)
            st = gap_model(&fm[r].m, &fm[r].fx, fm[r].gain, &rec[r], &e[r], band_lo, lo, hi,
                           &sh, &ch, NULL, NULL);
        if (st != RF_OK) goto done;
        out->heldout_gap_after_db = rms_db(sh, ch);
    } else if (nrec > 1) {   /* each record predicted by the model fitted without it */
        rf_record *others = malloc((nrec - 1) * sizeof *others);
        double sh = 0, ch = 0;
        if (!others) { st = RF_ENOMEM; goto done; }
        for (r = 0; r < nrec && st == RF_OK; r++) {
            rf_model mr;
            double g;
            size_t q, n = 0;
            for (q = 0; q < nrec; q++)
                if (q != r) others[n++] = rec[q];
            if ((st = rf_update_refit(m, others, n, names, nnames, &mr, &g)) == RF_OK)
                st = gap_model(&mr, NULL, g, &rec[r], &e[r], band_lo, lo, hi, &sh, &ch, NULL,
                               NULL);
        }
        free(others);
        if (st != RF_OK) goto done;
        out->heldout_gap_after_db = rms_db(sh, ch);
    } else {
        out->heldout_gap_after_db = out->gap_after_db;
    }
    if (holdout) {
        double hb = 0, hc = 0, ha = 0, hd = 0;
        stage(opt, 4, "held-out record");
        out->has_holdout = 1;
        if (!holdout->x0 && (st = est_settle(holdout, lo, hi, &eh)) != RF_OK) goto done;
        if ((st = gap_model(m, NULL, 1.0, holdout, &eh, band_lo, lo, hi, &hb, &hc, NULL, NULL)) !=
                RF_OK ||
            (st = gap_model(&out->fitted, &out->fx, out->up.gain, holdout, &eh, band_lo, lo, hi,
                            &ha, &hd, NULL, NULL)) != RF_OK ||
            (st = rf_update_nrmse(m, 1.0, holdout, out->holdout_nrmse_before)) != RF_OK ||
            (st = nrmse_final(&out->fitted, &out->fx, out->up.gain, holdout,
                              out->holdout_nrmse_after)) != RF_OK)
            goto done;
        out->holdout_gap_before_db = rms_db(hb, hc);
        out->holdout_gap_after_db = rms_db(ha, hd);
    }

    /* free decays: their shapes, and friction's signature */
    stage(opt, 5, "decays and checks");
    for (r = 0; r < nrec + (holdout ? 1 : 0); r++) {
        const rf_record *R = r < nrec ? &rec[r] : holdout;
        size_t q0 = out->ndecay, q;
        if (!R->x0) continue;
        if ((st = decay_shapes(m, &out->fitted, &out->fx, out->up.gain, R, r, out)) != RF_OK)
            goto done;
        for (q = q0; r < nrec && q < out->ndecay; q++)   /* the body's heave */
            if (R->out[out->decay[q].column] == 0 && rf_decay_friction(&out->decay[q].meas))
                out->friction_signature = 1;
    }

    /* half and full cars: friction_susp through the four-poster rig with the
     * linear keys it needs, sought on friction's signature in a free decay or
     * while the linear fit leaves a gap in a forced record, kept when its
     * cross-validated loss beats the linear model's */
    if (m->kind != RF_QUARTER) {
        int forced = 0;
        for (r = 0; r < nrec; r++) forced |= rec[r].x0 == NULL;
        if ((out->friction_signature ||
             (forced && out->up.val_loss_after > RF_NLREC_SEEK * out->up.noise_loss)) &&
            (st = car_friction_after(m, rec, nrec, holdout, e, &eh, lo, hi, band_lo, out, &cval,
                                     &cnoise)) != RF_OK)
            goto done;
    }

    if ((st = noise_estimate(rec, nrec, out)) != RF_OK) goto done;

    /* honesty: what the data cannot decide */
    for (t = 0; t < out->up.nparam; t++)
        if (out->up.p[t].state == RF_UP_AT_BOUND) {
            snprintf(why, sizeof why, "%s ended at its search limit (%.6g, %g times the file "
                     "value): not a finding", out->up.p[t].name, out->up.p[t].value,
                     RF_UPDATE_RANGE);
            because(out, why);
        }
    for (b = 0; b < out->nl.neffect; b++)
        for (t = 0; t < rf_effect_nparams(out->nl.eff[b].effect); t++)
            if (out->nl.eff[b].at_bound[t]) {
                const rf_nlrec_effect *x = &out->nl.eff[b];
                snprintf(why, sizeof why, "%s: %s ended at its search limit (%.6g): not a "
                         "finding", rf_effect_name(x->effect),
                         rf_effect_param_name(x->effect, t), x->p[t]);
                because(out, why);
            }
    for (t = 0; t < out->ncorner; t++)
        if (out->corner_at_bound[t]) {
            snprintf(why, sizeof why, "friction_susp_%s ended at its search limit (%.6g N): not "
                     "a finding", sys.wheel[out->corner[t].wheel], out->corner[t].p[0]);
            because(out, why);
        }
    if (out->ncorner && m->kind == RF_FULL && !out->corner_sides) {
        snprintf(why, sizeof why, "friction_susp is fitted per axle, the same F left and right: "
                 "the decays do not roll, so the data cannot tell a corner from its mirror "
                 "(%s from %s)", sys.wheel[0], sys.wheel[1]);
        because(out, why);
    }
    if (out->friction_signature && !out->nl.neffect && !out->ncorner) {
        snprintf(why, sizeof why, "the decay shows friction's signature (a decrement that grows "
                 "as the amplitude falls, or the body stopping off its rest position) that %s",
                 m->kind == RF_QUARTER ? "no effect of the catalogue fitted through the rig "
                                         "explains"
                                       : "neither the linear model nor friction per axle on "
                                         "the four-poster rig explains");
        because(out, why);
    }
    if (!out->up.converged) because(out, "the fit did not converge");
    if (out->input_cond > RF_REC_COLLINEAR) {
        snprintf(why, sizeof why, "the road and actuator inputs are nearly collinear (condition "
                 "%.3g of their cross-spectral matrix): their paths cannot be told apart",
                 out->input_cond);
        because(out, why);
    }
    /* the final model's cross-validated loss: the effects' when any is kept */
    val = out->nl.neffect ? out->nl.val_after : out->ncorner ? cval : out->up.val_loss_after;
    if (nrec > 1 && val > DISAGREE * out->up.loss_after &&
        val > RF_REC_UNEXPLAINED * (out->ncorner ? cnoise : out->up.noise_loss)) {
        snprintf(why, sizeof why, "the records disagree: each is predicted %.3g times worse by "
                 "the model fitted to the others than the fit itself", val /
                 (out->up.loss_after > 0 ? out->up.loss_after : 1));
        because(out, why);
    }
    /* against the signals' own third differences (an upper bound where they
     * have content near Nyquist: doc/diagnose.md §9) */
    if (out->up.loss_after > RF_REC_UNEXPLAINED * out->up.noise_loss) {
        snprintf(why, sizeof why, "a gap remains that %s (NRMSE %.3g %%, sensor noise alone "
                 "%.3g %%): an unmodelled effect", out->nl.sought ?
                 "neither the model's linear parameters nor up to two effects of the catalogue "
                 "explain" :
                 "the model's linear parameters do not explain", 100 * out->nrmse_after,
                 100 * sqrt(out->up.noise_loss / (double)(rec[0].nout * nrec)));
        because(out, why);
    }
done:
    stage(opt, REC_STAGES, "");   /* the end, also of a failed run */
    rf_nlrec_free(&out->nl);
    for (r = 0; e && r < nrec; r++) est_free(&e[r]);
    free(e);
    free(ss);
    free(cnt);
    est_free(&eh);
    return st;
}

/* The fitted model's side of the table: the estimate from its outputs, a
 * half or full car with corner effects cfx[0..ncfx) through its rig. */
static rf_status fitted_estimate(const rf_model *fitted, const rf_rig_effects *fx, double gain,
                                 const rf_corner_effect *cfx, size_t ncfx, const rf_record *r,
                                 const est *e, double lo, double hi, est *es)
{
    double *y;
    rf_status st;
    if (!ncfx) return sim_estimate(fitted, fx, gain, r, e, lo, hi, es);
    est_like(e, es);
    if (!(y = malloc(r->nout * r->ns * sizeof *y))) return RF_ENOMEM;
    if ((st = rf_records_car_predict(fitted, cfx, ncfx, r, y)) == RF_OK)
        st = estimate_of_y(r, y, e, lo, hi, es);
    free(y);
    return st;
}

static rf_status table(const rf_model *bare, const rf_model *fitted, const rf_rig_effects *fx,
                       double gain, const rf_corner_effect *cfx, size_t ncfx, const rf_record *r,
                       rf_records_row **rows, size_t *n)
{
    est e, eb, es;
    double lo, hi;
    const double *u[2];
    rf_system sb, sf;
    rf_input ib, inf;
    rf_frf *wb = NULL, *wf = NULL;
    size_t j, k, i, ni, cap = 0;
    int sim;
    rf_status st;
    if (!bare || !fitted || !r || !rows || !n) return RF_EINVAL;
    *rows = NULL;
    *n = 0;
    memset(&e, 0, sizeof e);
    memset(&eb, 0, sizeof eb);
    memset(&es, 0, sizeof es);
    if (rf_system_assemble(bare, &sb) != RF_OK || rf_system_assemble(fitted, &sf) != RF_OK)
        return RF_EINVAL;
    if (sb.nw > 1) est_pads(r, sb.nw, &e);
    if ((st = rf_estimate_band(u, inputs(r, &e, u), r->ns, r->dt_s, &lo, &hi)) != RF_OK) return st;
    if ((st = est_settle(r, lo, hi, &e)) != RF_OK) goto done;
    sim = simulated(&e) || has_effect(fx) || ncfx;
    ni = e.pads ? e.ni : 1;
    if (sim) {
        if ((st = fitted_estimate(fitted, fx, gain, cfx, ncfx, r, &e, lo, hi, &es)) != RF_OK)
            goto done;
        if (simulated(&e) && (st = sim_estimate(bare, NULL, 1.0, r, &e, lo, hi, &eb)) != RF_OK)
            goto done;
    }
    if (!e.pads && (rf_system_input(&sb, "road", 0, &ib) != RF_OK ||
                    rf_system_input(&sf, "road", 0, &inf) != RF_OK)) {
        st = RF_EINVAL;
        goto done;
    }
    wb = rf_frf_alloc(&sb);
    wf = rf_frf_alloc(&sf);
    for (j = 0; j < r->nout; j++) cap += ni * e.nbin[j];
    *rows = malloc((cap ? cap : 1) * sizeof **rows);
    if (!wb || !wf || !*rows) { st = RF_ENOMEM; goto done; }
    for (j = 0; j < r->nout; j++) {
        rf_output ob, of;
        rf_system_output(&sb, r->out[j], &ob);
        rf_system_output(&sf, r->out[j], &of);
        for (i = 0; i < ni; i++)
            for (k = 0; k < e.nbin[j]; k++) {
                const rf_est_bin *b = &e.bin[j][k];
                rf_records_row *q = &(*rows)[(*n)++];
                q->f_hz = b->f_hz;
                q->output = j;
                q->pad = e.pads ? e.pad[i] : 0;
                q->meas = b->h[i];
                q->coherence = b->coherence;
                q->rel_err = b->rel_err[i];
                if (simulated(&e) && k < eb.nbin[j]) q->bare = eb.bin[j][k].h[i];
                else if (simulated(&e)) q->bare = NAN;
                else rf_frf_eval(wb, &ib, &ob, 1, b->f_hz, &q->bare);
                if (sim && k < es.nbin[j]) q->fitted = es.bin[j][k].h[i];
                else if (sim) q->fitted = NAN;
                else rf_frf_eval(wf, &inf, &of, 1, b->f_hz, &q->fitted);
            }
    }
done:
    rf_frf_free(wb);
    rf_frf_free(wf);
    est_free(&e);
    est_free(&eb);
    est_free(&es);
    if (st != RF_OK) { free(*rows); *rows = NULL; *n = 0; }
    return st;
}

rf_status rf_records_table(const rf_model *bare, const rf_model *fitted,
                           const rf_rig_effects *fx, double gain, const rf_record *r,
                           rf_records_row **rows, size_t *n)
{
    return table(bare, fitted, fx, gain, NULL, 0, r, rows, n);
}

rf_status rf_records_table_car(const rf_model *bare, const rf_model *fitted,
                               const rf_corner_effect *fx, size_t nfx, const rf_record *r,
                               rf_records_row **rows, size_t *n)
{
    if (nfx && !fx) return RF_EINVAL;
    return table(bare, fitted, NULL, 1.0, fx, nfx, r, rows, n);
}

/* The half-cycles of signal y into entry e (0 measured, 1 bare, 2 fitted)
 * of the rows row[0 .. cap), extending *len (rows beyond its half-cycles keep
 * NAN); none when its first extreme is below hide (a model's decay that
 * the measurement's noise would hide). */
static void decay_column(const double *y, size_t ns, double dt_s, double hide, size_t e,
                         rf_records_decay_row *row, size_t cap, size_t *len)
{
    half_cycle *hc;
    double rest;
    size_t n = half_cycles(y, ns, &rest, &hc), i;
    if (n > cap) n = cap;
    if (n && hc[0].amp < hide) n = 0;
    for (i = 0; i < n; i++) {
        row[i].amp[e] = hc[i].amp;
        if (i + 2 < n) row[i].decrement[e] = log(hc[i].amp / hc[i + 2].amp);
        if (e == 0) row[i].t_s = (double)hc[i].kpk * dt_s;
    }
    if (n > *len) *len = n;
    free(hc);
}

rf_status rf_records_decay_table(const rf_model *bare, const rf_records_diagnosis *d,
                                 const rf_record *r, rf_records_decay_row **rows, size_t *n)
{
    double *y;
    size_t j, i, cap, e;
    rf_status st;
    if (!bare || !d || !r || !rows || !n || !r->x0 || r->ns < 4) return RF_EINVAL;
    *rows = NULL;
    *n = 0;
    cap = r->ns / 2;   /* at most one half-cycle per two samples */
    y = malloc(2 * r->nout * r->ns * sizeof *y);
    *rows = malloc(r->nout * cap * sizeof **rows);
    if (!y || !*rows) { st = RF_ENOMEM; goto done; }
    if ((st = predict(bare, NULL, 1.0, r, y)) != RF_OK ||
        (st = rf_records_final_predict(d, r, y + r->nout * r->ns)) != RF_OK)
        goto done;
    for (j = 0; j < r->nout; j++) {
        rf_records_decay_row *row = *rows + *n;
        double hide = RF_REC_DECAY_SNR * rf_diag_noise_sigma(r->y[j], r->ns);
        size_t len = 0;
        for (i = 0; i < cap; i++) {
            row[i].output = j;
            row[i].half = i;
            row[i].t_s = NAN;
            for (e = 0; e < 3; e++) row[i].amp[e] = row[i].decrement[e] = NAN;
        }
        decay_column(r->y[j], r->ns, r->dt_s, 0, 0, row, cap, &len);
        for (e = 1; e < 3; e++)
            decay_column(y + ((e - 1) * r->nout + j) * r->ns, r->ns, r->dt_s, hide, e, row,
                         cap, &len);
        *n += len;
    }
done:
    free(y);
    if (st != RF_OK) { free(*rows); *rows = NULL; *n = 0; }
    return st;
}

rf_status rf_records_release_state(const rf_model *m, const rf_record *r, double *x0,
                                   size_t *missing)
{
    rf_system s;
    size_t i, j, k, n;
    if (!m || !r || !x0 || !(r->dt_s > 0) || r->ns < 8 || rf_system_assemble(m, &s) != RF_OK)
        return RF_EINVAL;
    n = (size_t)ceil(RF_REC_RELEASE_S / r->dt_s);
    if (n < 4) n = 4;
    if (n > r->ns / 4) n = r->ns / 4;
    for (i = 0; i < s.n; i++) {
        double s0 = 0, s2 = 0, s4 = 0, y0 = 0, y2 = 0, det;
        for (j = 0; j < r->nout && r->out[j] != i; j++) {}
        if (j == r->nout) {
            if (missing) *missing = i;
            return RF_EINVAL;
        }
        for (k = 0; k < n; k++) {   /* y = x0 + c·t², least squares */
            double t2 = (double)k * r->dt_s * (double)k * r->dt_s;
            s0 += 1; s2 += t2; s4 += t2 * t2;
            y0 += r->y[j][k]; y2 += r->y[j][k] * t2;
        }
        det = s0 * s4 - s2 * s2;
        x0[i] = det > 0 ? (y0 * s4 - y2 * s2) / det : r->y[j][0];
        /* a DOF the release did not move (noise only): at rest, not driven by noise */
        if (fabs(x0[i]) < RF_REC_DECAY_SNR * rf_diag_noise_sigma(r->y[j], r->ns) / sqrt((double)n))
            x0[i] = 0;
    }
    return RF_OK;
}
