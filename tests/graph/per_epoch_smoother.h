// The per-epoch formulation of the smoother: one position block at every epoch boundary and fix time, one odometry
// residual per piece. It is the test oracle for Smooth() on small problems (it costs ~1 kB of Ceres bookkeeping per
// epoch, docs/smoother.md "Collapsing the epochs"); its 1-σ comes from ceres::Covariance instead of the collapsed
// selected inversion. It runs the smoother's own stages (graph/internal/passes.h) with its own layout.
#pragma once

#include <vector>

#include "core/types.h"
#include "graph/smoother_options.h"
#include "graph/smoother_result.h"

namespace reckon::smoother_test {

/// Same inputs, initialisation, noise model and outputs as Smooth(); only the layout of the problem differs.
/// Marginalising the interior positions of this problem gives Smooth()'s segment residuals exactly, so both reach the
/// same optimum up to the solver's convergence tolerance.
SmootherResult SmoothPerEpoch(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                              const SmootherOptions& options, const SpeedModel* prior);

}  // namespace reckon::smoother_test
