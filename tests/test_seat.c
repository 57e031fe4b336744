/* Tests for comfort where people sit (doc/interface.md §7.4): the seat DOF
 * (src/vehicle/system.c), body points, rotational We axes, vtv and track
 * coherence (src/ride/comfort.c).
 * References: a rigid cushion (seat = the body point below it); the point
 * at the CG = rms_acc; the symmetric/antisymmetric split of a symmetric car
 * (heave² ∝ (1 + √C)/2, roll² ∝ (1 − √C)); C → 1 continuity with the
 * one-road path; ISO 2631-1 Table 1 factors; the seat mode of a seat on a
 * rigid body, √(k/m)/2π; the lever rule for static loads. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "ridefrf/comfort.h"
#include "ridefrf/frf.h"
#include "ridefrf/modal.h"
#include "ridefrf/model.h"
#include "ridefrf/road.h"
#include "check.h"
#include "vehicle.h"

#define PI 3.14159265358979323846

static int load(const char *path, rf_model *m)
{
    char err[256];
    if (rf_model_load(path, m, err, sizeof err) != RF_OK) {
        fprintf(stderr, "%s\n", err);
        return 0;
    }
    return 1;
}

static void add_seat(rf_model *m, double sm, double sk, double sc, double x, double y)
{
    set_key(m, RF_K_SEAT_M, sm);
    set_key(m, RF_K_SEAT_K, sk);
    set_key(m, RF_K_SEAT_C, sc);
    if (m->kind != RF_QUARTER) set_key(m, RF_K_SEAT_X, x);
    if (m->kind == RF_FULL) set_key(m, RF_K_SEAT_Y, y);
}

static rf_status eval(const rf_model *m, const rf_comfort_options *o, const rf_road *r,
                      double v, rf_comfort_result *res)
{
    rf_system s;
    rf_comfort *w;
    rf_status st;
    if (rf_system_assemble(m, &s) != RF_OK) return RF_EINVAL;
    w = rf_comfort_alloc_opts(&s, o);
    if (!w) return RF_ENOMEM;
    st = rf_comfort_eval(w, r, v, 0, res);
    rf_comfort_free(w);
    return st;
}

/* The model keys, validation and the assembled seat. */
static void test_model(void)
{
    rf_model m;
    rf_system s;
    char err[256];
    static const char quarter[] = "model = quarter\nms = 329\nmu = 31\nks = 23622\n"
                                  "cs = 2000\nkt = 212108\n";
    char text[512];
    snprintf(text, sizeof text, "%sseat_m = 75\nseat_k = 48000\n", quarter);
    CHECK(rf_model_parse(text, strlen(text), "q.car", &m, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "q.car") && strstr(err, "seat_c"));
    snprintf(text, sizeof text, "%sseat_c = 900\n", quarter);
    CHECK(rf_model_parse(text, strlen(text), "q.car", &m, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "seat_m"));
    snprintf(text, sizeof text, "%sseat_x = 0.3\n", quarter);   /* not a quarter key */
    CHECK(rf_model_parse(text, strlen(text), "q.car", &m, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "q.car:7") && strstr(err, "seat_x"));
    snprintf(text, sizeof text, "%sseat_m = 75\nseat_k = 0\nseat_c = 900\n", quarter);
    CHECK(rf_model_parse(text, strlen(text), "q.car", &m, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "seat_k") && strstr(err, "> 0"));
    snprintf(text, sizeof text, "%sseat_m = 75\nseat_k = 48000\nseat_c = 900\n", quarter);
    CHECK(rf_model_parse(text, strlen(text), "q.car", &m, err, sizeof err) == RF_OK);
    CHECK(rf_model_has_seat(&m));
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    CHECK(s.n == 3 && s.nw == 1 && s.nbody == 1 && s.nseat == 1);
    CHECK(strcmp(s.dof[2], "seat") == 0);
    CHECK(rf_system_output_count(&s) == 9);
    {
        rf_output o;
        CHECK(rf_system_output_find(&s, "seat_acc", &o) == RF_OK && o.deriv == 2);
        CHECK(rf_system_output_find(&s, "seat_travel", &o) == RF_OK);
        CHECK(o.ck[2] == 1.0 && o.ck[0] == -1.0 && o.ck[1] == 0.0);
    }
    /* static load: the seat's weight is on the one corner */
    CHECK_CLOSE(s.static_load[0], (329 + 31 + 75) * 9.80665, 0, 1e-15);

    /* full car: the lever rule, front share (b + x)/(a+b), left 1/2 + y/t */
    CHECK(load("examples/sedan_full.car", &m));
    add_seat(&m, 80, 60000, 1200, 0.4, 0.35);
    CHECK(rf_model_validate(&m, NULL, err, sizeof err) == RF_OK);
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    CHECK(s.n == 8 && s.nbody == 3);
    {
        double l = 2.7, sum = 0;
        int i;
        CHECK_CLOSE(s.static_load[0],
                    (1350 * 1.5 / (2 * l) + 45 + 80 * (1.5 + 0.4) / l * (0.5 + 0.35 / 1.55)) *
                        9.80665, 0, 1e-12);
        for (i = 0; i < 4; i++) sum += s.static_load[i];
        CHECK_CLOSE(sum, (1350 + 2 * 45 + 2 * 40 + 80) * 9.80665, 0, 1e-12);
    }
}

/* A seat on a body held still by a very heavy body: its mode is √(k/m)/2π
 * with ζ = c/(2√(km)). */
static void test_seat_mode(void)
{
    rf_model m = quarter_car(1e7, 31, 23622, 2000, 212108, 0);
    rf_system s;
    rf_mode md[RF_MAX_MODE];
    size_t nm = 0, i;
    int found = 0;
    double k = 48000, sm = 75, c = 900, fn = sqrt(k / sm) / (2 * PI);
    add_seat(&m, sm, k, c, 0, 0);
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    CHECK(rf_modal_analyze(&s, 0, md, &nm) == RF_OK);
    for (i = 0; i < nm; i++)
        if (fabs(md[i].fn_hz - fn) < 0.01 * fn) {
            found = 1;
            CHECK_CLOSE(md[i].fn_hz, fn, 0, 1e-5);
            CHECK_CLOSE(md[i].zeta, c / (2 * sqrt(k * sm)), 0, 1e-5);
        }
    CHECK(found);
}

/* A rigid cushion: the seat moves with the body point below it. */
static void test_rigid_cushion(void)
{
    static const char *const files[] = {"examples/rmit_quarter.car", "examples/hatchback_half.car",
                                        "examples/sedan_full.car"};
    rf_road iso = {RF_ROAD_ISO8608, 0, 0, 2, NULL, NULL};
    rf_road sine = {RF_ROAD_SINE, 0.01, 7.3, 0, NULL, NULL};
    size_t i;
    for (i = 0; i < 3; i++) {
        rf_model m;
        rf_comfort_options o;
        rf_comfort_result r, rs;
        /* cushion mode ~ 11 kHz: the seat follows the body point to a
         * relative (ω/ω_seat)² = ω²m/k, 5e-5 at 80 Hz */
        const double sm = 80, sk = 4e11, tol_iso = pow(2 * PI * 80, 2) * sm / sk,
                     tol_sine = 2 * pow(2 * PI * 23.85 / 7.3, 2) * sm / sk;
        CHECK(load(files[i], &m));
        add_seat(&m, sm, sk, 2e5, 0.45, 0.35);
        rf_comfort_options_init(&o);
        if (m.kind != RF_QUARTER) {
            o.at = 1;
            o.at_x_m = 0.45;
            o.at_y_m = m.kind == RF_FULL ? 0.35 : 0;
        }
        CHECK(eval(&m, &o, &iso, 23.85, &r) == RF_OK);
        CHECK(r.has_seat && r.has_point == (m.kind != RF_QUARTER));
        if (m.kind == RF_QUARTER) {   /* the body point is zs */
            CHECK_CLOSE(r.seat_rms_acc, r.rms_acc, 0, tol_iso);
            CHECK_CLOSE(r.seat_rms_acc_wk, r.rms_acc_wk, 0, tol_iso);
        } else {
            CHECK_CLOSE(r.seat_rms_acc, r.point_rms_acc, 0, tol_iso);
            CHECK_CLOSE(r.seat_rms_acc_wk, r.point_rms_acc_wk, 0, tol_iso);
            CHECK(r.seat_iso2631 == r.point_iso2631);
            CHECK_CLOSE(r.vtv * r.vtv,
                        r.seat_rms_acc_wk * r.seat_rms_acc_wk +
                            pow(0.4 * r.rms_pitch_acc_we, 2) + pow(0.63 * r.rms_roll_acc_we, 2),
                        0, 1e-14);
        }
        CHECK(r.seat_rms_travel < 1e-6 * r.seat_rms_acc);
        CHECK(eval(&m, &o, &sine, 23.85, &rs) == RF_OK);
        CHECK_CLOSE(rs.seat_rms_acc, m.kind == RF_QUARTER ? rs.rms_acc : rs.point_rms_acc, 0,
                    tol_sine);
    }
}

/* --at 0,0 is the CG; a point ahead of the CG adds pitch: for a sine road
 * |z + x·pitch| from rf_frf_eval's z_acc and pitch_acc. */
static void test_point(void)
{
    rf_model m;
    rf_system s;
    rf_comfort_options o;
    rf_comfort_result r;
    rf_road iso = {RF_ROAD_ISO8608, 0, 0, 3, NULL, NULL};
    rf_road sine = {RF_ROAD_SINE, 0.0237, 6.1, 0, NULL, NULL};
    const char *files[] = {"examples/hatchback_half.car", "examples/sedan_full.car"};
    size_t i;
    for (i = 0; i < 2; i++) {
        CHECK(load(files[i], &m));
        rf_comfort_options_init(&o);
        o.at = 1;
        CHECK(eval(&m, &o, &iso, 17.3, &r) == RF_OK);
        CHECK(r.point_rms_acc == r.rms_acc && r.point_rms_acc_wk == r.rms_acc_wk);
        CHECK(r.vtv >= r.rms_acc_wk && r.has_rotation);
        o.at_x_m = 1.1;
        o.at_y_m = i == 1 ? 0.4 : 0;
        CHECK(eval(&m, &o, &sine, 17.3, &r) == RF_OK);
        {
            rf_frf *w;
            rf_input in;
            rf_output outs[3];
            double complex h[3];
            double f = 17.3 / 6.1;
            CHECK(rf_system_assemble(&m, &s) == RF_OK);
            w = rf_frf_alloc(&s);
            CHECK(rf_system_input(&s, "road", 17.3, &in) == RF_OK);
            CHECK(rf_system_output_find(&s, "z_acc", &outs[0]) == RF_OK);
            CHECK(rf_system_output_find(&s, "pitch_acc", &outs[1]) == RF_OK);
            CHECK(rf_system_output_find(&s, i ? "roll_acc" : "pitch_acc", &outs[2]) == RF_OK);
            rf_frf_eval(w, &in, outs, 3, f, h);
            CHECK_CLOSE(r.point_rms_acc,
                        cabs(h[0] + 1.1 * h[1] + (i ? 0.4 * h[2] : 0)) * 0.0237 / sqrt(2.0),
                        0, 1e-12);
            rf_frf_free(w);
        }
    }
    /* no point on a quarter car, no y on a half car, no NaN */
    CHECK(load("examples/rmit_quarter.car", &m));
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    rf_comfort_options_init(&o);
    o.at = 1;
    CHECK(rf_comfort_alloc_opts(&s, &o) == NULL);
    CHECK(load("examples/hatchback_half.car", &m));
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    o.at_y_m = 0.2;
    CHECK(rf_comfort_alloc_opts(&s, &o) == NULL);
    o.at_y_m = 0;
    o.at_x_m = NAN;
    CHECK(rf_comfort_alloc_opts(&s, &o) == NULL);
    rf_comfort_options_init(&o);
    o.track_coherence = 0.5;   /* one track */
    CHECK(rf_comfort_alloc_opts(&s, &o) == NULL);
}

/* Symmetric full car (the sedan is symmetric left-right): heave and pitch
 * see the symmetric part of the tracks, (u_l + u_r)/2 with PSD G(1 + √C)/2;
 * roll the antisymmetric part, PSD G(1 − √C)/2. */
static void test_coherence(void)
{
    rf_model m;
    rf_comfort_options o;
    rf_comfort_result r1, r0, rq, rn;
    rf_road iso = {RF_ROAD_ISO8608, 0, 0, 2, NULL, NULL};
    double v = 21.7;
    CHECK(load("examples/sedan_full.car", &m));
    rf_comfort_options_init(&o);
    CHECK(eval(&m, &o, &iso, v, &r1) == RF_OK);
    CHECK(r1.rms_roll_acc_we == 0 && r1.rms_roll_acc == 0);   /* identical: no roll */
    o.track_coherence = 0;
    CHECK(eval(&m, &o, &iso, v, &r0) == RF_OK);
    CHECK(r0.rms_roll_acc_we > 0.1 * r0.rms_pitch_acc_we);     /* independent: it rolls */
    CHECK_CLOSE(r0.rms_acc * r0.rms_acc, 0.5 * r1.rms_acc * r1.rms_acc, 0, 1e-4);
    CHECK_CLOSE(r0.rms_acc_wk * r0.rms_acc_wk, 0.5 * r1.rms_acc_wk * r1.rms_acc_wk, 0, 1e-4);
    CHECK_CLOSE(r0.rms_pitch_acc_we * r0.rms_pitch_acc_we,
                0.5 * r1.rms_pitch_acc_we * r1.rms_pitch_acc_we, 0, 1e-4);
    o.track_coherence = 0.25;   /* √C = 0.5 */
    CHECK(eval(&m, &o, &iso, v, &rq) == RF_OK);
    CHECK_CLOSE(rq.rms_acc * rq.rms_acc, 0.75 * r1.rms_acc * r1.rms_acc, 0, 1e-4);
    CHECK_CLOSE(rq.rms_roll_acc_we * rq.rms_roll_acc_we,
                0.5 * r0.rms_roll_acc_we * r0.rms_roll_acc_we, 0, 1e-4);
    /* the two-track path tends to the one-road path */
    o.track_coherence = 1 - 1e-12;
    CHECK(eval(&m, &o, &iso, v, &rn) == RF_OK);
    CHECK_CLOSE(rn.rms_acc, r1.rms_acc, 0, 1e-6);
    CHECK_CLOSE(rn.rms_travel, r1.rms_travel, 0, 1e-6);
    CHECK_CLOSE(rn.rms_tire_force_ratio, r1.rms_tire_force_ratio, 0, 1e-6);
    CHECK_CLOSE(rn.rms_pitch_acc_we, r1.rms_pitch_acc_we, 0, 1e-6);
    CHECK(rn.rms_roll_acc_we < 1e-5 * r0.rms_roll_acc_we);
    o.track_coherence = 1.5;
    {
        rf_system s;
        CHECK(rf_system_assemble(&m, &s) == RF_OK);
        CHECK(rf_comfort_alloc_opts(&s, &o) == NULL);
        o.track_coherence = -0.1;
        CHECK(rf_comfort_alloc_opts(&s, &o) == NULL);
        o.track_coherence = NAN;
        CHECK(rf_comfort_alloc_opts(&s, &o) == NULL);
    }
}

static void test_table1(void)
{
    /* ISO 2631-1:1997 Table 1, comfort, seated, seat surface: rx 0.63, ry 0.4 */
    CHECK_CLOSE(RF_COMFORT_K_ROLL, 0.63, 0, 1e-3);
    CHECK_CLOSE(RF_COMFORT_K_PITCH, 0.40, 0, 1e-3);
}

/* A model without a seat keeps its outputs: the output list is unchanged. */
static void test_no_seat(void)
{
    rf_model m;
    rf_system s;
    CHECK(load("examples/sedan_full.car", &m));
    CHECK(!rf_model_has_seat(&m));
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    CHECK(s.n == 7 && s.nseat == 0 && rf_system_output_count(&s) == 22);
}

/* The batch engine keeps its wheel-block structure with the seat as one
 * more 1-DOF block and agrees with the dense path (frf.h: 1e-12). */
static void test_batch(void)
{
    static const char *const files[] = {"examples/rmit_quarter.car", "examples/hatchback_half.car",
                                        "examples/sedan_full.car"};
    size_t i, j, k, fb;
    for (i = 0; i < 3; i++) {
        rf_model m;
        rf_system s;
        rf_frf *w;
        rf_input in;
        rf_output outs[RF_MAX_OUTPUT];
        double f[97];
        static double complex hb[97 * RF_MAX_OUTPUT], hd[RF_MAX_OUTPUT];
        size_t nout;
        CHECK(load(files[i], &m));
        add_seat(&m, 78.5, 52000, 1100, 0.41, 0.33);
        CHECK(rf_system_assemble(&m, &s) == RF_OK);
        w = rf_frf_alloc(&s);
        CHECK(w != NULL);
        if (!w) continue;
        CHECK(rf_frf_batch_order(w) == s.nbody);   /* structured, not dense */
        nout = rf_system_output_count(&s);
        for (j = 0; j < nout; j++) rf_system_output(&s, j, &outs[j]);
        CHECK(rf_system_input(&s, "road", 19.7, &in) == RF_OK);
        for (k = 0; k < 97; k++) f[k] = 0.3 * pow(1.07, (double)k);
        CHECK(rf_frf_batch_eval(w, &in, outs, nout, f, 97, hb, NULL) == RF_OK);
        fb = rf_frf_batch_fallbacks(w);
        for (k = 0; k < 97; k++) {
            rf_frf_eval(w, &in, outs, nout, f[k], hd);
            for (j = 0; j < nout; j++) {
                CHECK_CLOSE(creal(hb[k * nout + j]), creal(hd[j]), 1e-12 * cabs(hd[j]), 1e-12);
                CHECK_CLOSE(cimag(hb[k * nout + j]), cimag(hd[j]), 1e-12 * cabs(hd[j]), 1e-12);
            }
        }
        CHECK(fb < 97);
        {   /* force on the seat */
            rf_input fs;
            CHECK(rf_system_input(&s, "force:seat", 0, &fs) == RF_OK);
            CHECK(rf_frf_batch_eval(w, &fs, outs, nout, f, 97, hb, NULL) == RF_OK);
            for (k = 0; k < 97; k += 8) {
                rf_frf_eval(w, &fs, outs, nout, f[k], hd);
                for (j = 0; j < nout; j++)
                    CHECK_CLOSE(cabs(hb[k * nout + j] - hd[j]), 0, 1e-12 * cabs(hd[j]) + 1e-300, 0);
            }
        }
        rf_frf_free(w);
    }
}

int main(void)
{
    test_batch();
    test_model();
    test_seat_mode();
    test_rigid_cushion();
    test_point();
    test_coherence();
    test_table1();
    test_no_seat();
    return check_summary();
}
