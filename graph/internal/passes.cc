// The weighting passes (graph/internal/passes.h).
#include "graph/internal/passes.h"

#include <algorithm>

#include "graph/internal/fix_blocks.h"
#include "graph/internal/noise_scale.h"
#include "graph/internal/outlier_tests.h"
#include "graph/internal/solution.h"

namespace reckon::graph_internal {

PassState StartPasses(const Preparation& prep) {
  const std::size_t k = prep.used.size();
  PassState pass;
  pass.rejected.assign(k, false);
  pass.innovations.assign(k, 0.0);
  pass.weights.assign(k, 0.0);
  pass.noise_scale = prep.noise_scale;
  pass.shape = AcrossTrackShape{prep.across_track_scale, prep.across_track_source, prep.across_track_fitted};
  pass.weighting = WeightingModel{prep.init.m_mps_per_g, prep.init.c_mps, pass.noise_scale, pass.shape.scale};
  return pass;
}

void PrepareNextPass(const SmootherContext& ctx, const FixNodeView& view, PassState* pass) {
  const SmootherOptions& options = ctx.options;
  if (options.reject_outliers) {
    const std::vector<bool> flags = OutlierFlags(ctx.prep, pass->innovations, pass->rejected, options);
    const std::vector<double> own = OwnBlockInnovations(ctx, view, pass->weights);
    const WeightingModel bridge_model{pass->state.m(), pass->state.c_mps,
                                      std::min(pass->noise_scale, ctx.prep.redundancy_noise_scale_cap),
                                      pass->shape.scale};
    const std::vector<double> bridge = BridgeClosures(ctx, pass->state, bridge_model, pass->rejected, flags);
    // Where the shape is refitted on the fixes kept, those left out stay out (docs/smoother.md, "Refitted between
    // passes"): judged again under a shape fitted without them, an outlier was readmitted and followed.
    const bool refitted = pass->shape.fitted && options.refit_across_track_scale;
    const std::vector<bool> kept_out = refitted ? pass->rejected : std::vector<bool>(pass->rejected.size(), false);
    pass->rejected = RejectOutliers(flags, own, bridge, kept_out, options);
  }
  // The error's shape, where the closures set it, from the fixes this pass kept (graph/internal/noise_scale.h).
  pass->shape = RefitAcrossTrackScale(ctx, pass->rejected, pass->shape);
  pass->noise_scale =
      UpdateNoiseScale(pass->noise_scale, pass->innovations, pass->rejected, ctx.prep.fix_times_s, options);
}

void RunPasses(const SmootherContext& ctx, Formulation* formulation, PassState* pass, SmootherSummary* summary) {
  const SmootherOptions& options = ctx.options;
  const std::size_t k = ctx.prep.used.size();
  for (int p = 0; p < options.weight_passes; ++p) {
    // The noise model at the latest speed model, with the variance factor found at the start or refined since.
    pass->weighting =
        WeightingModel{pass->state.m(), pass->state.c_mps, pass->noise_scale, pass->shape.scale};
    pass->spec = ProblemSpec{};
    formulation->AddLinks(pass->weighting, p, &pass->spec);
    AddObservations(ctx, pass->fix_nodes, pass->rejected, &pass->spec);
    const bool screening = p + 1 < options.weight_passes;
    // Built once: solved, then evaluated at the solution for the fixes' covariances.
    CeresProblem built;
    ceres::Problem& problem = built.problem;
    BuildCeresProblem(pass->spec, &pass->state, &built);
    const ceres::Solver::Summary cs = SolveBuiltProblem(&problem, options, screening);
    summary->noise_scale = pass->noise_scale;
    summary->across_track_scale = pass->shape.scale;
    summary->across_track_source = pass->shape.source;
    RecordSolverPass(cs, p, summary);

    FixNodeView view;
    for (std::size_t i = 0; i < k; ++i) {
      const double* node = &pass->state.positions[2 * pass->fix_nodes[i]];
      view.position.emplace_back(node[0], node[1]);
    }
    const bool have_covariances = formulation->FixCovariances(pass->spec, &pass->state, &problem, &view);
    pass->weights = FixBlockWeights(ctx.prep, pass->spec, view.position);
    if (!have_covariances) continue;
    pass->innovations = FixInnovations(ctx, pass->spec, view, pass->weights);
    if (p + 1 < options.weight_passes) PrepareNextPass(ctx, view, pass);
  }
}

}  // namespace reckon::graph_internal
