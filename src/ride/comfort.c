/* ridefrf — ride comfort on sine and ISO 8608 roads (include/ridefrf/comfort.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/comfort.h"
#include "ridefrf/frf.h"
#include "ridefrf/modal.h"
#include "ridefrf/weighting.h"

/* Modes whose fn lies within this factor of the integration range can put a
 * resonance peak (or its skirt) inside it, so they steer the grid. */
#define RF_COMFORT_MODE_MARGIN 2.0

/* Indices into the workspace's outputs. */
enum { OUT_ACC, OUT_TRAVEL, OUT_TIRE, OUT_WHEEL_ACC, OUT_COUNT };
/* Integrals: the four outputs plus the Wk-weighted body acceleration. */
enum { INT_ACC, INT_TRAVEL, INT_TIRE, INT_WHEEL_ACC, INT_WK, INT_COUNT };

struct rf_comfort {
    rf_system s;
    rf_frf *frf;
    rf_output outs[OUT_COUNT];
    double h_modes;   /* largest ln-f step the modes allow; INFINITY if none, 0 if undamped */
};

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
    rf_comfort *w;
    rf_mode modes[RF_MAX_MODE];
    size_t nm = 0, i, nb;
    if (!s || s->n == 0 || s->n > RF_MAX_DOF || s->nw == 0 || s->nw > RF_MAX_WHEEL ||
        s->nw >= s->n)
        return NULL;
    w = calloc(1, sizeof *w);
    if (!w) return NULL;
    w->s = *s;
    w->frf = rf_frf_alloc(s);
    if (!w->frf) {
        free(w);
        return NULL;
    }
    /* doc/interface.md §3 order: DOFs, DOF accelerations, travels, tire forces;
     * DOF 0 is the body bounce, DOF nb the first corner's wheel */
    nb = s->n - s->nw;
    if (rf_system_output(s, s->n, &w->outs[OUT_ACC]) != RF_OK ||
        rf_system_output(s, s->n + nb, &w->outs[OUT_WHEEL_ACC]) != RF_OK ||
        rf_system_output(s, 2 * s->n, &w->outs[OUT_TRAVEL]) != RF_OK ||
        rf_system_output(s, 2 * s->n + s->nw, &w->outs[OUT_TIRE]) != RF_OK) {
        rf_comfort_free(w);
        return NULL;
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

/* Simpson on n intervals of u = ln f (s[]) and on the n/2 even points of the
 * same pass (s2[]), of |H_k|²·Gd(f)·f for each integral k. */
static rf_status integrate(rf_comfort *w, const rf_input *in, int iso_class,
                           double speed_mps, size_t n, double *s, double *s2)
{
    const double u0 = log(RF_COMFORT_F_LO_HZ), u1 = log(RF_COMFORT_F_HI_HZ);
    const double h = (u1 - u0) / (double)n;
    rf_status st = RF_OK;
    size_t i, k;
    for (k = 0; k < INT_COUNT; k++) s[k] = s2[k] = 0;
    for (i = 0; i <= n; i++) {
        /* both ends exact; interior points geometric */
        double f = i == 0 ? RF_COMFORT_F_LO_HZ
                 : i == n ? RF_COMFORT_F_HI_HZ : exp(u0 + h * (double)i);
        double complex hv[OUT_COUNT];
        double g[INT_COUNT], gd = rf_road_iso8608_psd_hz(iso_class, speed_mps, f) * f;
        double wt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0), wt2 = 0;
        if (i % 2 == 0) {
            size_t j = i / 2;
            wt2 = (j == 0 || j == n / 2) ? 1.0 : (j % 2 ? 4.0 : 2.0);
        }
        st = worse(st, rf_frf_eval(w->frf, in, w->outs, OUT_COUNT, f, hv));
        for (k = 0; k < OUT_COUNT; k++) {
            double a = cabs(hv[k]);
            g[k] = a * a * gd;
        }
        {
            double wk = rf_weighting_gain(RF_WEIGHT_WK, f);
            g[INT_WK] = wk * wk * g[INT_ACC];
        }
        for (k = 0; k < INT_COUNT; k++) {
            s[k] += wt * g[k];
            s2[k] += wt2 * g[k];
        }
    }
    for (k = 0; k < INT_COUNT; k++) {
        s[k] *= h / 3.0;
        s2[k] *= 2.0 * h / 3.0;
    }
    return st;
}

/* Largest relative difference between the n and n/2 estimates. */
static double rel_change(const double *s, const double *s2)
{
    double worst = 0;
    size_t k;
    for (k = 0; k < INT_COUNT; k++) {
        double d;
        if (s[k] == 0 && s2[k] == 0) continue;
        d = fabs(s[k] - s2[k]) / fabs(s[k]);
        if (isnan(d)) return d;
        if (d > worst) worst = d;
    }
    return worst;
}

/* Smallest power of two >= RF_COMFORT_N_MIN with step <= h_max; 0 if more
 * than RF_COMFORT_N_MAX would be needed. */
static size_t intervals_for(double h_max)
{
    double span = log(RF_COMFORT_F_HI_HZ / RF_COMFORT_F_LO_HZ);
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
}

rf_status rf_comfort_eval(rf_comfort *w, const rf_road *r, double speed_mps,
                          size_t n_intervals, rf_comfort_result *res)
{
    rf_input in;
    rf_comfort_result out;
    rf_status st;

    if (!w || !r || !res || !isfinite(speed_mps) || !(speed_mps > 0)) return RF_EINVAL;
    if (r->kind == RF_ROAD_SINE) {
        if (!isfinite(r->amp_m) || !(r->amp_m > 0) || !isfinite(r->wavelength_m) ||
            !(r->wavelength_m > 0))
            return RF_EINVAL;
    } else if (r->kind == RF_ROAD_ISO8608) {
        if (r->iso_class < 0 || r->iso_class > RF_ROAD_ISO8608_NCLASS) return RF_EINVAL;
        if (n_intervals != 0 &&
            (n_intervals % 4 != 0 || n_intervals > RF_COMFORT_N_MAX))
            return RF_EINVAL;
    } else {
        return RF_EINVAL;
    }
    if (rf_system_input(&w->s, "road", speed_mps, &in) != RF_OK) return RF_EINVAL;
    memset(&out, 0, sizeof out);

    if (r->kind == RF_ROAD_SINE) {
        double complex hv[OUT_COUNT];
        double f = rf_road_sine_f_hz(r, speed_mps), rms_per_h = r->amp_m / sqrt(2.0);
        st = rf_frf_eval(w->frf, &in, w->outs, OUT_COUNT, f, hv);
        out.f_excitation_hz = f;
        out.rms_acc = cabs(hv[OUT_ACC]) * rms_per_h;
        out.rms_acc_wk = rf_weighting_gain(RF_WEIGHT_WK, f) * out.rms_acc;
        out.rms_travel = cabs(hv[OUT_TRAVEL]) * rms_per_h;
        out.rms_tire_force = cabs(hv[OUT_TIRE]) * rms_per_h;
        out.rms_wheel_acc = cabs(hv[OUT_WHEEL_ACC]) * rms_per_h;
    } else {
        double s[INT_COUNT], s2[INT_COUNT], change;
        size_t n = n_intervals;
        int automatic = n == 0, capped = 0;
        if (automatic) {
            double h_max = w->h_modes, tau = 0;
            size_t q;
            for (q = 0; q < w->s.nw; q++)
                if (in.active[q] && in.delay_s[q] > tau) tau = in.delay_s[q];
            if (tau > 0) {
                double h_rip = 1.0 / (tau * RF_COMFORT_F_HI_HZ * RF_COMFORT_PTS_PER_RIPPLE);
                if (h_rip < h_max) h_max = h_rip;
            }
            n = intervals_for(h_max);
            if (n == 0) {
                n = RF_COMFORT_N_MAX;
                capped = 1;
            }
        }
        for (;;) {
            st = integrate(w, &in, r->iso_class, speed_mps, n, s, s2);
            change = rel_change(s, s2);
            /* a singular point poisons every refinement: stop at once */
            if (!automatic || change <= RF_COMFORT_REL_TOL || st == RF_ESINGULAR) break;
            if (n * 2 > RF_COMFORT_N_MAX) {
                capped = 1;
                break;
            }
            n *= 2;
        }
        if (capped && st == RF_OK) st = RF_ENOCONV;
        out.f_excitation_hz = NAN;
        out.n_intervals = n;
        /* Richardson: S_n − I ≈ (S_n − S_n/2)/15 on RMS², half that on RMS */
        out.rel_err_est = change / 30.0;
        out.rms_acc = sqrt(s[INT_ACC]);
        out.rms_acc_wk = sqrt(s[INT_WK]);
        out.rms_travel = sqrt(s[INT_TRAVEL]);
        out.rms_tire_force = sqrt(s[INT_TIRE]);
        out.rms_wheel_acc = sqrt(s[INT_WHEEL_ACC]);
    }
    finish(w, &out);
    *res = out;
    return st;
}
