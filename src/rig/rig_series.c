/* ridefrf — the virtual quarter-car rig (rig.h) driven by a record. */
#include <math.h>
#include <string.h>
#include "ridefrf/rig.h"
#include "ridefrf/simulate.h"
#include "rig_impl.h"

static int finite_all(const double *u, size_t n)
{
    size_t k;
    for (k = 0; u && k < n; k++)
        if (!isfinite(u[k])) return 0;
    return 1;
}

rf_status rf_rig_drive(const rf_model *m, const rf_rig_effects *e, const rf_rig_options *opt,
                       const rf_rig_record *rec, double *y, rf_rig_info *info)
{
    rf_rig_options o = opt ? *opt : rf_rig_options_default();
    sim s;
    double x = 0, kt_tan, fmax_hz, nd, dt;
    size_t ns, k, j, q;
    rf_status st;

    if (!rec || !y || !rf_rig_options_ok(&o)) return RF_EINVAL;
    ns = rec->ns;
    dt = rec->dt_s;
    if (ns < 2 || !(isfinite(dt) && dt > 0) || !finite_all(rec->zr, ns) ||
        !finite_all(rec->act, ns) ||
        !(isfinite(rec->zs0) && isfinite(rec->zu0) && isfinite(rec->vs0) && isfinite(rec->vu0)))
        return RF_EINVAL;
    memset(&s, 0, sizeof s);
    if ((st = rf_rig_setup(m, e, &s.r)) != RF_OK) return st;
    s.r.rec = 1;

    /* step: the tire's tangent stiffness at the largest deflection the
     * record can plausibly cause (road travel plus the start offsets) */
    for (k = 0; rec->zr && k < ns; k++) x = fmax(x, fabs(rec->zr[k]));
    x = (x + fabs(rec->zs0) + fabs(rec->zu0)) * RIG_DEFLECTION_MARGIN;
    kt_tan = s.r.kt + 3.0 * fabs(s.r.k3) * x * x;
    if ((st = rf_rig_fmax(&s.r, rf_rig_damper_ceq(&s.r, 0), kt_tan, &fmax_hz)) != RF_OK) return st;
    nd = fmax(1.0, ceil(o.steps_per_mode * fmax_hz * dt - 1e-9));
    if (!(nd * (double)(ns - 1) <= RF_RIG_DRIVE_MAX_STEPS)) return RF_EINVAL;
    s.n = (size_t)nd;
    s.h = dt / nd;

    s.y[0] = s.y[4] = rec->zs0;
    s.y[1] = rec->vs0;
    s.y[2] = rec->zu0;
    s.y[3] = rec->vu0;
    for (k = 0; k < ns; k++) {
        double dy[NS_MAX], lam[NEL], ft, o6[RF_RIG_NOUT];
        rig_in raw, in0;
        /* the inputs over [k, k + 1]: linear between the prefiltered samples */
        s.r.seg_z = rf_sim_drive_sample(rec->zr, k, ns);
        s.r.seg_f = rf_sim_drive_sample(rec->act, k, ns);
        s.r.seg_v = s.r.seg_fv = 0;
        if (k + 1 < ns) {
            s.r.seg_v = (rf_sim_drive_sample(rec->zr, k + 1, ns) - s.r.seg_z) / dt;
            s.r.seg_fv = (rf_sim_drive_sample(rec->act, k + 1, ns) - s.r.seg_f) / dt;
        }
        rf_rig_road_at(&s.r, 0, &in0);
        if (k == 0) rf_rig_init_modes(&s, &in0);
        else rf_rig_resolve(&s, &in0);   /* the road rate jumps at a sample */
        raw.z = rec->zr ? rec->zr[k] : 0.0;
        raw.v = rf_sim_rate(rec->zr, k, ns, dt);
        raw.f = rec->act ? rec->act[k] : 0.0;
        rf_rig_eval(&s.r, &s.md, &raw, s.y, dy, lam, &ft);
        rf_rig_outputs(s.y, dy, ft, o6);
        for (q = 0; q < RF_RIG_NOUT; q++) y[q * ns + k] = o6[q];
        if (o.progress) o.progress(o.progress_ctx, k + 1, ns);
        if (k + 1 == ns) break;
        for (j = 0; j < s.n; j++) {
            double t0 = (double)j * s.h;
            rig_in i0, im, ie;
            rf_rig_road_at(&s.r, t0, &i0);
            rf_rig_road_at(&s.r, t0 + 0.5 * s.h, &im);
            rf_rig_road_at(&s.r, j + 1 == s.n ? dt : t0 + s.h, &ie);
            rf_rig_step(&s, t0, &i0, &im, &ie, NULL, NULL, NULL, NULL);
        }
    }
    if (info) {
        memset(info, 0, sizeof *info);
        info->h_s = s.h;
        info->f_max_hz = fmax_hz;
        info->steps_per_cycle = s.n;
        info->events = s.events;
    }
    return RF_OK;
}
