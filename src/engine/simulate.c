/* ridefrf — linear time-domain simulation (equations in simulate.h). */
#include <math.h>
#include <string.h>
#include "ridefrf/linalg.h"
#include "ridefrf/simulate.h"

#define AUG_MAX (RF_SIM_MAX_STATE + 2 * RF_SIM_MAX_INPUT)
/* Taylor terms after scaling the matrix to 1-norm <= EXPM_NORM: the
 * remainder is below EXPM_NORM^(EXPM_TERMS+1)/(EXPM_TERMS+1)! ~ 1e-25. */
#define EXPM_NORM 0.5
#define EXPM_TERMS 18
/* Squarings beyond this mean a step absurdly long against the fastest mode. */
#define EXPM_MAX_SQUARINGS 60

static void matmul(size_t n, const double *a, const double *b, double *c)
{
    size_t i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double s = 0;
            for (k = 0; k < n; k++) s += a[i * n + k] * b[k * n + j];
            c[i * n + j] = s;
        }
}

/* e = exp(a) for an n-by-n matrix (a is scaled in place). */
static rf_status expm(size_t n, double *a, double *e)
{
    double term[AUG_MAX * AUG_MAX], tmp[AUG_MAX * AUG_MAX], norm = 0;
    size_t i, j, k;
    int sq = 0;
    for (j = 0; j < n; j++) {
        double c = 0;
        for (i = 0; i < n; i++) c += fabs(a[i * n + j]);
        if (c > norm) norm = c;
    }
    if (!isfinite(norm)) return RF_EINVAL;
    while (norm > EXPM_NORM) {
        norm *= 0.5;
        if (++sq > EXPM_MAX_SQUARINGS) return RF_ERANGE;
    }
    for (i = 0; i < n * n; i++) a[i] = ldexp(a[i], -sq);
    for (i = 0; i < n * n; i++) e[i] = term[i] = (i % (n + 1) == 0) ? 1.0 : 0.0;
    for (k = 1; k <= EXPM_TERMS; k++) {
        matmul(n, term, a, tmp);
        for (i = 0; i < n * n; i++) {
            term[i] = tmp[i] / (double)k;
            e[i] += term[i];
        }
    }
    for (; sq > 0; sq--) {
        matmul(n, e, e, tmp);
        memcpy(e, tmp, n * n * sizeof *e);
    }
    for (i = 0; i < n * n; i++)
        if (!isfinite(e[i])) return RF_ERANGE;
    return RF_OK;
}

/* M⁻¹ by complex LU (M is real; its imaginary parts stay 0). */
static rf_status invert(size_t n, const double *m, double *minv)
{
    double complex lu[RF_MAX_DOF * RF_MAX_DOF], b[RF_MAX_DOF * RF_MAX_DOF];
    size_t perm[RF_MAX_DOF], i;
    for (i = 0; i < n * n; i++) {
        lu[i] = m[i];
        b[i] = (i % (n + 1) == 0) ? 1.0 : 0.0;
    }
    if (rf_linalg_lu_decomp(n, lu, perm, NULL) != RF_OK) return RF_EINVAL;
    rf_linalg_lu_solve(n, lu, perm, n, b);
    for (i = 0; i < n * n; i++) minv[i] = creal(b[i]);
    return RF_OK;
}

rf_status rf_sim_plan_make(const rf_system *s, const double *force, double dt_s,
                           rf_sim_plan *p)
{
    double aug[AUG_MAX * AUG_MAX], e[AUG_MAX * AUG_MAX];
    double mk[RF_MAX_DOF * RF_MAX_DOF], mc[RF_MAX_DOF * RF_MAX_DOF];
    size_t n, nw, ni, ns, na, i, j, k;
    rf_status st;
    if (!s || !p || !(isfinite(dt_s) && dt_s > 0) || s->n == 0 || s->n > RF_MAX_DOF ||
        s->nw > RF_MAX_WHEEL)
        return RF_EINVAL;
    memset(p, 0, sizeof *p);
    n = s->n;
    nw = s->nw;
    ni = nw + 1;
    ns = 2 * n;
    na = ns + 2 * ni;
    p->n = n;
    p->nw = nw;
    p->dt_s = dt_s;
    if (force) memcpy(p->force, force, n * sizeof *force);
    if ((st = invert(n, s->m, p->minv)) != RF_OK) return st;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double a = 0, b = 0;
            for (k = 0; k < n; k++) {
                a += p->minv[i * n + k] * s->k[k * n + j];
                b += p->minv[i * n + k] * s->c[k * n + j];
            }
            mk[i * n + j] = a;
            mc[i * n + j] = b;
        }
    for (i = 0; i < n; i++)
        for (j = 0; j < nw; j++) {
            double a = 0;
            for (k = 0; k < n; k++) a += p->minv[i * n + k] * s->cr[k * nw + j];
            p->minv_cr[i * nw + j] = a;
        }
    memset(aug, 0, sizeof aug);
    for (i = 0; i < n; i++) {
        aug[i * na + n + i] = dt_s;                         /* x' = p + ... */
        for (j = 0; j < n; j++) {
            aug[(n + i) * na + j] = -mk[i * n + j] * dt_s;  /* p' = −M⁻¹K x */
            aug[(n + i) * na + n + j] = -mc[i * n + j] * dt_s;
        }
        for (j = 0; j < nw; j++) {
            double kr = 0, cmc = 0;
            for (k = 0; k < n; k++) {
                kr += p->minv[i * n + k] * s->kr[k * nw + j];
                cmc += mc[i * n + k] * p->minv_cr[k * nw + j];
            }
            aug[i * na + ns + j] = p->minv_cr[i * nw + j] * dt_s;
            aug[(n + i) * na + ns + j] = (kr - cmc) * dt_s;
        }
        {
            double fi = 0;
            for (k = 0; k < n; k++) fi += p->minv[i * n + k] * p->force[k];
            aug[(n + i) * na + ns + nw] = fi * dt_s;
        }
    }
    for (j = 0; j < ni; j++) aug[(ns + j) * na + ns + ni + j] = 1.0;
    if ((st = expm(na, aug, e)) != RF_OK) return st;
    for (i = 0; i < ns; i++) {
        for (j = 0; j < ns; j++) p->phi[i * ns + j] = e[i * na + j];
        for (j = 0; j < ni; j++) {
            p->g1[i * ni + j] = e[i * na + ns + j];
            p->g2[i * ni + j] = e[i * na + ns + ni + j];
        }
    }
    return RF_OK;
}

/* Sample k of an input (NULL: 0). */
static double at(const double *u, size_t k)
{
    return u ? u[k] : 0.0;
}

double rf_sim_drive_sample(const double *u, size_t k, size_t ns)
{
    if (!u || k == 0 || k + 1 >= ns) return at(u, k);
    return u[k] - (u[k + 1] - 2 * u[k] + u[k - 1]) / 12.0;
}

double rf_sim_rate(const double *u, size_t k, size_t ns, double dt)
{
    if (!u || ns < 2) return 0.0;
    if (k == 0) return (u[1] - u[0]) / dt;
    if (k == ns - 1) return (u[k] - u[k - 1]) / dt;
    return (u[k + 1] - u[k - 1]) / (2 * dt);
}

rf_status rf_sim_run(const rf_sim_plan *p, const rf_system *s, const double *const *u,
                     const double *fsig, const double *x0, const double *v0, size_t ns,
                     const rf_output *outs, size_t nout, double *y)
{
    double z[RF_SIM_MAX_STATE], zn[RF_SIM_MAX_STATE], w[RF_SIM_MAX_INPUT] = {0}, wn[RF_SIM_MAX_INPUT] = {0};
    size_t n, nw, ni, nz, i, j, k, q;
    if (!p || !s || s->n != p->n || s->nw != p->nw || (nout && (!outs || !y)) || ns == 0)
        return RF_EINVAL;
    n = p->n;
    nw = p->nw;
    ni = nw + 1;
    nz = 2 * n;
    for (j = 0; j < nout; j++)
        if (outs[j].deriv != 0 && outs[j].deriv != 2) return RF_EINVAL;
    for (j = 0; j < nout; j++)
        if (outs[j].deriv == 2) {
            for (i = 0; i < n; i++)
                if (outs[j].cc[i] != 0) return RF_EINVAL;
            for (q = 0; q < nw; q++)
                if (outs[j].dk[q] != 0 || outs[j].dc[q] != 0) return RF_EINVAL;
        }
#define SIG(q) ((q) < nw ? (u ? u[q] : NULL) : fsig)
    for (q = 0; q < ni; q++) w[q] = rf_sim_drive_sample(SIG(q), 0, ns);
    for (i = 0; i < n; i++) {
        double c = 0;
        for (q = 0; q < nw; q++) c += p->minv_cr[i * nw + q] * w[q];
        z[i] = x0 ? x0[i] : 0.0;
        z[n + i] = (v0 ? v0[i] : 0.0) - c;
    }
    for (k = 0; k < ns; k++) {
        double xd[RF_MAX_DOF], xdd[RF_MAX_DOF], ud[RF_MAX_WHEEL];
        int need_acc = 0;
        double raw[RF_SIM_MAX_INPUT];
        for (q = 0; q < ni; q++) raw[q] = at(SIG(q), k);
        for (q = 0; q < nw; q++) ud[q] = rf_sim_rate(SIG(q), k, ns, p->dt_s);
        for (i = 0; i < n; i++) {
            double c = 0;
            for (q = 0; q < nw; q++) c += p->minv_cr[i * nw + q] * w[q];
            xd[i] = z[n + i] + c;
        }
        for (j = 0; j < nout; j++) need_acc |= outs[j].deriv == 2;
        if (need_acc)
            for (i = 0; i < n; i++) {
                double f = 0;
                size_t r;
                for (r = 0; r < n; r++) {
                    double gr = p->force[r] * raw[nw];
                    size_t c2;
                    for (c2 = 0; c2 < n; c2++) gr -= s->k[r * n + c2] * z[c2] + s->c[r * n + c2] * xd[c2];
                    for (q = 0; q < nw; q++) gr += s->kr[r * nw + q] * raw[q] + s->cr[r * nw + q] * ud[q];
                    f += p->minv[i * n + r] * gr;
                }
                xdd[i] = f;
            }
        for (j = 0; j < nout; j++) {
            const rf_output *o = &outs[j];
            double v = 0;
            if (o->deriv == 2) {
                for (i = 0; i < n; i++) v += o->ck[i] * xdd[i];
            } else {
                for (i = 0; i < n; i++) v += o->ck[i] * z[i] + o->cc[i] * xd[i];
                for (q = 0; q < nw; q++) v += o->dk[q] * raw[q] + o->dc[q] * ud[q];
            }
            y[j * ns + k] = v;
        }
        if (k + 1 == ns) break;
        for (q = 0; q < ni; q++) wn[q] = rf_sim_drive_sample(SIG(q), k + 1, ns);
        for (i = 0; i < nz; i++) {
            double v = 0;
            for (j = 0; j < nz; j++) v += p->phi[i * nz + j] * z[j];
            for (q = 0; q < ni; q++) v += p->g1[i * ni + q] * w[q] + p->g2[i * ni + q] * (wn[q] - w[q]);
            zn[i] = v;
        }
        memcpy(z, zn, nz * sizeof *z);
        memcpy(w, wn, ni * sizeof *w);
    }
#undef SIG
    return RF_OK;
}
