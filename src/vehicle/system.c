/* ridefrf — assembly of the linear vehicle system (derivation: doc/models.md).
 *
 * Every model is a rigid body on corners. Corner i sits at longitudinal
 * offset x_i (front +a, rear -b) and lateral offset y_i (left +t/2); the body
 * point above it moves  z + x_i*pitch + y_i*roll  (only the DOFs the model
 * has). With g_i the row vector such that travel_i = g_i·x (body point minus
 * wheel) and e_i selecting wheel i, the potential and dissipation functions
 *     V = ½ Σ ks_i (g_i·x)² + ½ Σ kt_i (e_i·x − u_i)² + ½ Σ karb (g_L·x − g_R·x)²
 *     D = ½ Σ cs_i (g_i·x')² + ½ Σ ct_i (e_i·x' − u_i')²
 * give, by Lagrange's equations,
 *     K = Σ ks_i g_iᵀg_i + Σ kt_i e_iᵀe_i + Σ karb (g_L − g_R)ᵀ(g_L − g_R)
 *     C = Σ cs_i g_iᵀg_i + Σ ct_i e_iᵀe_i,     Kr[:, i] = kt_i e_iᵀ,  Cr[:, i] = ct_i e_iᵀ
 * and M = diag(body mass, inertias, wheel masses). Nothing is copied from
 * the papers' printed equations (the 7-DOF pitch/roll rows of the dual-damping
 * paper, ASAT-14 2011, carry sign errors). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "ridefrf/system.h"

typedef struct {
    double x, y, ks, cs, kt, ct, mu;
    const char *suffix;   /* corner name: "", "f", "fl", ... */
} corner;

static void put_name(char *dst, const char *a, const char *b)
{
    snprintf(dst, RF_NAME_MAX, "%s%s", a, b);
}

/* The travel row of wheel w: body point above it minus the wheel. */
static void travel_row(const rf_system *s, size_t w, double *g)
{
    size_t j, nb = rf_system_body_dofs(s);
    double body[3] = {1.0, s->wheel_x[w], s->wheel_y[w]};
    for (j = 0; j < s->n; j++) g[j] = 0.0;
    for (j = 0; j < nb; j++) g[j] = body[j];   /* NOLINT: nb <= 3 */
    g[nb + w] = -1.0;
}

rf_status rf_system_assemble(const rf_model *m, rf_system *s)
{
    corner cn[RF_MAX_WHEEL];
    const double *v;
    size_t nb, nc, i, j, r;
    double karb[2] = {0, 0};

    if (!m || !s) return RF_EINVAL;
    v = m->v;
    memset(s, 0, sizeof *s);
    switch (m->kind) {
    case RF_QUARTER:
        nb = 1; nc = 1;
        cn[0] = (corner){0, 0, v[RF_K_KS], v[RF_K_CS], v[RF_K_KT], v[RF_K_CT], v[RF_K_MU], ""};
        strcpy(s->dof[0], "zs");
        s->m[0] = v[RF_K_MS];
        s->static_load[0] = (v[RF_K_MS] + v[RF_K_MU]) * RF_G;
        if (rf_model_has_seat(m)) s->static_load[0] += v[RF_K_SEAT_M] * RF_G;
        break;
    case RF_HALF:
        nb = 2; nc = 2;
        cn[0] = (corner){v[RF_K_A], 0, v[RF_K_KSF], v[RF_K_CSF], v[RF_K_KTF], v[RF_K_CTF], v[RF_K_MUF], "f"};
        cn[1] = (corner){-v[RF_K_B], 0, v[RF_K_KSR], v[RF_K_CSR], v[RF_K_KTR], v[RF_K_CTR], v[RF_K_MUR], "r"};
        strcpy(s->dof[0], "z");
        strcpy(s->dof[1], "pitch");
        s->wheelbase = v[RF_K_A] + v[RF_K_B];
        break;
    case RF_FULL: {
        double hf = 0.5 * v[RF_K_TF], hr = 0.5 * v[RF_K_TR];
        nb = 3; nc = 4;
        cn[0] = (corner){v[RF_K_A], hf, v[RF_K_KSF], v[RF_K_CSF], v[RF_K_KTF], v[RF_K_CTF], v[RF_K_MUF], "fl"};
        cn[1] = (corner){v[RF_K_A], -hf, v[RF_K_KSF], v[RF_K_CSF], v[RF_K_KTF], v[RF_K_CTF], v[RF_K_MUF], "fr"};
        cn[2] = (corner){-v[RF_K_B], hr, v[RF_K_KSR], v[RF_K_CSR], v[RF_K_KTR], v[RF_K_CTR], v[RF_K_MUR], "rl"};
        cn[3] = (corner){-v[RF_K_B], -hr, v[RF_K_KSR], v[RF_K_CSR], v[RF_K_KTR], v[RF_K_CTR], v[RF_K_MUR], "rr"};
        strcpy(s->dof[0], "z");
        strcpy(s->dof[1], "pitch");
        strcpy(s->dof[2], "roll");
        karb[0] = v[RF_K_KARBF];
        karb[1] = v[RF_K_KARBR];
        s->wheelbase = v[RF_K_A] + v[RF_K_B];
        break;
    }
    default:
        return RF_EINVAL;
    }
    s->nseat = rf_model_has_seat(m) ? 1u : 0u;
    s->n = nb + nc + s->nseat;
    s->nw = nc;
    s->nbody = nb;
    if (m->kind == RF_HALF) {
        s->m[1 * s->n + 1] = v[RF_K_IY];
    } else if (m->kind == RF_FULL) {
        s->m[1 * s->n + 1] = v[RF_K_IY];
        s->m[2 * s->n + 2] = v[RF_K_IX];
    }
    if (m->kind != RF_QUARTER) s->m[0] = v[RF_K_MS];

    /* travel rows g_i */
    double g[RF_MAX_WHEEL][RF_MAX_DOF];
    memset(g, 0, sizeof g);
    for (i = 0; i < nc; i++) {
        double body[3] = {1.0, cn[i].x, cn[i].y};
        size_t w = nb + i;
        for (j = 0; j < nb; j++) g[i][j] = body[j];
        g[i][w] = -1.0;
        put_name(s->dof[w], m->kind == RF_QUARTER ? "zu" : "zu_", cn[i].suffix);
        snprintf(s->wheel[i], RF_NAME_MAX, "%s", m->kind == RF_QUARTER ? "road" : cn[i].suffix);
        s->wheel_x[i] = cn[i].x;
        s->wheel_y[i] = cn[i].y;
        s->m[w * s->n + w] = cn[i].mu;
        s->kr[w * s->nw + i] = cn[i].kt;
        s->cr[w * s->nw + i] = cn[i].ct;
        s->k[w * s->n + w] += cn[i].kt;
        s->c[w * s->n + w] += cn[i].ct;
        for (j = 0; j < s->n; j++)
            for (r = 0; r < s->n; r++) {
                s->k[j * s->n + r] += cn[i].ks * g[i][j] * g[i][r];
                s->c[j * s->n + r] += cn[i].cs * g[i][j] * g[i][r];
            }
    }
    if (s->nseat) {
        /* seat travel row: seat minus the body point below it */
        double body[3] = {1.0, 0.0, 0.0}, gs[RF_MAX_DOF] = {0};
        size_t d = nb + nc;
        s->seat_x = m->kind != RF_QUARTER ? v[RF_K_SEAT_X] : 0.0;
        s->seat_y = m->kind == RF_FULL ? v[RF_K_SEAT_Y] : 0.0;
        body[1] = s->seat_x;
        body[2] = s->seat_y;
        for (j = 0; j < nb; j++) gs[j] = -body[j];
        gs[d] = 1.0;
        strcpy(s->dof[d], "seat");
        s->m[d * s->n + d] = v[RF_K_SEAT_M];
        for (j = 0; j < s->n; j++)
            for (r = 0; r < s->n; r++) {
                s->k[j * s->n + r] += v[RF_K_SEAT_K] * gs[j] * gs[r];
                s->c[j * s->n + r] += v[RF_K_SEAT_C] * gs[j] * gs[r];
            }
    }
    if (m->kind == RF_HALF) {
        double l = s->wheelbase;
        s->static_load[0] = (v[RF_K_MS] * v[RF_K_B] / l + v[RF_K_MUF]) * RF_G;
        s->static_load[1] = (v[RF_K_MS] * v[RF_K_A] / l + v[RF_K_MUR]) * RF_G;
        if (s->nseat) {
            s->static_load[0] += v[RF_K_SEAT_M] * (v[RF_K_B] + s->seat_x) / l * RF_G;
            s->static_load[1] += v[RF_K_SEAT_M] * (v[RF_K_A] - s->seat_x) / l * RF_G;
        }
    } else if (m->kind == RF_FULL) {
        double l = s->wheelbase;
        for (i = 0; i < 4; i++)
            s->static_load[i] = (i < 2 ? v[RF_K_MS] * v[RF_K_B] / (2 * l) + v[RF_K_MUF]
                                       : v[RF_K_MS] * v[RF_K_A] / (2 * l) + v[RF_K_MUR]) * RF_G;
        if (s->nseat)
            for (i = 0; i < 4; i++) {
                double ax = i < 2 ? (v[RF_K_B] + s->seat_x) / l : (v[RF_K_A] - s->seat_x) / l;
                double t = i < 2 ? v[RF_K_TF] : v[RF_K_TR];
                double side = i % 2 == 0 ? 0.5 + s->seat_y / t : 0.5 - s->seat_y / t;
                s->static_load[i] += v[RF_K_SEAT_M] * ax * side * RF_G;
            }
        /* anti-roll bars act on left-minus-right travel of each axle */
        for (i = 0; i < 2; i++) {
            double d[RF_MAX_DOF];
            for (j = 0; j < s->n; j++) d[j] = g[2 * i][j] - g[2 * i + 1][j];
            for (j = 0; j < s->n; j++)
                for (r = 0; r < s->n; r++)
                    s->k[j * s->n + r] += karb[i] * d[j] * d[r];
        }
    }
    return RF_OK;
}

size_t rf_system_body_dofs(const rf_system *s)
{
    if (!s) return 0;
    return s->nbody ? s->nbody : s->n - s->nw - s->nseat;
}

/* Outputs in doc/interface.md §3 order: DOFs, DOF accelerations, travels, tire forces. */
size_t rf_system_output_count(const rf_system *s)
{
    return 2 * s->n + 2 * s->nw + s->nseat;
}

rf_status rf_system_output(const rf_system *s, size_t i, rf_output *o)
{
    size_t n, nw, nb, j;
    if (!s || !o || i >= rf_system_output_count(s)) return RF_EINVAL;
    n = s->n;
    nw = s->nw;
    nb = rf_system_body_dofs(s);
    memset(o, 0, sizeof *o);
    if (i < 2 * n) {
        size_t d = i % n;
        o->ck[d] = 1.0;
        o->deriv = i < n ? 0 : 2;
        put_name(o->name, s->dof[d], i < n ? "" : "_acc");
        return RF_OK;
    }
    i -= 2 * n;
    if (i == 2 * nw) {   /* seat_travel: seat minus the body point below it */
        double body[3] = {1.0, s->seat_x, s->seat_y};
        for (j = 0; j < nb; j++) o->ck[j] = -body[j];   /* NOLINT: nb <= 3 */
        o->ck[nb + nw] = 1.0;
        put_name(o->name, "seat_travel", "");
        return RF_OK;
    }
    size_t w = i % nw;
    const char *sfx = s->wheel[w];
    int quarter = nw == 1 && nb == 1;
    if (i < nw) {   /* travel: body point above the wheel minus the wheel */
        travel_row(s, w, o->ck);
        put_name(o->name, quarter ? "travel" : "travel_", quarter ? "" : sfx);
    } else {        /* dynamic tire force kt(zr - zu) + ct(zr' - zu') */
        double kt = s->kr[(nb + w) * nw + w], ct = s->cr[(nb + w) * nw + w];
        o->ck[nb + w] = -kt;
        o->cc[nb + w] = -ct;
        o->dk[w] = kt;
        o->dc[w] = ct;
        put_name(o->name, quarter ? "tire_force" : "tire_force_", quarter ? "" : sfx);
    }
    return RF_OK;
}

rf_status rf_system_point_output(const rf_system *s, double x_m, double y_m, int deriv,
                                 rf_output *o)
{
    double body[3];
    size_t j;
    size_t nb = rf_system_body_dofs(s);
    if (!s || !o || (deriv != 0 && deriv != 2) || nb == 0 || nb > 3)
        return RF_EINVAL;
    memset(o, 0, sizeof *o);
    body[0] = 1.0;
    body[1] = x_m;
    body[2] = y_m;
    for (j = 0; j < nb; j++) o->ck[j] = body[j];
    o->deriv = deriv;
    put_name(o->name, "point", deriv ? "_acc" : "");
    return RF_OK;
}

rf_status rf_system_output_find(const rf_system *s, const char *name,
                                rf_output *out)
{
    size_t i, n = rf_system_output_count(s);
    for (i = 0; i < n; i++) {
        rf_output o;
        rf_system_output(s, i, &o);
        if (strcmp(o.name, name) == 0) {
            *out = o;
            return RF_OK;
        }
    }
    return RF_EINVAL;
}

int rf_input_is_force(const rf_input *in)
{
    return in->force_dof != RF_INPUT_ROAD;
}

void rf_input_force_vector(const rf_system *s, const rf_input *in, double *f)
{
    size_t i;
    for (i = 0; i < s->n; i++)
        f[i] = in->force_dof == RF_INPUT_FORCES ? in->force[i]
             : in->force_dof == (int)i ? 1.0 : 0.0;
}

rf_status rf_system_input(const rf_system *s, const char *name,
                          double speed_mps, rf_input *in)
{
    size_t w, d;
    if (!s || !name || !in) return RF_EINVAL;
    memset(in, 0, sizeof *in);
    in->force_dof = RF_INPUT_ROAD;
    snprintf(in->name, RF_NAME_MAX, "%s", name);
    if (strncmp(name, "actuator", 8) == 0) {
        for (w = 0; w < s->nw; w++)
            if (s->nw == 1 ? name[8] == '\0'
                           : name[8] == '_' && strcmp(name + 9, s->wheel[w]) == 0) {
                in->force_dof = RF_INPUT_FORCES;
                travel_row(s, w, in->force);
                return RF_OK;
            }
        return RF_EINVAL;
    }
    if (strncmp(name, "force:", 6) == 0) {
        for (d = 0; d < s->n; d++)
            if (strcmp(name + 6, s->dof[d]) == 0) {
                in->force_dof = (int)d;
                return RF_OK;
            }
        return RF_EINVAL;
    }
    if (strcmp(name, "road") == 0) {
        if (s->nw > 1 && !(isfinite(speed_mps) && speed_mps > 0)) return RF_EINVAL;
        for (w = 0; w < s->nw; w++) {
            in->active[w] = 1;
            /* the rear axle sees the front's road (a+b)/V later */
            in->delay_s[w] = s->wheel_x[w] < 0 ? s->wheelbase / speed_mps : 0.0;
        }
        return RF_OK;
    }
    for (w = 0; w < s->nw; w++)
        if (strcmp(name, s->wheel[w]) == 0) {
            in->active[w] = 1;
            return RF_OK;
        }
    return RF_EINVAL;
}
