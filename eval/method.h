// The one method dispatch: every way of reconstructing a path (GPS alone, dead reckoning, DCDR, the smoother) is
// named by a Method and run by RunMethod, for `run`, `batch` and `compare` alike. A new method is added here.
#pragma once

#include <string>
#include <vector>

#include "core/prep/pipeline.h"
#include "core/types.h"
#include "graph/smoother.h"

namespace reckon {

enum class Method { kGps, kDr, kDcdr, kSmoother };

/// Every method, in the order `batch` reports them.
const std::vector<Method>& AllMethods();
/// "gps", "dr", "dcdr", "smoother": the names of the command line, run records and output files.
std::string ToString(Method method);
/// The Method named `text`; false (and *method untouched) for an unknown name.
bool ParseMethod(const std::string& text, Method* method);

/// How the trained smoother's prior on m, c is fitted on a training deployment.
enum class SmootherPriorFit {
  kDisplacement,  ///< The smoother self-calibrated on the training trial's 1 Hz GPS (TrainSmoother).
  kRegression,    ///< The paper's regression of GPS speed on VeDBA, the line DR and DCDR use.
};
std::string ToString(SmootherPriorFit fit);
bool ParseSmootherPriorFit(const std::string& text, SmootherPriorFit* fit);

/// Runs `method` on the prepared deployment with `fixes` (time order, at least one). DR and DCDR need `model`;
/// the smoother takes it as its prior on m, c (nullptr: self-calibrated); GPS alone ignores it. The smoother's
/// result goes to *smoother_out when given, but for its track, which is the one returned (moved there, so that a
/// year's track is never held twice). The returned track's `method` is left to the caller.
Track RunMethod(Method method, const PreparedDeployment& p, const std::vector<LocalFix>& fixes,
                const SpeedModel* model, const SmootherOptions& smoother_options, SmootherResult* smoother_out);
/// As above, giving p's epochs up to DR, DCDR and the smoother, which hand their pages back as they pass them (the
/// smoother in its recovery) and leave p.epochs empty (the rest of p is untouched). GPS alone runs as above and
/// leaves p whole.
Track RunMethod(Method method, PreparedDeployment&& p, const std::vector<LocalFix>& fixes, const SpeedModel* model,
                const SmootherOptions& smoother_options, SmootherResult* smoother_out);

}  // namespace reckon
