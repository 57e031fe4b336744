/* ridefrf — road excitation (include/ridefrf/road.h). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/road.h"
#include "internal.h"

static const char *const class_names[RF_ROAD_ISO8608_NCLASS + 1] = {
    "A", "B", "C", "D", "E", "F", "G", "H"
};

rf_status rf_road_iso8608_class(const char *name, int *k)
{
    int i;
    if (!name || !k) return RF_EINVAL;
    for (i = 0; i <= RF_ROAD_ISO8608_NCLASS; i++)
        if (strcmp(name, class_names[i]) == 0) {
            *k = i;
            return RF_OK;
        }
    return RF_EINVAL;
}

const char *rf_road_iso8608_name(int k)
{
    return (k >= 0 && k <= RF_ROAD_ISO8608_NCLASS) ? class_names[k] : "?";
}

double rf_road_iso8608_gd_n0(int k)
{
    if (k < 0 || k > RF_ROAD_ISO8608_NCLASS) return NAN;
    return 16e-6 * ldexp(1.0, 2 * k);   /* 16·4^k·1e-6, 4^k exact */
}

double rf_road_iso8608_psd_n(int k, double n_cpm)
{
    double gd0 = rf_road_iso8608_gd_n0(k), r;
    if (isnan(gd0) || isnan(n_cpm) || n_cpm <= 0.0) return NAN;
    r = RF_ROAD_ISO8608_N0 / n_cpm;
    return gd0 * r * r;
}

double rf_road_iso8608_psd_hz(int k, double speed_mps, double f_hz)
{
    if (!(speed_mps > 0.0) || isinf(speed_mps)) return NAN;
    if (isnan(f_hz) || f_hz <= 0.0) return NAN;
    return rf_road_iso8608_psd_n(k, f_hz / speed_mps) / speed_mps;
}

double rf_road_sine_f_hz(const rf_road *r, double speed_mps)
{
    if (!r || r->kind != RF_ROAD_SINE) return NAN;
    return speed_mps / r->wavelength_m;
}

/* Parse a positive finite number filling exactly [s, s+len); 0 on failure.
 * strtod would skip leading blanks and accept inf/nan/hex; blanks and
 * non-finite values are refused here, hex is harmless. */
static int parse_pos(const char *s, size_t len, double *out)
{
    char buf[64], *end;
    double v;
    if (len == 0 || len >= sizeof buf) return 0;
    memcpy(buf, s, len);
    buf[len] = '\0';
    if (buf[0] == ' ' || buf[0] == '\t' || buf[0] == '\n') return 0;
    errno = 0;
    v = strtod(buf, &end);
    if (end != buf + len || errno == ERANGE || !isfinite(v) || !(v > 0.0)) return 0;
    *out = v;
    return 1;
}

static rf_status parse_sine(const char *spec, const char *p, rf_road *r,
                            char *err, size_t errlen)
{
    int have_amp = 0, have_wl = 0;
    double amp = 0.0, wl = 0.0;

    while (*p) {
        const char *item = p, *eq, *val;
        size_t klen, vlen;
        double v;
        int *have;
        double *dst;

        p = item + strcspn(item, ",");
        eq = memchr(item, '=', (size_t)(p - item));
        if (p == item) {
            rf_errorf(err, errlen, "--road '%s': empty item", spec);
            return RF_EPARSE;
        }
        if (!eq) {
            rf_errorf(err, errlen, "--road '%s': '%.*s' is not key=value",
                      spec, (int)(p - item), item);
            return RF_EPARSE;
        }
        klen = (size_t)(eq - item);
        val = eq + 1;
        vlen = (size_t)(p - val);
        if (klen == 3 && memcmp(item, "amp", 3) == 0) {
            have = &have_amp;
            dst = &amp;
        } else if (klen == 10 && memcmp(item, "wavelength", 10) == 0) {
            have = &have_wl;
            dst = &wl;
        } else {
            rf_errorf(err, errlen,
                      "--road '%s': unknown key '%.*s' (sine takes amp, wavelength)",
                      spec, (int)klen, item);
            return RF_EPARSE;
        }
        if (*have) {
            rf_errorf(err, errlen, "--road '%s': duplicate key '%.*s'",
                      spec, (int)klen, item);
            return RF_EPARSE;
        }
        if (!parse_pos(val, vlen, &v)) {
            rf_errorf(err, errlen,
                      "--road '%s': '%.*s' needs a positive finite number in metres, got '%.*s'",
                      spec, (int)klen, item, (int)vlen, val);
            return RF_EPARSE;
        }
        *have = 1;
        *dst = v;
        if (*p == ',') {
            p++;
            if (*p == '\0') {
                rf_errorf(err, errlen, "--road '%s': trailing ','", spec);
                return RF_EPARSE;
            }
        }
    }
    if (!have_amp || !have_wl) {
        rf_errorf(err, errlen, "--road '%s': missing '%s'", spec,
                  !have_amp ? "amp" : "wavelength");
        return RF_EPARSE;
    }
    memset(r, 0, sizeof *r);
    r->kind = RF_ROAD_SINE;
    r->amp_m = amp;
    r->wavelength_m = wl;
    return RF_OK;
}

rf_status rf_road_parse(const char *spec, rf_road *r, char *err, size_t errlen)
{
    const char *colon;
    size_t klen;

    if (!spec || !r) {
        rf_errorf(err, errlen, "--road: no road given");
        return RF_EINVAL;
    }
    colon = strchr(spec, ':');
    klen = colon ? (size_t)(colon - spec) : strlen(spec);
    if (colon && klen == 4 && memcmp(spec, "sine", 4) == 0)
        return parse_sine(spec, colon + 1, r, err, errlen);
    if (colon && klen == 7 && memcmp(spec, "iso8608", 7) == 0) {
        int k;
        if (rf_road_iso8608_class(colon + 1, &k) != RF_OK) {
            rf_errorf(err, errlen,
                      "--road '%s': unknown ISO 8608 class '%s' (valid: A B C D E F G H)",
                      spec, colon + 1);
            return RF_EPARSE;
        }
        memset(r, 0, sizeof *r);
        r->kind = RF_ROAD_ISO8608;
        r->iso_class = k;
        return RF_OK;
    }
    if (colon && klen == 7 && memcmp(spec, "profile", 7) == 0) {
        if (colon[1] == '\0') {
            rf_errorf(err, errlen, "--road '%s': profile:FILE needs a file name", spec);
            return RF_EPARSE;
        }
        memset(r, 0, sizeof *r);
        r->kind = RF_ROAD_PROFILE;
        r->profile_path = colon + 1;
        return RF_OK;
    }
    rf_errorf(err, errlen,
              "--road '%s': unknown road kind '%.*s' (expected sine:amp=A,wavelength=L, "
              "iso8608:A..H or profile:FILE)", spec, (int)klen, spec);
    return RF_EPARSE;
}

double rf_road_integrate_log(double (*fn)(double f_hz, void *ctx), void *ctx,
                             double f_lo, double f_hi, size_t n)
{
    double u0, h, sum;
    size_t i;

    if (!fn || n < 2 || n % 2 != 0) return NAN;
    if (!(f_lo > 0.0) || !(f_hi > f_lo) || isinf(f_hi)) return NAN;

    u0 = log(f_lo);
    h = (log(f_hi) - u0) / (double)n;
    sum = fn(f_lo, ctx) * f_lo + fn(f_hi, ctx) * f_hi;
    for (i = 1; i < n; i++) {
        double f = exp(u0 + h * (double)i);
        sum += (i % 2 ? 4.0 : 2.0) * fn(f, ctx) * f;
    }
    return sum * h / 3.0;
}
