# A half car's chirp record for tests/cli_records.sh, from an independent
# simulator (not the library's): classical RK4, 10 steps per sample, the front
# pad a chirp 0.5-16 Hz in closed form, the rear pad the same delayed (a road
# at speed), uniform sensor noise from an LCG. Model: examples/hatchback_half.car
# with ksr given. Variables: amp (m), delay (s), ksr (N/m), noise (m, rad), seed.
function road(t,  k, e) { if (t < 0) return 0; k = (f1 - f0) / dur; e = t < 0.5 ? t / 0.5 : 1;
    return amp * e * sin(2 * pi * (f0 * t + 0.5 * k * t * t)) }
function der(t, s, d,  uf, ur, ff, fr, i) {
    uf = road(t); ur = road(t - delay)
    ff = ksf * (s[0] + a * s[1] - s[2]) + csf * (s[4] + a * s[5] - s[6])
    fr = ksr * (s[0] - b * s[1] - s[3]) + csr * (s[4] - b * s[5] - s[7])
    for (i = 0; i < 4; i++) d[i] = s[4 + i]
    d[4] = (-ff - fr) / ms; d[5] = (-a * ff + b * fr) / iy
    d[6] = (ff - ktf * (s[2] - uf)) / muf; d[7] = (fr - ktr * (s[3] - ur)) / mur }
function nz() { seed = (seed * 1103515245 + 12345) % 2147483648; return noise * (2 * seed / 2147483648 - 1) }
BEGIN {
    pi = 3.14159265358979; fs = 200; dur = 20; f0 = 0.5; f1 = 16; sub_ = 10; h = 1 / fs / sub_
    ms = 635; iy = 768.35; a = 1.015; b = 1.895; muf = 35.5; mur = 35.5
    ksf = 27000; csf = 2570; csr = 2570; ktf = 268000; ktr = 268000
    for (i = 0; i < 8; i++) s[i] = 0
    print "# half car chirp record (independent RK4), ksr = " ksr
    print "# t zr_f zr_r z pitch zu_f zu_r"
    t = 0
    for (k = 0; k < fs * dur; k++) {
        tk = k / fs
        printf "%.4f %.9g %.9g %.9g %.9g %.9g %.9g\n", tk, road(tk), road(tk - delay),
            s[0] + nz(), s[1] + nz(), s[2] + nz(), s[3] + nz()
        for (n = 0; n < sub_; n++) {
            der(t, s, k1); for (i = 0; i < 8; i++) y[i] = s[i] + 0.5 * h * k1[i]
            der(t + 0.5 * h, y, k2); for (i = 0; i < 8; i++) y[i] = s[i] + 0.5 * h * k2[i]
            der(t + 0.5 * h, y, k3); for (i = 0; i < 8; i++) y[i] = s[i] + h * k3[i]
            der(t + h, y, k4)
            for (i = 0; i < 8; i++) s[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i])
            t += h
        }
    }
}
