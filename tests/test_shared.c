/* A program linked against the shared library (build/libridefrf.so, found
 * through its run path; tests/shared.sh checks that it is the shared one):
 * the version it reports and a frequency response it computes. */
#include <complex.h>
#include <math.h>
#include <string.h>
#include "check.h"
#include "ridefrf/ridefrf.h"

int main(void)
{
    const char text[] = "model = quarter\nms = 300\nmu = 40\nks = 20000\ncs = 1500\n"
                        "kt = 180000\nct = 0\n";
    const double f = 2.0, w = 2.0 * 3.14159265358979323846 * f;
    rf_model m;
    rf_system s;
    rf_input in;
    rf_output out;
    rf_frf *fw;
    rf_complex h = 0;
    char err[200];
    CHECK(strcmp(rf_version(), RIDEFRF_VERSION_STRING) == 0);
    CHECK(rf_model_parse(text, sizeof text - 1, "shared", &m, err, sizeof err) == RF_OK);
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    CHECK(rf_system_input(&s, "road", 0.0, &in) == RF_OK);
    CHECK(rf_system_output_find(&s, "zs", &out) == RF_OK);
    fw = rf_frf_alloc(&s);
    CHECK(fw != NULL);
    if (fw) {
        /* zs/zr of the two-mass system, Cramer's rule on the 2x2 written here */
        double complex sj = I * w, zsu = 1500 * sj + 20000, zt = 180000;
        double complex a = 300 * sj * sj + zsu, b = 40 * sj * sj + zsu + zt;
        double complex want = zsu * zt / (a * b - zsu * zsu);
        CHECK(rf_frf_eval(fw, &in, &out, 1, f, &h) == RF_OK);
        CHECK_CLOSE(cabs(h - want), 0.0, 1e-12 * cabs(want), 0.0);
        rf_frf_free(fw);
    }
    return check_summary();
}
