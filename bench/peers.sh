#!/bin/sh
# The 7x4 full-car FRF (every DOF response to every wheel input) over 1e5
# log-spaced frequencies 0.1-100 Hz, in numpy (batched np.linalg.solve) and
# GNU Octave (a loop of backslash solves), on the matrices that
# `ridefrf` assembles for examples/sedan_full.car. numpy is looked for in
# every python3 on PATH and the usual system ones (the first python3 may be a
# virtualenv's without it); a peer that is not installed is said so. Not run
# in CI; compare with `make bench` (full_mimo 100000), run beside it.
# usage: sh bench/peers.sh [BUILD_DIR]
build=${1:-build}
# one core for every peer, as for ridefrf (no BLAS threads)
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
N=100000

# M, C, K, Kr, Cr of the sedan, printed by a tiny program against the
# library, which then times ridefrf on the same work (rf_frf_batch, every DOF
# for every wheel, the same frequencies, best of 3 passes) for the side by side
cat >"$tmp/dump.c" <<'C'
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "ridefrf/frf.h"
#include "ridefrf/model.h"
#include "ridefrf/system.h"
static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
int main(int argc, char **argv)
{
    enum { CH = 1024 };
    static double f[CH];
    static double complex x[CH * RF_MAX_DOF * RF_MAX_WHEEL];
    rf_model m; rf_system s; rf_frf *w; char err[512]; size_t i, j, n;
    const double *mat[5]; size_t cols[5];
    double best = INFINITY;
    int rep;
    if (argc < 3 || rf_model_load(argv[1], &m, err, sizeof err) || rf_model_validate(&m, argv[1], err, sizeof err) ||
        rf_system_assemble(&m, &s)) { fprintf(stderr, "%s\n", err); return 1; }
    mat[0] = s.m; mat[1] = s.c; mat[2] = s.k; mat[3] = s.kr; mat[4] = s.cr;
    cols[0] = cols[1] = cols[2] = s.n; cols[3] = cols[4] = s.nw;
    for (i = 0; i < 5; i++) { for (j = 0; j < s.n * cols[i]; j++) printf("%.17g ", mat[i][j]); printf("\n"); }
    n = (size_t)atol(argv[2]);
    w = rf_frf_alloc(&s);
    for (rep = 0; rep < 3 && w; rep++) {
        double t = now();
        for (i = 0; i < n; i += CH) {
            size_t c = n - i < CH ? n - i : CH;
            for (j = 0; j < c; j++) f[j] = 0.1 * pow(1000.0, (double)(i + j) / (double)(n - 1));
            rf_frf_batch(w, f, c, x, NULL);
        }
        t = now() - t;
        if (t < best) best = t;
    }
    rf_frf_free(w);
    fprintf(stderr, "peer: ridefrf_batch %zu %.4g freq/s\n", n, (double)n / best);
    return 0;
}
C
${CC:-cc} -std=c11 -O2 -D_POSIX_C_SOURCE=200809L -Iinclude "$tmp/dump.c" "$build/libridefrf.a" -lm -pthread -o "$tmp/dump" &&
    "$tmp/dump" examples/sedan_full.car $N 2>&1 >"$tmp/sys.txt" || { echo "peers: cannot build the dump helper"; exit 1; }

py=""
for c in $(IFS=:; for d in $PATH; do ls "$d"/python3 "$d"/python3.[0-9]* 2>/dev/null; done) \
         /usr/bin/python3 /usr/local/bin/python3; do
    case "$c" in *-config|*m) continue;; esac   # python3.11-config is no interpreter
    [ -x "$c" ] && "$c" -c 'import numpy' 2>/dev/null && { py=$c; break; }
done
if [ -n "$py" ]; then
    echo "# numpy $("$py" -c 'import numpy; print(numpy.__version__)') in $py"
    "$py" - "$tmp/sys.txt" $N <<'PY'
import sys, time, numpy as np
rows = [np.array(l.split(), float) for l in open(sys.argv[1])]
n, nw, N = 7, 4, int(sys.argv[2])
M, C, K = (r.reshape(n, n) for r in rows[:3]); Kr, Cr = (r.reshape(n, nw) for r in rows[3:])
f = 0.1 * 1000.0 ** (np.arange(N) / (N - 1)); w = 2 * np.pi * f
best = 1e9
for _ in range(3):
    t = time.perf_counter()
    A = K[None] - (w**2)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None]
    B = Kr[None] + 1j * w[:, None, None] * Cr[None]
    X = np.linalg.solve(A, B)
    best = min(best, time.perf_counter() - t)
print("peer: numpy_solve %d %.4g freq/s" % (N, N / best))
PY
else
    echo "peer: numpy not found in any python3, skipped"
fi

oct=""
for c in octave-cli octave; do command -v $c >/dev/null 2>&1 && { oct=$c; break; }; done
if [ -n "$oct" ]; then
    echo "# $($oct --version | head -1)"
    $oct --no-gui --quiet --eval "
      r = dlmread('$tmp/sys.txt', ' '); n = 7; nw = 4; N = $N;
      M = reshape(r(1,1:49), n, n)'; C = reshape(r(2,1:49), n, n)'; K = reshape(r(3,1:49), n, n)';
      Kr = reshape(r(4,1:28), nw, n)'; Cr = reshape(r(5,1:28), nw, n)';
      f = 0.1 * 1000 .^ ((0:N-1) / (N - 1)); w = 2 * pi * f; X = zeros(n, nw, N);
      t = inf;
      for rep = 1:3
        tic; for i = 1:N, X(:,:,i) = (K - w(i)^2 * M + 1i * w(i) * C) \ (Kr + 1i * w(i) * Cr); end;
        t = min(t, toc);
      end
      printf('peer: octave_backslash %d %.4g freq/s\n', N, N / t);" 2>&1 |
        grep -v 'ignoring const execution_exception'   # Octave 7.3's noise at exit
else
    echo "peer: octave not installed, skipped"
fi
