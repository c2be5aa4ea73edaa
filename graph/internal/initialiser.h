// A start for the smoother from the data alone, in closed form, that cannot be the mirror solution.
//
// Between fixes k and k+1 the displacement is D_k ≈ R(b)·(m·A_k + c·B_k) (graph/internal/odometry.h). With α = m·cos b,
// β = m·sin b, γ = c·cos b, δ = c·sin b this is LINEAR in (α, β, γ, δ): one weighted least-squares solve gives scale
// and rotation together (a Procrustes fit with the scale free). Then b = atan2(β, α) and m = hypot(α, β) > 0 by
// construction: the mirror (m < 0, b + π) is the same (α, β), so it is never produced. c and m are then refitted
// with b held. Outlying segments (a bad fix spoils the two segments around it) are down-weighted by iteratively
// reweighted least squares with a Cauchy weight.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/types.h"
#include "graph/internal/odometry.h"

namespace reckon::graph_internal {

struct InitialGuess {
  double m_mps_per_g = 0.0;
  double c_mps = 0.0;
  double bias_rad = 0.0;               ///< In (−π, π].
  bool fallback = false;               ///< The closed form was unusable; m, c came from the prior or defaults.
  std::string note;                    ///< What happened, for the summary.
  std::vector<double> segment_weight;  ///< Robust weight of each segment at the end, 1 = inlier.
};

/// displacements_m[k] = fix_{k+1} − fix_k (east, north); segments[k] its collapsed odometry; sigma2_m2[k] the variance
/// per axis of displacements_m[k] from the fixes alone. fallback_model is used if the data cannot give m > 0 (the
/// prior, or the options' defaults).
/// typical_vedba_g: the median VeDBA of the moving epochs. A fit whose speed there is not positive (m·VeDBA + c ≤ 0)
/// moves the animal backwards most of the time: the mirror reached through c when VeDBA hardly varies (then A ∥ B
/// and z1 = m·e^{ib} carries no information); it is refused for the fallback.
InitialGuess InitialiseFromSegments(const std::vector<OdometrySums>& segments,
                                    const std::vector<Eigen::Vector2d>& displacements_m,
                                    const std::vector<double>& sigma2_m2, const SpeedModel& fallback_model,
                                    double typical_vedba_g);

}  // namespace reckon::graph_internal
