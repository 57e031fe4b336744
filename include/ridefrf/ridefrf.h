/* ridefrf — the whole public interface in one include, for C and C++
 * (tests/headers.sh checks that every header in include/ridefrf/ is here). */
#ifndef RIDEFRF_RIDEFRF_H
#define RIDEFRF_RIDEFRF_H

#include "ridefrf/closed.h"
#include "ridefrf/comfort.h"
#include "ridefrf/compare.h"
#include "ridefrf/cplx.h"
#include "ridefrf/describing.h"
#include "ridefrf/diagnose.h"
#include "ridefrf/effects.h"
#include "ridefrf/estimate.h"
#include "ridefrf/fft.h"
#include "ridefrf/fmt.h"
#include "ridefrf/frf.h"
#include "ridefrf/grid.h"
#include "ridefrf/json.h"
#include "ridefrf/linalg.h"
#include "ridefrf/measured.h"
#include "ridefrf/modal.h"
#include "ridefrf/model.h"
#include "ridefrf/parallel.h"
#include "ridefrf/profile.h"
#include "ridefrf/records.h"
#include "ridefrf/rig.h"
#include "ridefrf/road.h"
#include "ridefrf/simulate.h"
#include "ridefrf/sines.h"
#include "ridefrf/spectrum.h"
#include "ridefrf/status.h"
#include "ridefrf/sweep.h"
#include "ridefrf/system.h"
#include "ridefrf/text.h"
#include "ridefrf/timeseries.h"
#include "ridefrf/update.h"
#include "ridefrf/weighting.h"

#endif
