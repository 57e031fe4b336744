#!/bin/sh
# The 7x4 full-car FRF (every DOF response to every wheel input) over 1e5
# log-spaced frequencies 0.1-100 Hz, in numpy (batched np.linalg.solve) and
# GNU Octave (a vectorised loop of backslash solves), on the matrices that
# `ridefrf` assembles for examples/sedan_full.car. Skips a peer that is not
# installed. Not run in CI; compare with `make bench` (full_mimo 100000).
# usage: sh bench/peers.sh [BUILD_DIR]
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
N=100000

# M, C, K, Kr, Cr of the sedan, printed by a tiny program against the library
cat >"$tmp/dump.c" <<'C'
#include <stdio.h>
#include "ridefrf/model.h"
#include "ridefrf/system.h"
int main(int argc, char **argv)
{
    rf_model m; rf_system s; char err[512]; size_t i, j;
    const double *mat[5]; size_t cols[5];
    if (argc < 2 || rf_model_load(argv[1], &m, err, sizeof err) || rf_model_validate(&m, argv[1], err, sizeof err) ||
        rf_system_assemble(&m, &s)) { fprintf(stderr, "%s\n", err); return 1; }
    mat[0] = s.m; mat[1] = s.c; mat[2] = s.k; mat[3] = s.kr; mat[4] = s.cr;
    cols[0] = cols[1] = cols[2] = s.n; cols[3] = cols[4] = s.nw;
    for (i = 0; i < 5; i++) { for (j = 0; j < s.n * cols[i]; j++) printf("%.17g ", mat[i][j]); printf("\n"); }
    return 0;
}
C
cc -std=c11 -O2 -Iinclude "$tmp/dump.c" "$build/libridefrf.a" -lm -o "$tmp/dump" &&
    "$tmp/dump" examples/sedan_full.car >"$tmp/sys.txt" || { echo "peers: cannot build the dump helper"; exit 1; }

if command -v python3 >/dev/null 2>&1 && python3 -c 'import numpy' 2>/dev/null; then
    python3 - "$tmp/sys.txt" $N <<'PY'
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
    echo "peer: numpy not installed, skipped"
fi

if command -v octave-cli >/dev/null 2>&1; then
    octave-cli --quiet --eval "
      r = dlmread('$tmp/sys.txt', ' '); n = 7; nw = 4; N = $N;
      M = reshape(r(1,1:49), n, n)'; C = reshape(r(2,1:49), n, n)'; K = reshape(r(3,1:49), n, n)';
      Kr = reshape(r(4,1:28), nw, n)'; Cr = reshape(r(5,1:28), nw, n)';
      f = 0.1 * 1000 .^ ((0:N-1) / (N - 1)); w = 2 * pi * f; X = zeros(n, nw, N);
      tic; for i = 1:N, X(:,:,i) = (K - w(i)^2 * M + 1i * w(i) * C) \ (Kr + 1i * w(i) * Cr); end; t = toc;
      printf('peer: octave_backslash %d %.4g freq/s\n', N, N / t);"
else
    echo "peer: octave not installed, skipped"
fi
