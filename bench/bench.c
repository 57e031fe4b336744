/* ridefrf benchmarks (make bench): each engine path against a plain
 * baseline compiled into this binary, a dense complex LU with partial
 * pivoting per frequency, on the same frequencies (log-spaced 0.1-100 Hz).
 * Prints one line per case,
 *     bench: <case> <N> <value> <unit> (<ratio>x baseline)
 * and, for each, the largest difference from the baseline,
 *     check: <case> <N> max_rel_diff <d>
 * (normwise per input for the all-DOF cases, relative per value otherwise).
 * Exits 1 if any difference exceeds 1e-12.
 *
 * usage: bench RIDEFRF_BINARY EXAMPLES_DIR */
#define _DEFAULT_SOURCE   /* wait4 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "ridefrf/closed.h"
#include "ridefrf/fmt.h"
#include "ridefrf/frf.h"
#include "ridefrf/model.h"
#include "ridefrf/system.h"

#define CHUNK 1024      /* frequencies per call: flat memory in N */
#define REPS 3          /* each chunk is timed REPS times and the fastest kept */
#define TOL 1e-12
#define TWO_PI 6.28318530717958647692

static int failed;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---- the baseline: dense LU with partial pivoting, one frequency ----
 * x (n-by-nw row-major) receives every DOF's response to the first nw wheel
 * inputs: nw = s->nw for the all-input cases, 1 for a single input (the
 * first wheel), so that the baseline does the work the engine does. */
static void base_dofs(const rf_system *s, size_t nw, double f_hz, double complex *x)
{
    size_t n = s->n, i, j, k, q;
    double om = TWO_PI * f_hz;
    double complex a[RF_MAX_DOF][RF_MAX_DOF], b[RF_MAX_DOF][RF_MAX_WHEEL];
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++)
            a[i][j] = s->k[i * n + j] - om * om * s->m[i * n + j] + I * (om * s->c[i * n + j]);
        for (q = 0; q < nw; q++) b[i][q] = s->kr[i * s->nw + q] + I * (om * s->cr[i * s->nw + q]);
    }
    for (k = 0; k < n; k++) {
        size_t p = k;
        for (i = k + 1; i < n; i++)
            if (cabs(a[i][k]) > cabs(a[p][k])) p = i;
        if (p != k) {
            for (j = 0; j < n; j++) { double complex t = a[k][j]; a[k][j] = a[p][j]; a[p][j] = t; }
            for (q = 0; q < nw; q++) { double complex t = b[k][q]; b[k][q] = b[p][q]; b[p][q] = t; }
        }
        for (i = k + 1; i < n; i++) {
            double complex l = a[i][k] / a[k][k];
            for (j = k + 1; j < n; j++) a[i][j] -= l * a[k][j];
            for (q = 0; q < nw; q++) b[i][q] -= l * b[k][q];
        }
    }
    for (k = n; k-- > 0;)
        for (q = 0; q < nw; q++) {
            double complex t = b[k][q];
            for (j = k + 1; j < n; j++) t -= a[k][j] * x[j * nw + q];
            x[k * nw + q] = t / a[k][k];
        }
}

static double grid_at(size_t i, size_t n) { return 0.1 * pow(1000.0, (double)i / (double)(n - 1)); }

static void report(const char *name, size_t n, double value, const char *unit, double ratio,
                   double diff)
{
    printf("bench: %s %zu %.4g %s (%.3gx baseline)\n", name, n, value, unit, ratio);
    if (diff >= 0) {
        printf("check: %s %zu max_rel_diff %.2g\n", name, n, diff);
        if (!(diff <= TOL)) failed = 1;
    }
    fflush(stdout);
}

static int load(const char *dir, const char *file, rf_model *m, rf_system *s)
{
    char path[512], err[512];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    if (rf_model_load(path, m, err, sizeof err) != RF_OK ||
        rf_model_validate(m, path, err, sizeof err) != RF_OK ||
        rf_system_assemble(m, s) != RF_OK) {
        fprintf(stderr, "bench: %s\n", err);
        return -1;
    }
    return 0;
}

enum { MIMO, SISO, CLOSED };

/* One case over n frequencies, in chunks: engine and baseline timed chunk
 * by chunk on the same frequencies (each the fastest of REPS runs, which
 * filters out other processes on a shared machine), then compared. */
static void run_case(const char *name, int kind, const rf_model *m, const rf_system *s,
                     size_t n)
{
    static double f[CHUNK];
    static double complex x[CHUNK * RF_MAX_DOF * RF_MAX_WHEEL], xb[CHUNK * RF_MAX_DOF * RF_MAX_WHEEL];
    /* a single input: the baseline solves for that one right-hand side */
    size_t nrhs = kind == SISO ? 1 : s->nw, nc = s->n * nrhs, i0, i, d, q;
    double t_eng = 0, t_base = 0, diff = 0, t0;
    rf_frf *w = rf_frf_alloc(s);
    rf_input in;
    rf_output o;
    rf_system_input(s, s->wheel[0], 0, &in);
    rf_system_output(s, 0, &o);   /* the first DOF: zs or z */
    for (i0 = 0; i0 < n; i0 += CHUNK) {
        size_t cnt = n - i0 < CHUNK ? n - i0 : CHUNK;
        double best_eng = INFINITY, best_base = INFINITY;
        int r;
        for (i = 0; i < cnt; i++) f[i] = grid_at(i0 + i, n);
        for (r = 0; r < REPS; r++) {
            t0 = now();
            if (kind == MIMO) rf_frf_batch(w, f, cnt, x, NULL);
            else if (kind == SISO) rf_frf_batch_eval(w, &in, &o, 1, f, cnt, x, NULL);
            else
                for (i = 0; i < cnt; i++) {
                    rf_closed c = rf_closed_quarter(m, f[i]);
                    x[2 * i] = c.ts;
                    x[2 * i + 1] = c.tu;
                }
            t0 = now() - t0;
            if (t0 < best_eng) best_eng = t0;
        }
        for (r = 0; r < REPS; r++) {
            t0 = now();
            for (i = 0; i < cnt; i++) base_dofs(s, nrhs, f[i], xb + i * nc);
            t0 = now() - t0;
            if (t0 < best_base) best_base = t0;
        }
        t_eng += best_eng;
        t_base += best_base;
        for (i = 0; i < cnt; i++) {
            if (kind == SISO) {
                double e = cabs(x[i] - xb[i * nc]) / cabs(xb[i * nc]);
                if (e > diff || e != e) diff = e;
                continue;
            }
            for (q = 0; q < s->nw; q++) {
                double sc = 0;
                for (d = 0; d < s->n; d++)
                    if (cabs(xb[i * nc + d * s->nw + q]) > sc) sc = cabs(xb[i * nc + d * s->nw + q]);
                for (d = 0; d < s->n; d++) {
                    double e = cabs(x[i * nc + d * s->nw + q] - xb[i * nc + d * s->nw + q]) /
                               (kind == CLOSED ? cabs(xb[i * nc + d * s->nw + q]) : sc);
                    if (e > diff || e != e) diff = e;
                }
            }
        }
    }
    report(name, n, (double)n / t_eng, "freq/s", t_base / t_eng, diff);
    rf_frf_free(w);
}

/* 1e4 damping ratios × 1e3 frequencies on the quarter car: body
 * transmissibility curves, workspace per curve, against the baseline (which
 * solves the same 2-DOF system for the one road input, and keeps the curve;
 * the comparison is outside both timers). */
static void sweep_zeta(const rf_model *base)
{
    enum { NZ = 10000, NFQ = 1000 };
    static double f[NFQ];
    static double complex h[NFQ], xb[NFQ][2];
    size_t i, z;
    double t_eng = 0, t_base = 0, diff = 0, t0;
    for (i = 0; i < NFQ; i++) f[i] = grid_at(i, NFQ);
    for (z = 0; z < NZ; z++) {
        rf_model m = *base;
        rf_system s;
        rf_frf *w;
        rf_input in;
        rf_output o;
        double zeta = 0.05 + 0.95 * (double)z / (NZ - 1);
        m.v[RF_K_CS] = 2 * zeta * sqrt(m.v[RF_K_KS] * m.v[RF_K_MS]);
        t0 = now();
        rf_system_assemble(&m, &s);
        w = rf_frf_alloc(&s);
        rf_system_input(&s, "road", 0, &in);
        rf_system_output(&s, 0, &o);
        rf_frf_batch_eval(w, &in, &o, 1, f, NFQ, h, NULL);
        rf_frf_free(w);
        t_eng += now() - t0;
        t0 = now();
        rf_system_assemble(&m, &s);
        for (i = 0; i < NFQ; i++) base_dofs(&s, 1, f[i], xb[i]);
        t_base += now() - t0;
        for (i = 0; i < NFQ; i++) {
            double e = cabs(h[i] - xb[i][0]) / cabs(xb[i][0]);
            if (e > diff || e != e) diff = e;
        }
    }
    report("sweep_zeta", (size_t)NZ, NZ / t_eng, "curves/s", t_base / t_eng, diff);
}

/* Peak RSS (kB) and wall time of `ridefrf frf --format FORMAT` writing rows
 * to /dev/null. */
static long table_run(const char *bin, const char *model, const char *format, size_t rows,
                      double *secs)
{
    char grid[64];
    struct rusage ru;
    int status;
    double t0 = now();
    pid_t pid;
    snprintf(grid, sizeof grid, "log:0.1:100:%zu", rows);
    pid = fork();
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout)) _exit(127);
        if (strcmp(format, "binary") == 0 && !freopen("/dev/null", "w", stderr)) _exit(127);
        execl(bin, bin, "frf", model, "--input", "fl", "--grid", grid, "--format", format,
              "-j", "1", (char *)NULL);
        _exit(127);
    }
    if (pid < 0 || wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0) {
        fprintf(stderr, "bench: %s frf %s failed\n", bin, model);
        failed = 1;
        return -1;
    }
    *secs = now() - t0;
    return ru.ru_maxrss;
}

/* Wall time of one `ridefrf ...` run (stdout to out, NULL: /dev/null), or
 * a negative value when it fails. */
static double run_to(char *const *args, const char *out)
{
    int status;
    double t0 = now();
    pid_t pid = fork();
    if (pid == 0) {
        if (!freopen(out ? out : "/dev/null", "w", stdout)) _exit(127);
        execv(args[0], args);
        _exit(127);
    }
    if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0) {
        fprintf(stderr, "bench: %s %s failed\n", args[0], args[1]);
        failed = 1;
        return -1;
    }
    return now() - t0;
}

static double diag_run(char *const *args)
{
    return run_to(args, NULL);
}

/* A scratch file under TMPDIR: path filled, opened for writing (NULL and
 * failed set when it cannot be made). */
static FILE *bench_tmp(char *path, size_t n)
{
    const char *tmpdir = getenv("TMPDIR");
    FILE *f;
    int fd;
    snprintf(path, n, "%s/ridefrf-bench-XXXXXX", tmpdir && *tmpdir ? tmpdir : "/tmp");
    if ((fd = mkstemp(path)) < 0 || !(f = fdopen(fd, "w"))) {
        fprintf(stderr, "bench: cannot write %s\n", path);
        failed = 1;
        return NULL;
    }
    return f;
}

/* Line `name`: the record made by `ridefrf rig MODEL --series IN rig_opts`
 * (IN: k/500 s and zr(k) for k < 15000 from road, or a still road of ns
 * samples) diagnosed by `ridefrf diagnose MODEL REC --mode record`
 * (target 30 s); the files under TMPDIR. */
static void diag_rig_record(char *bin, const char *examples, const char *name, size_t ns,
                            double (*road)(double), char **rig_opts, size_t nopt)
{
    char in[512], rec[512], model[512], verb_rig[] = "rig", verb[] = "diagnose",
         series[] = "--series", mode[] = "--mode", mv[] = "record";
    char *rig[16] = {bin, verb_rig, model, series, in}, *diag[] = {bin, verb, model, rec, mode, mv, NULL};
    FILE *f;
    size_t k;
    double t;
    for (k = 0; k < nopt && k < 10; k++) rig[5 + k] = rig_opts[k];
    rig[5 + k] = NULL;
    snprintf(model, sizeof model, "%s/rmit_quarter.car", examples);
    if (!(f = bench_tmp(in, sizeof in))) return;
    fprintf(f, "# t zr\n");
    for (k = 0; k < ns; k++) fprintf(f, "%.6f %.9g\n", (double)k / 500, road ? road((double)k / 500) : 0.0);
    fclose(f);
    if ((f = bench_tmp(rec, sizeof rec))) {
        fclose(f);
        if (run_to(rig, rec) > 0 && (t = diag_run(diag)) > 0) report(name, 1, t, "s", 30.0 / t, -1);
        remove(rec);
    }
    remove(in);
}

/* A 0.5-12.5 Hz chirp of 8 mm, faded in over the first second. */
static double chirp_road(double t)
{
    return 0.008 * (t < 1 ? t : 1) * sin(TWO_PI * (0.5 * t + 0.2 * t * t));
}

/* diagnose_records_nl: a 30 s, 500 Hz chirp record of a quarter car with
 * suspension friction (`ridefrf rig --effect friction_susp:F=150`, 0.5 %
 * noise), the nonlinear search on records; diagnose_drop_quarter: a 10 s,
 * 500 Hz drop of it from 30 mm (`--release 0.03`), friction sought through
 * the rig started at the released state. Targets 30 s. */
static void diag_records_nl(char *bin, const char *examples)
{
    char eff[] = "--effect", effv[] = "friction_susp:F=150", outs[] = "--outputs",
         outv[] = "zs_acc,travel", dropv[] = "zs,zu", noise[] = "--noise", nv[] = "0.005",
         rel[] = "--release", relv[] = "0.03";
    char *chirp[] = {eff, effv, outs, outv, noise, nv};
    char *drop[] = {rel, relv, eff, effv, outs, dropv, noise, nv};
    diag_rig_record(bin, examples, "diagnose_records_nl", 15000, chirp_road, chirp, 6);
    diag_rig_record(bin, examples, "diagnose_drop_quarter", 5000, NULL, drop, 8);
}

/* The diagnosis lines: two 30 s, 500 Hz chirp records and a held-out one of
 * the lab rig (target 30 s), diagnose_records_nl and diagnose_drop_quarter
 * (target 30 s), the half car's drops of tests/data/cases/halfcar_drop (two
 * 6 s, 500 Hz records and a held-out third, friction per axle through the
 * four-poster rig; target 30 s), a compound
 * stepped-sine case (target 60 s) at 1 and at 2 threads, the faster of two
 * runs each, and a full car on a
 * four-poster rig (4 patterns x 30 frequencies x 2 pad amplitudes x 9
 * outputs, less the outputs a symmetric car does not move under a pattern:
 * 1795 rows; target 60 s); the ratio is target / time, so >= 1 meets it.
 * Then the speed-up of 2 threads over 1 on the compound case (target 1.7,
 * the ratio its value over the target). */
static void diag_bench(const char *bin, const char *examples)
{
    char b[512], c1[] = "tests/data/cases/labrig_chirp/model.car",
         r1[] = "tests/data/cases/labrig_chirp/rec_a.ts", r2[] = "tests/data/cases/labrig_chirp/rec_b.ts",
         h[] = "--holdout", r3[] = "tests/data/cases/labrig_chirp/rec_c.ts",
         c2[] = "tests/data/cases/compound_friction_cs/model.car",
         m2[] = "tests/data/cases/compound_friction_cs/measured.tsv", verb[] = "diagnose",
         c3[] = "tests/data/cases/fourposter_ksr/model.car",
         m3[] = "tests/data/cases/fourposter_ksr/measured.tsv", jopt[] = "-j",
         jn[2][2] = {"1", "2"};
    char d1[] = "tests/data/cases/halfcar_drop/model.car",
         d2[] = "tests/data/cases/halfcar_drop/drop_20mm.ts",
         d3[] = "tests/data/cases/halfcar_drop/drop_40mm.ts",
         d4[] = "tests/data/cases/halfcar_drop/drop_30mm.ts";
    char *rec[] = {b, verb, c1, r1, r2, h, r3, NULL}, *fp[] = {b, verb, c3, m3, NULL},
         *drop[] = {b, verb, d1, d2, d3, h, d4, NULL};
    double t, tj[2] = {INFINITY, INFINITY};
    int j, rep;
    snprintf(b, sizeof b, "%s", bin);
    if ((t = diag_run(rec)) > 0) report("diagnose_records", 3, t, "s", 30.0 / t, -1);
    diag_records_nl(b, examples);
    if ((t = diag_run(drop)) > 0) report("diagnose_drop_half", 3, t, "s", 30.0 / t, -1);
    for (j = 0; j < 2; j++) {
        char *cmp[] = {b, verb, c2, m2, jopt, jn[j], NULL};
        for (rep = 0; rep < 2; rep++)
            if ((t = diag_run(cmp)) > 0 && t < tj[j]) tj[j] = t;
        if (isfinite(tj[j]))
            report(j ? "diagnose_compound_j2" : "diagnose_compound_j1", 360, tj[j], "s", 60.0 / tj[j], -1);
    }
    if (isfinite(tj[0]) && isfinite(tj[1]))
        report("diagnose_speedup_j2", 360, tj[0] / tj[1], "x", tj[0] / tj[1] / 1.7, -1);
    if ((t = diag_run(fp)) > 0) report("diagnose_fourposter", 1795, t, "s", 60.0 / t, -1);
}

/* rf_fmt_g against snprintf on table-like numbers; byte-identical too.
 * Timed in chunks of 1e4 numbers, the fastest of REPS per chunk as for the
 * engine. *row_rate: the same numbers through rf_fmt_g_row, 15 a row (a
 * 7-DOF table row: f_hz, then magnitude and phase per output). */
static double fmt_speed(double *ratio, double *row_rate)
{
    enum { NV = 1000000, FCHUNK = 10000, ROW = 15 };
    static double v[NV];
    static char out[ROW * (RF_FMT_G_MAX + 1)];
    char a[64], b[64];
    size_t i, i0, len = 0;
    double t_fmt = 0, t_row = 0, t_printf = 0, t0;
    unsigned long long r = 88172645463325252ull;
    int rep;
    for (i = 0; i < NV; i++) {
        r ^= r << 13; r ^= r >> 7; r ^= r << 17;
        v[i] = exp(-20 + 32 * (double)(r >> 11) / 9007199254740992.0) * (r & 1 ? 1 : -1);
    }
    for (i0 = 0; i0 < NV; i0 += FCHUNK) {
        double best = INFINITY, best_row = INFINITY, best_printf = INFINITY;
        for (rep = 0; rep < REPS; rep++) {
            t0 = now();
            for (i = i0; i < i0 + FCHUNK; i++) len += rf_fmt_g(a, v[i], 12);
            t0 = now() - t0;
            if (t0 < best) best = t0;
            t0 = now();
            for (i = i0; i + ROW <= i0 + FCHUNK; i += ROW)
                len += (size_t)(rf_fmt_g_row(out, v + i, ROW, 12, ' ') - out);
            t0 = now() - t0;
            if (t0 < best_row) best_row = t0;
        }
        t0 = now();
        for (i = i0; i < i0 + FCHUNK; i++) len += (size_t)snprintf(b, sizeof b, "%.12g", v[i]);
        t0 = now() - t0;
        if (t0 < best_printf) best_printf = t0;
        t_fmt += best;
        t_row += best_row * FCHUNK / (FCHUNK / ROW * ROW);
        t_printf += best_printf;
    }
    for (i = 0; i < NV; i += 7) {
        rf_fmt_g(a, v[i], 12);
        snprintf(b, sizeof b, "%.12g", v[i]);
        if (strcmp(a, b)) failed = 1;
    }
    *ratio = t_printf / t_fmt;
    *row_rate = len ? NV / t_row : 0;
    return len ? NV / t_fmt : 0;
}

/* Best of REPS: CPU seconds (user + system of the child) of
 * `ridefrf frf MODEL --input fl --grid log:0.1:100:ROWS --format FORMAT`
 * writing to /dev/null. */
static double table_cpu(const char *bin, const char *model, const char *format, size_t rows)
{
    double best = INFINITY;
    int rep;
    for (rep = 0; rep < REPS; rep++) {
        char grid[64];
        struct rusage ru;
        int status;
        pid_t pid;
        double t;
        snprintf(grid, sizeof grid, "log:0.1:100:%zu", rows);
        pid = fork();
        if (pid == 0) {
            if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(127);
            execl(bin, bin, "frf", model, "--input", "fl", "--grid", grid, "--format", format,
                  "-j", "1", (char *)NULL);
            _exit(127);
        }
        if (pid < 0 || wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) ||
            WEXITSTATUS(status) != 0) {
            fprintf(stderr, "bench: %s frf %s --format %s failed\n", bin, model, format);
            failed = 1;
            return -1;
        }
        t = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
            (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
        if (t < best) best = t;
    }
    return best;
}

int main(int argc, char **argv)
{
    static const size_t ns[3] = {1000, 100000, 1000000};
    rf_model q, h, fm;
    rf_system qs, hs, fs;
    char model[512];
    size_t k;
    if (argc < 3) {
        fprintf(stderr, "usage: bench RIDEFRF_BINARY EXAMPLES_DIR\n");
        return 2;
    }
    if (load(argv[2], "rmit_quarter.car", &q, &qs) || load(argv[2], "hatchback_half.car", &h, &hs) ||
        load(argv[2], "sedan_full.car", &fm, &fs))
        return 2;
    {
        rf_frf *w = rf_frf_alloc(&fs);
        printf("# full car: body block of order %zu after eliminating the wheels\n",
               rf_frf_batch_order(w));
        rf_frf_free(w);
    }
    for (k = 0; k < 3; k++) run_case("quarter_closed", CLOSED, &q, &qs, ns[k]);
    for (k = 0; k < 3; k++) run_case("quarter_mimo", MIMO, &q, &qs, ns[k]);
    for (k = 0; k < 3; k++) run_case("half_mimo", MIMO, &h, &hs, ns[k]);
    for (k = 0; k < 3; k++) run_case("full_mimo", MIMO, &fm, &fs, ns[k]);
    for (k = 0; k < 3; k++) run_case("full_siso", SISO, &fm, &fs, ns[k]);
    sweep_zeta(&q);
    {
        double ratio, row_rate, rate = fmt_speed(&ratio, &row_rate);
        report("fmt_g12", 1000000, rate, "numbers/s", ratio, -1);
        report("fmt_g12_row", 1000000, row_rate, "numbers/s", ratio * row_rate / rate, -1);
    }
    {   /* the 7-DOF table of 1e6 rows against the same rows in binary */
        double tt, tb;
        snprintf(model, sizeof model, "%s/sedan_full.car", argv[2]);
        tt = table_cpu(argv[1], model, "table", 1000000);
        tb = table_cpu(argv[1], model, "binary", 1000000);
        report("table_vs_binary", 1000000, tt / tb, "x_cpu_time", tb / tt, -1);
    }
    {
        double s6 = 0, s7 = 0, b6 = 0, b7 = 0, tc;
        long r6, r7;
        static double f[CHUNK];
        static double complex hh[CHUNK * RF_MAX_DOF];
        rf_frf *w = rf_frf_alloc(&fs);
        rf_input in;
        rf_output o[RF_MAX_DOF];
        size_t i0, i;
        snprintf(model, sizeof model, "%s/sedan_full.car", argv[2]);
        r6 = table_run(argv[1], model, "table", 1000000, &s6);
        r7 = table_run(argv[1], model, "table", 10000000, &s7);
        table_run(argv[1], model, "binary", 1000000, &b6);
        table_run(argv[1], model, "binary", 10000000, &b7);
        report("table_rss", 1000000, (double)r6, "kB", 1.0, -1);
        report("table_rss", 10000000, (double)r7, "kB", (double)r7 / (double)r6, -1);
        /* the table's cost next to computing the same numbers */
        rf_system_input(&fs, "fl", 0, &in);
        for (i = 0; i < fs.n; i++) rf_system_output(&fs, i, &o[i]);
        tc = 0;
        for (i0 = 0; i0 < 1000000; i0 += CHUNK) {
            double best = INFINITY, t0;
            int r;
            for (r = 0; r < REPS; r++) {
                t0 = now();
                for (i = 0; i < CHUNK; i++) f[i] = grid_at(i0 + i, 1000000);
                rf_frf_batch_eval(w, &in, o, fs.n, f, CHUNK, hh, NULL);
                t0 = now() - t0;
                if (t0 < best) best = t0;
            }
            tc += best;
        }
        rf_frf_free(w);
        report("table_rows", 1000000, 1e6 / s6, "rows/s", tc / s6, -1);
        report("table_rows", 10000000, 1e7 / s7, "rows/s", tc * 10 / s7, -1);
        report("binary_rows", 1000000, 1e6 / b6, "rows/s", tc / b6, -1);
        report("binary_rows", 10000000, 1e7 / b7, "rows/s", tc * 10 / b7, -1);
        printf("# writing 1e7 rows costs %.3g times computing them as a table, "
               "%.3g times as --format binary\n", s7 / (tc * 10), b7 / (tc * 10));
    }
    diag_bench(argv[1], argv[2]);
    if (failed) fprintf(stderr, "bench: FAILED (difference above %g or a run failed)\n", TOL);
    return failed;
}
