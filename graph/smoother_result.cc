// SmootherSummary::BriefReport (graph/smoother_result.h).
#include "graph/smoother_result.h"

#include <cstdio>

namespace reckon {

std::string SmootherSummary::BriefReport() const {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "smoother (%s, %s/%s): %zu epochs, %zu fixes (%zu outliers, %zu outside), %d passes, %d iterations, "
                "odometry variance x%.3g, cost %.6g -> %.6g, %s; %.3f s (prepare %.3f, solve %.3f, uncertainty %.3f, "
                "recover %.3f)",
                formulation.c_str(), linear_solver.c_str(), sparse_backend.c_str(), epochs, fixes_used, outliers,
                fixes_outside, passes, iterations, noise_scale, initial_cost, final_cost,
                converged ? "converged" : "NOT converged", time_total_s, time_prepare_s, time_solve_s,
                time_uncertainty_s, time_recover_s);
  return buf;
}

}  // namespace reckon
