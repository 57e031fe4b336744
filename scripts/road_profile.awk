# A synthetic measured road: two wheel tracks of an ISO 8608 road as a
# profile table for `ridefrf comfort --road profile:FILE` (distance and
# elevations in m). Each track is a sum of harmonics (ISO 8608:2016 Annex
# C): the wavenumbers nmin..nmax (cycle/m) are cut into ppd bins per decade,
# [e_k, e_k+1), and bin k holds one harmonic at a random n_k inside it,
#     z(x) = sum_k sqrt(2 Gd(n_k) (e_k+1 - e_k)) cos(2 pi n_k x + phase_k),
#     Gd(n) = Gd(n0) (n / n0)^-2   (n0 = 0.1 cycle/m, waviness 2),
# so that its one-sided PSD is Gd (random n_k: no period, no comb). The
# right track takes a part sqrt(coh(n)) of each left harmonic and an
# independent rest sqrt(1 - coh(n)), so that the tracks' magnitude-squared
# coherence is
#     coh(n) = exp(-n / nc)
# (chosen: near 1 at long wavelengths, 0.51 at n0 with nc = 0.15 cycle/m,
# 0.13 at 0.3 cycle/m, as measured pairs of tracks tend to be). Random
# numbers from a 32-bit linear congruential generator (a = 1664525,
# c = 1013904223, Numerical Recipes), exact in any awk's doubles: the same
# SEED gives the same file from every awk.
#     awk -f scripts/road_profile.awk > examples/road_class_c.txt
# Variables (-v NAME=VALUE, defaults in brackets): gd Gd(n0) in m^3 [256e-6,
# class C], len and dx in m [1640, 0.1], nmin, nmax, nc in cycle/m [0.01,
# 4.9, 0.15], ppd [200], seed [8608]. nmax stays below the Nyquist
# wavenumber 1/(2 dx); ridefrf resolves what its Welch segments allow.
function lcg() { state = (1664525 * state + 1013904223) % 4294967296; return state / 4294967296 }
BEGIN {
    if (gd == "") gd = 256e-6
    if (len == "") len = 1640
    if (dx == "") dx = 0.1
    if (nmin == "") nmin = 0.01
    if (nmax == "") nmax = 4.9
    if (nc == "") nc = 0.15
    if (ppd == "") ppd = 200
    if (seed == "") seed = 8608
    pi = 3.14159265358979323846; n0 = 0.1
    state = seed % 4294967296
    nk = int(ppd * log(nmax / nmin) / log(10) + 0.5)
    for (k = 1; k <= nk; k++) {
        e0 = nmin * 10 ^ ((k - 1) / ppd); e1 = nmin * 10 ^ (k / ppd)
        n = e0 + lcg() * (e1 - e0)
        amp[k] = sqrt(2 * gd * (n / n0) ^ -2 * (e1 - e0))
        w[k] = 2 * pi * n
        pl[k] = 2 * pi * lcg(); pr[k] = 2 * pi * lcg()
        c = exp(-n / nc); a1[k] = sqrt(c); a2[k] = sqrt(1 - c)
    }
    np = int(len / dx + 0.5) + 1
    printf "# synthetic road: two tracks of an ISO 8608 road, Gd(n0) = %g m^3, n0 = 0.1 cycle/m,\n", gd
    printf "# waviness 2; %d harmonics at random wavenumbers in %d bins per decade, %g-%g cycle/m;\n", nk, ppd, nmin, nmax
    printf "# track coherence exp(-n / %g cycle/m); %g m every %g m; random numbers from seed %d\n", nc, len, dx, seed
    printf "# made by: awk -v gd=%g -v len=%g -v dx=%g -v nmin=%g -v nmax=%g -v nc=%g -v ppd=%d -v seed=%d -f scripts/road_profile.awk\n", \
        gd, len, dx, nmin, nmax, nc, ppd, seed
    printf "# distance m, elevation of the left and right tracks m\n"
    printf "# x z_left z_right\n"
    for (i = 0; i < np; i++) {
        x = i * dx; zl = 0; zr = 0
        for (k = 1; k <= nk; k++) {
            cl = cos(w[k] * x + pl[k])
            zl += amp[k] * cl
            zr += amp[k] * (a1[k] * cl + a2[k] * cos(w[k] * x + pr[k]))
        }
        printf "%.1f %.6f %.6f\n", x, zl, zr
    }
}
