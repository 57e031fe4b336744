/* ridefrf — ride comfort and road holding on a road at speed (doc/interface.md §7).
 *
 * The vehicle runs at speed V (m/s) over a road (road.h). Half and full cars
 * take the input "road": one road under every wheel, the rear axle
 * delayed by (a+b)/V; the full car's left and right tracks are identical
 * (fully coherent). With H(f) the response of an output to that road:
 *
 *   sine road, amplitude A, wavelength L: steady state at f = V/L,
 *       RMS = |H(f)| · A / √2                 (no band limit applies)
 *   ISO 8608 class, temporal one-sided PSD Gd(f) = Gd(n0)·n0²·V / f²:
 *       RMS² = ∫ |H(f)|² Gd(f) df  over  RF_COMFORT_F_LO_HZ .. RF_COMFORT_F_HI_HZ
 *              (0.5 .. 80 Hz)
 *   Wk-weighted body acceleration: the same with |Wk(f)|·|H(f)|
 *   (ISO 2631-1:1997 Annex A, rf_weighting_gain).
 *
 * The outputs used (doc/interface.md §3): body acceleration at the CG (zs_acc for
 * the quarter car, z_acc for half/full), suspension travel and dynamic tire
 * force at the first corner (quarter: travel, tire_force; half: travel_f,
 * tire_force_f; full: travel_fl, tire_force_fl), and, as an extension, the
 * wheel acceleration at that corner (zu_acc, zu_f_acc, zu_fl_acc). The tire
 * force ratio divides by the static load of that corner, rf_system
 * static_load[0] ((ms+mu)·g, ms·b/(a+b)·g + muf·g, ms·b/(2(a+b))·g + muf·g).
 *
 * Integration (ISO roads). Composite Simpson in u = ln f on 2^k equal
 * intervals (points geometrically spaced, both ends exact), all integrals
 * from one pass of rf_frf_eval per point. The number of intervals n is
 * chosen automatically as the smallest power of two, at least
 * RF_COMFORT_N_MIN, such that
 *   - every lightly damped mode (rf_modal_analyze, fn within a factor 2 of
 *     the range) has RF_COMFORT_PTS_PER_PEAK intervals across its half-power
 *     width 2ζ (in ln f), i.e. h ≤ 2ζ / RF_COMFORT_PTS_PER_PEAK;
 *   - the wheelbase-delay ripple of |H|² (period 1/τ in f, τ = (a+b)/V) has
 *     RF_COMFORT_PTS_PER_RIPPLE intervals per period at 80 Hz;
 *   - Simpson on n and on n/2 intervals (the even points of the same pass)
 *     agree within RF_COMFORT_REL_TOL on every RMS² integral; otherwise n
 *     is doubled, up to RF_COMFORT_N_MAX.
 * Since Simpson's error falls as h⁴, doubling n once more changes each RMS
 * by about 1/32 of RF_COMFORT_REL_TOL, i.e. < 1e-5 relative (well within
 * the required 0.1 %); rel_err_est reports the Richardson estimate.
 *
 * Reference: ISO 8608:2016 clause 6; ISO 2631-1:1997 Annex A and C.2.3
 * (comfort reactions); Hegazy and Sharaf (2013) and the ADAMS paper (the
 * 0.04 g / 0.06 g ride bands; doc/references.md). */
#ifndef RIDEFRF_COMFORT_H
#define RIDEFRF_COMFORT_H

#include <stddef.h>
#include "ridefrf/road.h"
#include "ridefrf/status.h"
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_COMFORT_F_LO_HZ 0.5   /* ISO-road RMS integration range, Hz */
#define RF_COMFORT_F_HI_HZ 80.0

/* Ride bands on rms_acc_g (Hegazy and Sharaf 2013; the ADAMS paper): smooth below 0.04 g, medium
 * from 0.04 g up to and including 0.06 g, rough above. */
#define RF_COMFORT_BAND_MEDIUM_G 0.04
#define RF_COMFORT_BAND_ROUGH_G 0.06

/* ISO 2631-1:1997 C.2.3 comfort reactions on the Wk-weighted RMS (m/s²).
 * The standard's ranges overlap (0.5-1, 0.8-1.6, 1.25-2.5, > 2); the
 * interface makes them disjoint at 0.315, 0.63, 1.0, 1.6 and 2.5. Each label
 * holds from its lower limit (inclusive) to the next limit (exclusive):
 * 0.315 exactly is "a little uncomfortable", 2.5 exactly is "extremely
 * uncomfortable". */
#define RF_COMFORT_ISO_LITTLE 0.315
#define RF_COMFORT_ISO_FAIRLY 0.63
#define RF_COMFORT_ISO_UNCOMF 1.0
#define RF_COMFORT_ISO_VERY 1.6
#define RF_COMFORT_ISO_EXTREMELY 2.5

/* Grid control (see the header comment). */
#define RF_COMFORT_N_MIN 512            /* intervals, never fewer (h ≈ 0.0099) */
#define RF_COMFORT_N_MAX (1u << 20)     /* intervals, never more */
#define RF_COMFORT_PTS_PER_PEAK 16.0    /* intervals per half-power width */
#define RF_COMFORT_PTS_PER_RIPPLE 16.0  /* intervals per delay-ripple period */
#define RF_COMFORT_REL_TOL 1e-4         /* |S_n − S_n/2| / S_n on each RMS² */

typedef enum {
    RF_COMFORT_SMOOTH = 0,   /* rms_acc_g < 0.04 */
    RF_COMFORT_MEDIUM,       /* 0.04 <= rms_acc_g <= 0.06 */
    RF_COMFORT_ROUGH,        /* rms_acc_g > 0.06 */
    RF_COMFORT_BAND_UNDEFINED /* rms_acc_g is NaN */
} rf_comfort_band;

typedef enum {
    RF_COMFORT_NOT_UNCOMFORTABLE = 0,   /*         a < 0.315 */
    RF_COMFORT_A_LITTLE_UNCOMFORTABLE,  /* 0.315 <= a < 0.63 */
    RF_COMFORT_FAIRLY_UNCOMFORTABLE,    /* 0.63  <= a < 1.0 */
    RF_COMFORT_UNCOMFORTABLE,           /* 1.0   <= a < 1.6 */
    RF_COMFORT_VERY_UNCOMFORTABLE,      /* 1.6   <= a < 2.5 */
    RF_COMFORT_EXTREMELY_UNCOMFORTABLE, /* 2.5   <= a (inf included) */
    RF_COMFORT_REACTION_UNDEFINED       /* a is NaN */
} rf_comfort_reaction;

/* Band of an RMS acceleration in g, and its interface name ("smooth",
 * "medium", "rough"; "undefined" for RF_COMFORT_BAND_UNDEFINED, "?" out of
 * range). Static strings. */
rf_comfort_band rf_comfort_band_of(double acc_g);
const char *rf_comfort_band_name(rf_comfort_band b);

/* Comfort reaction of a Wk-weighted RMS acceleration (m/s²), and its interface
 * name ("not uncomfortable", ..., "extremely uncomfortable"; "undefined",
 * "?" as above). Static strings. */
rf_comfort_reaction rf_comfort_reaction_of(double awk_mps2);
const char *rf_comfort_reaction_name(rf_comfort_reaction r);

/* ISO 2631-1:1997 Table 1, comfort, seated, seat surface: the multiplying
 * factors of the rotational axes in the vibration total value, m/rad. */
#define RF_COMFORT_K_PITCH 0.4    /* ry */
#define RF_COMFORT_K_ROLL 0.63    /* rx */

/* Where comfort is evaluated besides the CG (doc/interface.md, comfort where people sit). */
typedef struct {
    int at;                    /* 1: also the body point (at_x_m, at_y_m) */
    double at_x_m, at_y_m;     /* m from the CG, x forward, y left */
    /* full car: magnitude-squared coherence of the left and right tracks of
     * a random road, 0..1. Both tracks have the road's PSD G and the
     * real cross-spectrum √C·G (no phase): 1 = identical tracks (the
     * default, doc/interface.md §7), 0 = independent. */
    double track_coherence;
} rf_comfort_options;

/* Defaults: no point, track_coherence 1. */
void rf_comfort_options_init(rf_comfort_options *o);

typedef struct {
    double rms_acc;            /* body vertical acceleration at the CG, m/s² */
    double rms_acc_wk;         /* the same, ISO 2631-1 Wk weighted, m/s² */
    double rms_acc_g;          /* rms_acc / RF_G */
    rf_comfort_band band;      /* on rms_acc_g */
    rf_comfort_reaction iso2631; /* on rms_acc_wk */
    double rms_travel;         /* suspension travel at the first corner, m */
    double rms_tire_force;     /* dynamic tire force at that corner, N */
    double static_load_n;      /* static tire load at that corner, N */
    double rms_tire_force_ratio; /* rms_tire_force / static_load_n */
    double rms_wheel_acc;      /* wheel acceleration at that corner, m/s² */
    double f_excitation_hz;    /* sine: V/L; ISO road: NaN */
    size_t n_intervals;        /* Simpson intervals used (0 for a sine road) */
    double rel_err_est;        /* largest estimated relative error of an RMS
                                  value, |S_n − S_n/2| / (30 S_n); 0 for sine */
    char acc_output[RF_NAME_MAX];      /* "zs_acc" or "z_acc" */
    char travel_output[RF_NAME_MAX];   /* "travel", "travel_f", "travel_fl" */
    char tire_output[RF_NAME_MAX];     /* "tire_force", ... */
    char wheel_acc_output[RF_NAME_MAX];/* "zu_acc", "zu_f_acc", "zu_fl_acc" */
    /* comfort where people sit; each 0 (reactions undefined) when absent */
    int has_point, has_seat, has_rotation;  /* --at; a seat; half/full car */
    double point_rms_acc, point_rms_acc_wk; /* body point, m/s² */
    rf_comfort_reaction point_iso2631;
    double seat_rms_acc, seat_rms_acc_wk;   /* seat, m/s² */
    rf_comfort_reaction seat_iso2631;
    double seat_rms_travel;                 /* seat minus body point below it, m */
    double rms_pitch_acc, rms_roll_acc;     /* rad/s², unweighted */
    double rms_pitch_acc_we, rms_roll_acc_we; /* rad/s², ISO 2631-1 We weighted */
    /* sqrt(A² + (0.4·P)² + (0.63·R)²), A = seat, else point, else CG Wk RMS */
    double vtv;
    double f_lo_hz, f_hi_hz;   /* random roads: the band integrated */
} rf_comfort_result;

typedef struct rf_comfort rf_comfort;

/* Workspace for one system: copies it, allocates the FRF workspace and runs
 * the modal analysis that guides the grid. NULL on allocation failure or an
 * invalid system. Free with rf_comfort_free (NULL is fine). */
rf_comfort *rf_comfort_alloc(const rf_system *s);
void rf_comfort_free(rf_comfort *w);

/* The same with options (NULL: defaults). NULL also when o asks for a point
 * on a quarter car, a y offset on a half car, a non-finite point, or a
 * coherence outside 0..1 or other than 1 on a quarter or half car. */
rf_comfort *rf_comfort_alloc_opts(const rf_system *s, const rf_comfort_options *o);

/* Comfort keys for the road r at speed_mps (> 0, finite).
 * Profile roads (r->spectrum set, spectrum.h): the temporal spectra are
 * G_ab(f) = G_ab(n = f/V)/V of the profile's band-averaged spatial spectra;
 * a full car drives one track on both sides (identical, or with the
 * options' coherence) or two tracks with their measured cross-spectrum; a
 * quarter or half car drives the mean of two tracks, (z_l + z_r)/2, whose
 * PSD is (G_ll + G_rr + 2 Re G_lr)/4 (the half car is the full car's
 * symmetric part). The RMS band is 0.5–80 Hz cut to the profile's usable
 * band times V (f_lo_hz, f_hi_hz report it; RF_EINVAL when empty).
 * Random roads on two tracks (coherence < 1 or two profile tracks): the PSD
 * of an output y = H_l u_l + H_r u_r is
 *     |H_l|² G_ll + |H_r|² G_rr + 2 Re(H_l G_lr conj H_r).
 * The grid is steered by the basic keys (doc/interface.md §7) exactly as before; when the
 * other integrals (seat, point, pitch, roll) have not met
 * RF_COMFORT_REL_TOL on that grid it is refined further for them alone (the
 * basic keys keep the values of the first grid).
 * n_intervals: 0 chooses the grid automatically (header comment); otherwise
 * exactly that many Simpson intervals, a multiple of 4 from 4 to
 * RF_COMFORT_N_MAX (for refinement studies; rel_err_est still compares with
 * n/2). Ignored for a sine road. Allocates nothing.
 * Returns RF_OK;
 *   RF_EINVAL   NULL pointer, a road that is not a valid sine (amp,
 *               wavelength > 0 finite) or ISO class 0..7, a bad speed or a
 *               bad n_intervals (*res untouched);
 *   RF_ENOCONV  automatic grid only: the accuracy target needed more than
 *               RF_COMFORT_N_MAX intervals (a mode with ζ below ~4e-5, or a
 *               speed below ~0.02 m/s on a half/full car); *res holds the
 *               result on RF_COMFORT_N_MAX intervals and its rel_err_est;
 *   RF_EILLCOND / RF_ESINGULAR  a frequency hit an ill-conditioned or
 *               singular solve (undamped resonance); *res is filled, the
 *               affected values may be NaN.
 * Never prints. */
rf_status rf_comfort_eval(rf_comfort *w, const rf_road *r, double speed_mps,
                          size_t n_intervals, rf_comfort_result *res);

/* One-sided PSDs at f_hz of what rf_comfort_eval integrates, on the random
 * road r (ISO 8608 or profile) at speed_mps: the integrands, so that
 * ∫ acc_wk df over f_lo_hz..f_hi_hz is rms_acc_wk², and so on. Keys a
 * workspace does not have (no seat, no --at, roll of a half car) are 0. */
typedef struct {
    double road;              /* the road under the left wheels, m²/Hz (mean
                                 of two tracks for a quarter or half car) */
    double acc, acc_wk;       /* body vertical acceleration at the CG, (m/s²)²/Hz */
    double travel;            /* suspension travel, first corner, m²/Hz */
    double tire_force;        /* dynamic tire force, first corner, N²/Hz */
    double wheel_acc;         /* wheel acceleration, first corner, (m/s²)²/Hz */
    double pitch_acc_we, roll_acc_we; /* We weighted, (rad/s²)²/Hz */
    double point_acc, point_acc_wk;   /* the body point (options' at) */
    double seat_acc, seat_acc_wk;     /* the seat DOF */
} rf_comfort_psd;

/* The PSDs at f_hz, inside the band rf_comfort_eval integrates (0.5-80 Hz,
 * cut to a profile's band times V). RF_EINVAL for NULL, a sine road (a line
 * spectrum), a bad road or speed (as rf_comfort_eval) or f_hz outside the
 * band; otherwise rf_frf_eval's status. Never prints. */
rf_status rf_comfort_psd_at(rf_comfort *w, const rf_road *r, double speed_mps, double f_hz,
                            rf_comfort_psd *p);

#ifdef __cplusplus
}
#endif

#endif
