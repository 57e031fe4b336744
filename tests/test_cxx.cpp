// The public interface from C++: the umbrella header compiles as C++11 with
// every warning an error, its C functions link, and rf_complex is
// std::complex<double> carrying the same values the library computes.
#include "ridefrf/ridefrf.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <type_traits>
#include <vector>

#include "check.h"

typedef std::complex<double> cd;

static_assert(std::is_same<rf_complex, cd>::value, "rf_complex is std::complex<double> in C++");
static_assert(sizeof(rf_complex) == 2 * sizeof(double), "rf_complex is two doubles");

// Body displacement per road of the quarter car, written out here from the
// two equations of motion (not the library's formula):
//   ms s² zs = (cs s + ks)(zu − zs)
//   mu s² zu = (cs s + ks)(zs − zu) + (ct s + kt)(zr − zu)
static cd body_per_road(double ms, double mu, double ks, double cs, double kt, double ct,
                        double f_hz)
{
    const cd s(0.0, 2.0 * 3.14159265358979323846 * f_hz);
    const cd zsusp = cs * s + ks, ztire = ct * s + kt;
    // zs from the first equation: zs = zsusp zu / (ms s² + zsusp); put into the second
    const cd a = zsusp / (ms * s * s + zsusp);
    const cd zu = ztire / (mu * s * s + zsusp + ztire - zsusp * a);
    return a * zu;
}

int main()
{
    const char text[] =
        "model = quarter\n"
        "ms = 329\nmu = 31\nks = 23622\ncs = 2000\nkt = 212108\nct = 207\n";
    rf_model m;
    char err[256];
    CHECK(rf_model_parse(text, std::strlen(text), "c++", &m, err, sizeof err) == RF_OK);

    rf_system sys;
    CHECK(rf_system_assemble(&m, &sys) == RF_OK);
    rf_output out;
    rf_input in;
    CHECK(rf_system_output_find(&sys, "zs", &out) == RF_OK);
    CHECK(rf_system_input(&sys, "road", 0.0, &in) == RF_OK);

    rf_frf *w = rf_frf_alloc(&sys);
    CHECK(w != nullptr);
    if (!w) return check_summary();
    const double freqs[] = {0.1, 1.28, 5.0, 13.89, 40.0};
    for (double f : freqs) {
        rf_complex h;
        CHECK(rf_frf_eval(w, &in, &out, 1, f, &h) == RF_OK);
        const cd want = body_per_road(329, 31, 23622, 2000, 212108, 207, f);
        CHECK_CLOSE(std::abs(h - want), 0.0, 1e-12 * std::abs(want), 0.0);
        const rf_closed c = rf_closed_quarter(&m, f);   // a struct of rf_complex by value
        CHECK_CLOSE(std::abs(c.ts - want), 0.0, 1e-12 * std::abs(want), 0.0);
    }

    // Arrays of rf_complex across the boundary: the batch path fills nf values.
    std::vector<rf_complex> hb(5);
    std::vector<rf_status> st(5);
    CHECK(rf_frf_batch_eval(w, &in, &out, 1, freqs, 5, hb.data(), st.data()) == RF_OK);
    for (size_t i = 0; i < 5; i++)
        CHECK_CLOSE(std::abs(hb[i] - body_per_road(329, 31, 23622, 2000, 212108, 207, freqs[i])),
                    0.0, 1e-12 * std::abs(hb[i]), 0.0);
    rf_frf_free(w);

    // rf_complex by value in both directions: a damper on a rigid mount is
    // the damper itself; on a mount of stiffness kb the series combination.
    const cd d(1000.0, 2500.0);
    const cd mount = rf_describing_mount(d, 1e5);
    CHECK_CLOSE(std::abs(mount - d * 1e5 / (d + 1e5)), 0.0, 1e-9, 0.0);

    CHECK(std::strcmp(rf_strerror(RF_OK), "") != 0);
    return check_summary();
}
