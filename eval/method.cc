#include "eval/method.h"

#include <algorithm>
#include <utility>

#include "baselines/dcdr.h"
#include "baselines/dead_reckoning.h"
#include "baselines/gps_alone.h"
#include "core/choice.h"

namespace reckon {

const std::vector<Method>& AllMethods() {
  static const std::vector<Method> methods = {Method::kGps, Method::kDr, Method::kDcdr, Method::kSmoother};
  return methods;
}

std::string ToString(Method method) {
  switch (method) {
    case Method::kGps: return "gps";
    case Method::kDr: return "dr";
    case Method::kDcdr: return "dcdr";
    case Method::kSmoother: return "smoother";
  }
  return "?";
}

bool ParseMethod(const std::string& text, Method* method) {
  return ParseChoice(text, {Method::kGps, Method::kDr, Method::kDcdr, Method::kSmoother}, method);
}

std::string ToString(SmootherPriorFit fit) {
  return fit == SmootherPriorFit::kDisplacement ? "displacement" : "regression";
}

bool ParseSmootherPriorFit(const std::string& text, SmootherPriorFit* fit) {
  return ParseChoice(text, {SmootherPriorFit::kDisplacement, SmootherPriorFit::kRegression}, fit);
}

namespace {

// RunMethod on a deployment kept (const&) or given up (&&): the forwarding hands DR, DCDR and the smoother the
// epochs' overload that matches, so that only a deployment given up has its epochs' pages given back.
template <typename Deployment>
Track RunMethodOn(Method method, Deployment&& p, const std::vector<LocalFix>& fixes, const SpeedModel* model,
                  const SmootherOptions& smoother_options, SmootherResult* smoother_out) {
  // The run's thread count: above 1 a second thread faults the tracks' pages in ahead (core/pages.h).
  const unsigned threads = static_cast<unsigned>(std::max(1, smoother_options.num_threads));
  switch (method) {
    case Method::kGps: return GpsAlone(fixes);
    case Method::kDr: return DeadReckon(std::forward<Deployment>(p).epochs, *model, fixes.front(), nullptr, threads);
    case Method::kDcdr: {
      DcdrSummary summary;
      return Dcdr(std::forward<Deployment>(p).epochs, *model, fixes, &summary, p.id, threads);
    }
    case Method::kSmoother: break;
  }
  SmootherResult r = Smooth(std::forward<Deployment>(p).epochs, fixes, smoother_options, model);
  Track t = std::move(r.track);  // Moved, not copied: a year's track is 0.5 GB.
  r.track.points.clear();
  if (smoother_out) *smoother_out = std::move(r);
  return t;
}

}  // namespace

Track RunMethod(Method method, const PreparedDeployment& p, const std::vector<LocalFix>& fixes,
                const SpeedModel* model, const SmootherOptions& smoother_options, SmootherResult* smoother_out) {
  return RunMethodOn(method, p, fixes, model, smoother_options, smoother_out);
}

Track RunMethod(Method method, PreparedDeployment&& p, const std::vector<LocalFix>& fixes, const SpeedModel* model,
                const SmootherOptions& smoother_options, SmootherResult* smoother_out) {
  return RunMethodOn(method, std::move(p), fixes, model, smoother_options, smoother_out);
}

}  // namespace reckon
