/* Test helper: deterministic Gaussian noise (splitmix64 and Box-Muller).
 * The includer sets the starting state with NOISE_SEED. */
#ifndef RIDEFRF_TEST_NOISE_H
#define RIDEFRF_TEST_NOISE_H

#include <math.h>
#include <stdint.h>

#ifndef NOISE_SEED
#error "define NOISE_SEED before including noise.h"
#endif
#define PI 3.14159265358979323846

static uint64_t rng_s = NOISE_SEED;
static double unif(void)
{
    uint64_t z = (rng_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}
static double gauss(void) { return sqrt(-2 * log(unif())) * cos(2 * PI * unif()); }

#endif
