/* ridefrf — pieces shared by the diagnosis routes (see diag_util.h). */
#include <math.h>
#include <stdlib.h>
#include "diagnose/diag_util.h"
#include "internal.h"

double rf_diag_huber(double r)
{
    double a = fabs(r);
    return a <= RF_DIAG_HUBER ? r * r : 2 * RF_DIAG_HUBER * a - RF_DIAG_HUBER * RF_DIAG_HUBER;
}

double rf_diag_wrap_deg(double x)
{
    x = fmod(x, 360.0);
    if (x > 180) x -= 360;
    if (x <= -180) x += 360;
    return x;
}

double rf_diag_quantile(double *v, size_t n, double q)
{
    if (n == 0) return NAN;
    qsort(v, n, sizeof *v, rf_cmp_double);
    return v[(size_t)(q * (double)(n - 1) + 0.5)];
}

double rf_diag_second_diff_sigma(const double *r, const size_t *series, size_t n, int wrap,
                                 double *work)
{
    size_t i, k = 0;
    for (i = 1; i + 1 < n; i++) {
        double d;
        if (series[i - 1] != series[i] || series[i + 1] != series[i]) continue;
        if (!isfinite(r[i - 1]) || !isfinite(r[i]) || !isfinite(r[i + 1])) continue;
        d = r[i] - 0.5 * (r[i - 1] + r[i + 1]);
        work[k++] = fabs(wrap ? rf_diag_wrap_deg(d) : d);
    }
    return k ? RF_DIAG_MAD_TO_SIGMA * rf_diag_quantile(work, k, 0.5) / sqrt(1.5) : NAN;
}

double rf_diag_golden(double (*f)(void *ctx, double x), void *ctx, double a, double b,
                      double tol, double *x)
{
    const double g = 0.6180339887498949;
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(ctx, x1), f2 = f(ctx, x2);
    while (b - a > tol) {
        if (f1 <= f2) {
            b = x2; x2 = x1; f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(ctx, x1);
        } else {
            a = x1; x1 = x2; f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(ctx, x2);
        }
    }
    *x = f1 <= f2 ? x1 : x2;
    return f1 <= f2 ? f1 : f2;
}
