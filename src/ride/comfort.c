/* ridefrf — ride comfort on sine and ISO 8608 roads (include/ridefrf/comfort.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/comfort.h"
#include "ridefrf/frf.h"
#include "ridefrf/modal.h"
#include "ridefrf/spectrum.h"
#include "ridefrf/weighting.h"

/* Modes whose fn lies within this factor of the integration range can put a
 * resonance peak (or its skirt) inside it, so they steer the grid. */
#define RF_COMFORT_MODE_MARGIN 2.0

/* An extended integral this small against the CG acceleration's (per m² of
 * lever arm for rad/s²: RMS below 1e-10 of the CG's) is rounding noise of
 * an exact zero, e.g. roll of a symmetric car on identical tracks: it does
 * not steer the grid and is reported as 0. */
#define RF_COMFORT_NEGLIGIBLE 1e-20

/* Two tracks: an output whose RMS² is below this fraction of sc, the RMS²
 * its terms would have without the cancellation between the tracks
 * (∫ |H_l|² G_ll + |H_r|² G_rr), is converged to RF_COMFORT_REL_TOL of
 * that floor, not of itself: heave of a nearly symmetric car on opposite
 * tracks is the difference of two FRFs equal to ~1e-10, which no grid
 * resolves to 1e-4 relative, and is negligible (RMS below 1e-4 of the
 * tracks' own). One road (sc = RMS²): no effect. */
#define RF_COMFORT_TRACK_FLOOR 1e-8

/* The outputs a workspace may evaluate. The first four are always there
 * and are the compact indices 0..3 (the basic keys, doc/interface.md §7). */
enum {
    OUT_ACC, OUT_TRAVEL, OUT_TIRE, OUT_WHEEL_ACC,
    OUT_PITCH, OUT_ROLL, OUT_POINT, OUT_SEAT, OUT_SEAT_TRAVEL, OUT_COUNT
};
/* Integrals: INT_LEGACY first ones steer the grid (the basic keys), then the rest. */
enum {
    INT_ACC, INT_TRAVEL, INT_TIRE, INT_WHEEL_ACC, INT_WK, INT_LEGACY,
    INT_PITCH = INT_LEGACY, INT_PITCH_WE, INT_ROLL, INT_ROLL_WE, INT_POINT, INT_POINT_WK,
    INT_SEAT, INT_SEAT_WK, INT_SEAT_TRAVEL, INT_COUNT
};
/* Each integral: its output and weighting (-1: none). */
static const struct { int out, weight; } int_def[INT_COUNT] = {
    [INT_ACC] = {OUT_ACC, -1},           [INT_TRAVEL] = {OUT_TRAVEL, -1},
    [INT_TIRE] = {OUT_TIRE, -1},         [INT_WHEEL_ACC] = {OUT_WHEEL_ACC, -1},
    [INT_WK] = {OUT_ACC, RF_WEIGHT_WK},  [INT_PITCH] = {OUT_PITCH, -1},
    [INT_PITCH_WE] = {OUT_PITCH, RF_WEIGHT_WE}, [INT_ROLL] = {OUT_ROLL, -1},
    [INT_ROLL_WE] = {OUT_ROLL, RF_WEIGHT_WE},   [INT_POINT] = {OUT_POINT, -1},
    [INT_POINT_WK] = {OUT_POINT, RF_WEIGHT_WK}, [INT_SEAT] = {OUT_SEAT, -1},
    [INT_SEAT_WK] = {OUT_SEAT, RF_WEIGHT_WK},   [INT_SEAT_TRAVEL] = {OUT_SEAT_TRAVEL, -1},
};

struct rf_comfort {
    rf_system s;
    rf_frf *frf;
    rf_comfort_options opt;
    rf_output outs[OUT_COUNT];   /* the present outputs, compact */
    int idx[OUT_COUNT];          /* output -> compact index, -1 if absent */
    size_t nout;
    double h_modes;   /* largest ln-f step the modes allow; INFINITY if none, 0 if undamped */
};

/* The road's spectra at one frequency: one input (g) or two tracks. */
typedef struct {
    int two;                     /* two track inputs, spectral matrix */
    const rf_road *road;
    double speed;
    double coh_amp;              /* √C for ISO or one-track profile roads */
    int mean_tracks;             /* quarter/half on a two-track profile */
    rf_input in[2];              /* one: in[0] = road; two: left, right */
} psd_ctx;

void rf_comfort_options_init(rf_comfort_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->track_coherence = 1.0;
}

rf_comfort_band rf_comfort_band_of(double acc_g)
{
    if (isnan(acc_g)) return RF_COMFORT_BAND_UNDEFINED;
    if (acc_g < RF_COMFORT_BAND_MEDIUM_G) return RF_COMFORT_SMOOTH;
    if (acc_g <= RF_COMFORT_BAND_ROUGH_G) return RF_COMFORT_MEDIUM;
    return RF_COMFORT_ROUGH;
}

const char *rf_comfort_band_name(rf_comfort_band b)
{
    switch (b) {
    case RF_COMFORT_SMOOTH: return "smooth";
    case RF_COMFORT_MEDIUM: return "medium";
    case RF_COMFORT_ROUGH: return "rough";
    case RF_COMFORT_BAND_UNDEFINED: return "undefined";
    }
    return "?";
}

rf_comfort_reaction rf_comfort_reaction_of(double awk_mps2)
{
    static const double upper[] = {RF_COMFORT_ISO_LITTLE, RF_COMFORT_ISO_FAIRLY,
                                   RF_COMFORT_ISO_UNCOMF, RF_COMFORT_ISO_VERY,
                                   RF_COMFORT_ISO_EXTREMELY};
    int i;
    if (isnan(awk_mps2)) return RF_COMFORT_REACTION_UNDEFINED;
    for (i = 0; i < (int)(sizeof upper / sizeof upper[0]); i++)
        if (awk_mps2 < upper[i]) return (rf_comfort_reaction)i;
    return RF_COMFORT_EXTREMELY_UNCOMFORTABLE;
}

const char *rf_comfort_reaction_name(rf_comfort_reaction r)
{
    switch (r) {
    case RF_COMFORT_NOT_UNCOMFORTABLE: return "not uncomfortable";
    case RF_COMFORT_A_LITTLE_UNCOMFORTABLE: return "a little uncomfortable";
    case RF_COMFORT_FAIRLY_UNCOMFORTABLE: return "fairly uncomfortable";
    case RF_COMFORT_UNCOMFORTABLE: return "uncomfortable";
    case RF_COMFORT_VERY_UNCOMFORTABLE: return "very uncomfortable";
    case RF_COMFORT_EXTREMELY_UNCOMFORTABLE: return "extremely uncomfortable";
    case RF_COMFORT_REACTION_UNDEFINED: return "undefined";
    }
    return "?";
}

rf_comfort *rf_comfort_alloc(const rf_system *s)
{
    return rf_comfort_alloc_opts(s, NULL);
}

rf_comfort *rf_comfort_alloc_opts(const rf_system *s, const rf_comfort_options *o)
{
    rf_comfort *w;
    rf_comfort_options dflt;
    rf_mode modes[RF_MAX_MODE];
    size_t nm = 0, i, nb;
    int k;
    if (!s || s->n == 0 || s->n > RF_MAX_DOF || s->nw == 0 || s->nw > RF_MAX_WHEEL ||
        s->nw >= s->n)
        return NULL;
    if (!o) {
        rf_comfort_options_init(&dflt);
        o = &dflt;
    }
    if (!(o->track_coherence >= 0 && o->track_coherence <= 1) ||
        (s->nw < 4 && o->track_coherence != 1))
        return NULL;
    nb = rf_system_body_dofs(s);
    if (o->at && (nb < 2 || !isfinite(o->at_x_m) || !isfinite(o->at_y_m) ||
                  (nb == 2 && o->at_y_m != 0)))
        return NULL;
    w = calloc(1, sizeof *w);
    if (!w) return NULL;
    w->s = *s;
    w->opt = *o;
    w->frf = rf_frf_alloc(s);
    if (!w->frf) {
        free(w);
        return NULL;
    }
    /* doc/interface.md §3 order: DOFs, DOF accelerations, travels, tire forces;
     * DOF 0 is the body bounce, DOF nb the first corner's wheel */
    for (k = 0; k < OUT_COUNT; k++) w->idx[k] = -1;
    if (rf_system_output(s, s->n, &w->outs[OUT_ACC]) != RF_OK ||
        rf_system_output(s, s->n + nb, &w->outs[OUT_WHEEL_ACC]) != RF_OK ||
        rf_system_output(s, 2 * s->n, &w->outs[OUT_TRAVEL]) != RF_OK ||
        rf_system_output(s, 2 * s->n + s->nw, &w->outs[OUT_TIRE]) != RF_OK) {
        rf_comfort_free(w);
        return NULL;
    }
    for (k = 0; k <= OUT_WHEEL_ACC; k++) w->idx[k] = k;
    w->nout = OUT_WHEEL_ACC + 1;
    if (nb >= 2 && rf_system_output(s, s->n + 1, &w->outs[w->nout]) == RF_OK)
        w->idx[OUT_PITCH] = (int)w->nout++;
    if (nb >= 3 && rf_system_output(s, s->n + 2, &w->outs[w->nout]) == RF_OK)
        w->idx[OUT_ROLL] = (int)w->nout++;
    if (o->at && rf_system_point_output(s, o->at_x_m, o->at_y_m, 2, &w->outs[w->nout]) == RF_OK)
        w->idx[OUT_POINT] = (int)w->nout++;
    if (s->nseat) {
        if (rf_system_output(s, 2 * s->n - 1, &w->outs[w->nout]) == RF_OK)   /* seat_acc */
            w->idx[OUT_SEAT] = (int)w->nout++;
        if (rf_system_output(s, 2 * s->n + 2 * s->nw, &w->outs[w->nout]) == RF_OK)
            w->idx[OUT_SEAT_TRAVEL] = (int)w->nout++;
    }
    w->h_modes = INFINITY;
    if (rf_modal_analyze(s, 0, modes, &nm) == RF_OK) {
        for (i = 0; i < nm; i++) {
            const rf_mode *md = &modes[i];
            double h;
            if (!(md->fd_hz > 0) || !(md->zeta < 1)) continue;   /* real pole: broad */
            if (md->fn_hz < RF_COMFORT_F_LO_HZ / RF_COMFORT_MODE_MARGIN ||
                md->fn_hz > RF_COMFORT_F_HI_HZ * RF_COMFORT_MODE_MARGIN)
                continue;
            h = md->zeta > 0 ? 2.0 * md->zeta / RF_COMFORT_PTS_PER_PEAK : 0.0;
            if (h < w->h_modes) w->h_modes = h;
        }
    }
    /* if the modal analysis fails, the n-versus-n/2 check alone steers the grid */
    return w;
}

void rf_comfort_free(rf_comfort *w)
{
    if (!w) return;
    rf_frf_free(w->frf);
    free(w);
}

static rf_status worse(rf_status a, rf_status b)
{
    if (a == RF_ESINGULAR || b == RF_ESINGULAR) return RF_ESINGULAR;
    if (a == RF_EILLCOND || b == RF_EILLCOND) return RF_EILLCOND;
    return a != RF_OK ? a : b;
}

static int int_present(const rf_comfort *w, int k)
{
    return w->idx[int_def[k].out] >= 0;
}

/* Temporal one-sided PSDs at f (m²/Hz): ISO 8608 or the profile's. */
static void road_psd(const psd_ctx *c, double f, double *gll, double *grr, double complex *glr)
{
    const rf_road *r = c->road;
    if (r->kind == RF_ROAD_ISO8608) {
        double g = rf_road_iso8608_psd_hz(r->iso_class, c->speed, f);
        *gll = *grr = g;
        *glr = c->coh_amp * g;
        return;
    }
    rf_spectrum_eval(r->spectrum, f / c->speed, gll, grr, glr);
    *gll /= c->speed;
    *grr /= c->speed;
    *glr /= c->speed;
    if (rf_spectrum_tracks(r->spectrum) == 1) *glr = c->coh_amp * *gll;
}

/* |H|²·G·f for every present output at f (the ln f integrand), into g. */
static rf_status spectra_at(rf_comfort *w, const psd_ctx *c, double f, double *g, double *gs)
{
    double complex hv[2][OUT_COUNT];
    rf_status st;
    size_t k;
    if (!c->two) {
        double gd;
        if (c->road->kind == RF_ROAD_ISO8608) {
            gd = rf_road_iso8608_psd_hz(c->road->iso_class, c->speed, f) * f;
        } else {
            double gll, grr;
            double complex glr;
            road_psd(c, f, &gll, &grr, &glr);
            gd = (c->mean_tracks ? 0.25 * (gll + grr + 2.0 * creal(glr)) : gll) * f;
        }
        st = rf_frf_eval(w->frf, &c->in[0], w->outs, w->nout, f, hv[0]);
        for (k = 0; k < w->nout; k++) {
            double a = cabs(hv[0][k]);
            g[k] = gs[k] = a * a * gd;
        }
        return st;
    }
    {
        double gll, grr;
        double complex glr;
        road_psd(c, f, &gll, &grr, &glr);
        st = rf_frf_eval(w->frf, &c->in[0], w->outs, w->nout, f, hv[0]);
        st = worse(st, rf_frf_eval(w->frf, &c->in[1], w->outs, w->nout, f, hv[1]));
        /* G = L Lᴴ (Cholesky, L lower): |H_l L11 + H_r L21|² + |H_r L22|², never
         * negative; gs = |H_l|² G_ll + |H_r|² G_rr is the size of the terms
         * before the tracks' cancellation (the rounding floor) */
        double l11 = sqrt(gll > 0 ? gll : 0), l22sq;
        double complex l21 = l11 > 0 ? conj(glr) / l11 : 0;
        l22sq = grr - creal(l21 * conj(l21));
        if (!(l22sq > 0)) l22sq = 0;
        for (k = 0; k < w->nout; k++) {
            double complex hl = hv[0][k], hr = hv[1][k], a = hl * l11 + hr * l21;
            double al = cabs(hl), ar = cabs(hr), b = cabs(a);
            g[k] = (b * b + ar * ar * l22sq) * f;
            gs[k] = (al * al * gll + ar * ar * grr) * f;
        }
    }
    return st;
}

/* Simpson on n intervals of u = ln f over [f_lo, f_hi] (s[]) and on the
 * n/2 even points of the same pass (s2[]), of |H_k|²·Gd(f)·f (weighted
 * where the integral says) for each present integral k. */
static rf_status integrate(rf_comfort *w, const psd_ctx *c, double f_lo, double f_hi,
                           size_t n, double *s, double *s2, double *sc)
{
    const double u0 = log(f_lo), u1 = log(f_hi);
    const double h = (u1 - u0) / (double)n;
    rf_status st = RF_OK;
    size_t i;
    int k;
    for (k = 0; k < INT_COUNT; k++) s[k] = s2[k] = sc[k] = 0;
    for (i = 0; i <= n; i++) {
        /* both ends exact; interior points geometric */
        double f = i == 0 ? f_lo : i == n ? f_hi : exp(u0 + h * (double)i);
        double go[OUT_COUNT], gso[OUT_COUNT], g[INT_COUNT], gsc[INT_COUNT];
        double wt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0), wt2 = 0;
        if (i % 2 == 0) {
            size_t j = i / 2;
            wt2 = (j == 0 || j == n / 2) ? 1.0 : (j % 2 ? 4.0 : 2.0);
        }
        st = worse(st, spectra_at(w, c, f, go, gso));
        for (k = 0; k < INT_COUNT; k++) {
            int o = w->idx[int_def[k].out];
            if (o < 0) { g[k] = gsc[k] = 0; continue; }
            g[k] = go[o];
            gsc[k] = gso[o];
            if (int_def[k].weight >= 0) {
                double wg = rf_weighting_gain((rf_weight)int_def[k].weight, f);
                g[k] = wg * wg * g[k];
                gsc[k] = wg * wg * gsc[k];
            }
        }
        for (k = 0; k < INT_COUNT; k++) {
            s[k] += wt * g[k];
            s2[k] += wt2 * g[k];
            sc[k] += wt * gsc[k];
        }
    }
    for (k = 0; k < INT_COUNT; k++) {
        s[k] *= h / 3.0;
        s2[k] *= 2.0 * h / 3.0;
        sc[k] *= h / 3.0;
    }
    return st;
}


/* Largest relative difference between the n and n/2 estimates of the
 * integrals k0 .. k1-1. */
static double rel_change(const double *s, const double *s2, const double *sc, int k0, int k1)
{
    double worst = 0;
    int k;
    for (k = k0; k < k1; k++) {
        double d;
        if (s[k] == 0 && s2[k] == 0) continue;
        if (fabs(s[k]) <= RF_COMFORT_NEGLIGIBLE * sc[k]) continue;   /* cancelled tracks */
        if (k >= INT_LEGACY && fabs(s[k]) <= RF_COMFORT_NEGLIGIBLE * s[INT_ACC]) continue;
        d = fabs(s[k] - s2[k]) / fmax(fabs(s[k]), RF_COMFORT_TRACK_FLOOR * sc[k]);
        if (isnan(d)) return d;
        if (d > worst) worst = d;
    }
    return worst;
}

/* Smallest power of two >= RF_COMFORT_N_MIN with step <= h_max; 0 if more
 * than RF_COMFORT_N_MAX would be needed. */
static size_t intervals_for(double h_max, double f_lo, double f_hi)
{
    double span = log(f_hi / f_lo);
    size_t n = RF_COMFORT_N_MIN;
    if (isinf(h_max)) return n;
    if (!(h_max > 0) || span / h_max > (double)RF_COMFORT_N_MAX) return 0;
    while ((double)n * h_max < span) n *= 2;
    return n;
}

static void finish(const rf_comfort *w, rf_comfort_result *res)
{
    res->rms_acc_g = res->rms_acc / RF_G;
    res->band = rf_comfort_band_of(res->rms_acc_g);
    res->iso2631 = rf_comfort_reaction_of(res->rms_acc_wk);
    res->static_load_n = w->s.static_load[0];
    res->rms_tire_force_ratio = res->rms_tire_force / res->static_load_n;
    memcpy(res->acc_output, w->outs[OUT_ACC].name, RF_NAME_MAX);
    memcpy(res->travel_output, w->outs[OUT_TRAVEL].name, RF_NAME_MAX);
    memcpy(res->tire_output, w->outs[OUT_TIRE].name, RF_NAME_MAX);
    memcpy(res->wheel_acc_output, w->outs[OUT_WHEEL_ACC].name, RF_NAME_MAX);
    res->has_point = w->idx[OUT_POINT] >= 0;
    res->has_seat = w->idx[OUT_SEAT] >= 0;
    res->has_rotation = w->idx[OUT_PITCH] >= 0;
    res->point_iso2631 = res->has_point ? rf_comfort_reaction_of(res->point_rms_acc_wk)
                                        : RF_COMFORT_REACTION_UNDEFINED;
    res->seat_iso2631 = res->has_seat ? rf_comfort_reaction_of(res->seat_rms_acc_wk)
                                      : RF_COMFORT_REACTION_UNDEFINED;
    {
        double a = res->has_seat ? res->seat_rms_acc_wk
                 : res->has_point ? res->point_rms_acc_wk : res->rms_acc_wk;
        double p = RF_COMFORT_K_PITCH * res->rms_pitch_acc_we;
        double r = RF_COMFORT_K_ROLL * res->rms_roll_acc_we;
        res->vtv = sqrt(a * a + p * p + r * r);
    }
}

/* The RMS values of the extended keys from the integrals (or, for a sine
 * road, from per-integral squared amplitudes). */
static void extended(const rf_comfort *w, const double *s_in, rf_comfort_result *out)
{
    double s[INT_COUNT];
    int k;
    for (k = 0; k < INT_COUNT; k++)   /* rounding noise of an exact zero is 0 */
        s[k] = k >= INT_LEGACY && fabs(s_in[k]) <= RF_COMFORT_NEGLIGIBLE * s_in[INT_ACC]
                   ? 0.0 : s_in[k];
    out->rms_pitch_acc = sqrt(s[INT_PITCH]);
    out->rms_pitch_acc_we = sqrt(s[INT_PITCH_WE]);
    out->rms_roll_acc = sqrt(s[INT_ROLL]);
    out->rms_roll_acc_we = sqrt(s[INT_ROLL_WE]);
    out->point_rms_acc = sqrt(s[INT_POINT]);
    out->point_rms_acc_wk = sqrt(s[INT_POINT_WK]);
    out->seat_rms_acc = sqrt(s[INT_SEAT]);
    out->seat_rms_acc_wk = sqrt(s[INT_SEAT_WK]);
    out->seat_rms_travel = sqrt(s[INT_SEAT_TRAVEL]);
    (void)w;
}

/* The road's spectra at speed_mps (*c) and, for random roads, the band
 * integrated (0.5-80 Hz cut to a profile's band times V). RF_EINVAL for
 * what rf_comfort_eval refuses (but n_intervals). */
static rf_status prepare(rf_comfort *w, const rf_road *r, double speed_mps, psd_ctx *c,
                         double *f_lo, double *f_hi)
{
    int full = w->s.nw == 4;

    if (!isfinite(speed_mps) || !(speed_mps > 0)) return RF_EINVAL;
    memset(c, 0, sizeof *c);
    c->road = r;
    c->speed = speed_mps;
    c->coh_amp = sqrt(w->opt.track_coherence);
    *f_lo = RF_COMFORT_F_LO_HZ;
    *f_hi = RF_COMFORT_F_HI_HZ;
    if (r->kind == RF_ROAD_SINE) {
        if (!isfinite(r->amp_m) || !(r->amp_m > 0) || !isfinite(r->wavelength_m) ||
            !(r->wavelength_m > 0))
            return RF_EINVAL;
    } else if (r->kind == RF_ROAD_ISO8608) {
        if (r->iso_class < 0 || r->iso_class > RF_ROAD_ISO8608_NCLASS) return RF_EINVAL;
        c->two = full && w->opt.track_coherence != 1;
    } else if (r->kind == RF_ROAD_PROFILE) {
        double n_lo, n_hi;
        size_t ntr = rf_spectrum_tracks(r->spectrum);
        if (!r->spectrum || ntr == 0) return RF_EINVAL;
        if (ntr == 2 && w->opt.track_coherence != 1) return RF_EINVAL;
        rf_spectrum_band(r->spectrum, &n_lo, &n_hi);
        if (n_lo * speed_mps > *f_lo) *f_lo = n_lo * speed_mps;
        if (n_hi * speed_mps < *f_hi) *f_hi = n_hi * speed_mps;
        if (!(*f_lo < *f_hi)) return RF_EINVAL;
        c->two = full && (ntr == 2 || w->opt.track_coherence != 1);
        c->mean_tracks = !full && ntr == 2;
    } else {
        return RF_EINVAL;
    }
    if (rf_system_input(&w->s, "road", speed_mps, &c->in[0]) != RF_OK) return RF_EINVAL;
    if (c->two) {   /* left track: fl, rl; right track: fr, rr */
        size_t q;
        c->in[1] = c->in[0];
        for (q = 0; q < w->s.nw; q++) {
            if (w->s.wheel_y[q] > 0) c->in[1].active[q] = 0;
            else c->in[0].active[q] = 0;
        }
    }
    return RF_OK;
}

rf_status rf_comfort_psd_at(rf_comfort *w, const rf_road *r, double speed_mps, double f_hz,
                            rf_comfort_psd *p)
{
    double g[OUT_COUNT], gs[OUT_COUNT], f_lo, f_hi, gll, grr;
    double complex glr;
    psd_ctx c;
    rf_status st;
    size_t i;

    if (!w || !r || !p || r->kind == RF_ROAD_SINE) return RF_EINVAL;
    if ((st = prepare(w, r, speed_mps, &c, &f_lo, &f_hi)) != RF_OK) return st;
    if (!(f_hz >= f_lo && f_hz <= f_hi)) return RF_EINVAL;
    st = spectra_at(w, &c, f_hz, g, gs);
    memset(p, 0, sizeof *p);
    {
        const struct { int k; double *dst; } map[] = {
            {INT_ACC, &p->acc}, {INT_WK, &p->acc_wk}, {INT_TRAVEL, &p->travel},
            {INT_TIRE, &p->tire_force}, {INT_WHEEL_ACC, &p->wheel_acc},
            {INT_PITCH_WE, &p->pitch_acc_we}, {INT_ROLL_WE, &p->roll_acc_we},
            {INT_POINT, &p->point_acc}, {INT_POINT_WK, &p->point_acc_wk},
            {INT_SEAT, &p->seat_acc}, {INT_SEAT_WK, &p->seat_acc_wk},
        };
        for (i = 0; i < sizeof map / sizeof map[0]; i++) {
            int o = w->idx[int_def[map[i].k].out];
            double v;
            if (o < 0) continue;
            /* tracks that cancel exactly: rounding noise is 0 */
            v = c.two && fabs(g[o]) <= RF_COMFORT_NEGLIGIBLE * gs[o] ? 0.0 : g[o] / f_hz;
            if (int_def[map[i].k].weight >= 0) {
                double wg = rf_weighting_gain((rf_weight)int_def[map[i].k].weight, f_hz);
                v *= wg * wg;
            }
            *map[i].dst = v;
        }
    }
    road_psd(&c, f_hz, &gll, &grr, &glr);
    p->road = c.mean_tracks ? 0.25 * (gll + grr + 2.0 * creal(glr)) : gll;
    return st;
}

rf_status rf_comfort_eval(rf_comfort *w, const rf_road *r, double speed_mps,
                          size_t n_intervals, rf_comfort_result *res)
{
    rf_comfort_result out;
    rf_status st;
    psd_ctx c;
    double f_lo, f_hi;

    if (!w || !r || !res) return RF_EINVAL;
    if (r->kind != RF_ROAD_SINE && n_intervals != 0 &&
        (n_intervals % 4 != 0 || n_intervals > RF_COMFORT_N_MAX))
        return RF_EINVAL;
    if ((st = prepare(w, r, speed_mps, &c, &f_lo, &f_hi)) != RF_OK) return st;
    memset(&out, 0, sizeof out);

    if (r->kind == RF_ROAD_SINE) {
        double complex hv[OUT_COUNT];
        double f = rf_road_sine_f_hz(r, speed_mps), rms_per_h = r->amp_m / sqrt(2.0);
        double sq[INT_COUNT] = {0};
        int k;
        st = rf_frf_eval(w->frf, &c.in[0], w->outs, w->nout, f, hv);
        out.f_excitation_hz = f;
        out.rms_acc = cabs(hv[OUT_ACC]) * rms_per_h;
        out.rms_acc_wk = rf_weighting_gain(RF_WEIGHT_WK, f) * out.rms_acc;
        out.rms_travel = cabs(hv[OUT_TRAVEL]) * rms_per_h;
        out.rms_tire_force = cabs(hv[OUT_TIRE]) * rms_per_h;
        out.rms_wheel_acc = cabs(hv[OUT_WHEEL_ACC]) * rms_per_h;
        for (k = INT_LEGACY; k < INT_COUNT; k++) {
            int o = w->idx[int_def[k].out];
            double a;
            if (o < 0) continue;
            a = cabs(hv[o]) * rms_per_h;
            if (int_def[k].weight >= 0) a *= rf_weighting_gain((rf_weight)int_def[k].weight, f);
            sq[k] = a * a;
        }
        sq[INT_ACC] = out.rms_acc * out.rms_acc;
        extended(w, sq, &out);
        out.f_lo_hz = out.f_hi_hz = NAN;
    } else {
        double s[INT_COUNT], s2[INT_COUNT], sc[INT_COUNT], change, change_x = 0;
        size_t n = n_intervals;
        int automatic = n == 0, capped = 0, k, extra = 0;
        for (k = INT_LEGACY; k < INT_COUNT; k++) extra |= int_present(w, k);
        if (automatic) {
            double h_max = w->h_modes, tau = 0;
            size_t q;
            for (q = 0; q < w->s.nw; q++)
                if (c.in[0].active[q] && c.in[0].delay_s[q] > tau) tau = c.in[0].delay_s[q];
            if (tau > 0) {
                double h_rip = 1.0 / (tau * f_hi * RF_COMFORT_PTS_PER_RIPPLE);
                if (h_rip < h_max) h_max = h_rip;
            }
            n = intervals_for(h_max, f_lo, f_hi);
            if (n == 0) {
                n = RF_COMFORT_N_MAX;
                capped = 1;
            }
        }
        for (;;) {
            st = integrate(w, &c, f_lo, f_hi, n, s, s2, sc);
            change = rel_change(s, s2, sc, 0, INT_LEGACY);
            /* a singular point poisons every refinement: stop at once */
            if (!automatic || change <= RF_COMFORT_REL_TOL || st == RF_ESINGULAR) break;
            if (n * 2 > RF_COMFORT_N_MAX) {
                capped = 1;
                break;
            }
            n *= 2;
        }
        if (c.two)   /* rounding noise of tracks that cancel exactly is 0 */
            for (k = 0; k < INT_COUNT; k++)
                if (fabs(s[k]) <= RF_COMFORT_NEGLIGIBLE * sc[k]) s[k] = 0;
        out.rms_acc = sqrt(s[INT_ACC]);
        out.rms_acc_wk = sqrt(s[INT_WK]);
        out.rms_travel = sqrt(s[INT_TRAVEL]);
        out.rms_tire_force = sqrt(s[INT_TIRE]);
        out.rms_wheel_acc = sqrt(s[INT_WHEEL_ACC]);
        out.n_intervals = n;
        if (extra) {
            /* the other integrals on finer grids until they converge too;
             * the basic keys keep their values */
            change_x = rel_change(s, s2, sc, INT_LEGACY, INT_COUNT);
            while (automatic && change_x > RF_COMFORT_REL_TOL && st != RF_ESINGULAR) {
                if (n * 2 > RF_COMFORT_N_MAX) {
                    capped = 1;
                    break;
                }
                n *= 2;
                st = worse(st, integrate(w, &c, f_lo, f_hi, n, s, s2, sc));
                change_x = rel_change(s, s2, sc, INT_LEGACY, INT_COUNT);
            }
            if (c.two)
                for (k = INT_LEGACY; k < INT_COUNT; k++)
                    if (fabs(s[k]) <= RF_COMFORT_NEGLIGIBLE * sc[k]) s[k] = 0;
            extended(w, s, &out);
            if (isnan(change_x) || change_x > change) change = change_x;
        }
        if (capped && st == RF_OK) st = RF_ENOCONV;
        out.f_excitation_hz = NAN;
        /* Richardson: S_n − I ≈ (S_n − S_n/2)/15 on RMS², half that on RMS */
        out.rel_err_est = change / 30.0;
        out.f_lo_hz = f_lo;
        out.f_hi_hz = f_hi;
    }
    finish(w, &out);
    *res = out;
    return st;
}
