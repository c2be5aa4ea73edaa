// SmootherSummary::BriefReport and ShapeChoiceLine (graph/smoother_result.h).
#include "graph/smoother_result.h"

#include <cmath>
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

std::string SmootherSummary::ShapeChoiceLine() const {
  if (shape_folds == 0) return shape_choice;
  std::string line = shape_choice + " (" + std::to_string(shape_folds) + " held-out fixes:";
  const char* sep = " ";
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(shape_held_out_rms_m[c])) continue;
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%s%s %.2f m", sep, kShapeCandidateNames[c], shape_held_out_rms_m[c]);
    line += buf;
    sep = ", ";
  }
  line += " RMS)";
  if (sigma_scale != 1.0) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "; the track's 1-sigma x %.3g to match their errors", sigma_scale);
    line += buf;
  }
  return line;
}

std::string SmootherSummary::SpeedChoiceLine() const {
  if (!std::isfinite(speed_held_out_rms_m[0]) || !std::isfinite(speed_held_out_rms_m[1])) return speed_choice;
  char buf[128];
  std::snprintf(buf, sizeof(buf), " (held-out RMS: %s %.2f m, %s %.2f m)", kSpeedCandidateNames[0],
                speed_held_out_rms_m[0], kSpeedCandidateNames[1], speed_held_out_rms_m[1]);
  return speed_choice + buf;
}

}  // namespace reckon
