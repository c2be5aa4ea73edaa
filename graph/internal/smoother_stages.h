// The stages both smoother formulations share: input checks, choosing the fixes, the initial guess, the priors and
// fix observations, the per-epoch recovery and the result. graph/smoother.cc (collapsed) and
// graph/internal/per_epoch_smoother.cc (the oracle) differ only in how they lay out the nodes and links.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/types.h"
#include "graph/internal/chain_marginals.h"
#include "graph/internal/initialiser.h"
#include "graph/internal/odometry.h"
#include "graph/smoother_options.h"
#include "graph/internal/smoother_problem.h"
#include "graph/smoother_result.h"

namespace reckon::graph_internal {

/// Throws InputError (naming the epoch or fix, what is wrong and what to do) for unusable input or options.
void CheckSmootherInput(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                        const SmootherOptions& options, const SpeedModel* prior);

/// Per-axis 1-σ a fix is weighted with: h_acc/√2 (h_acc is the radial DRMS 1-σ), or the missing-value default,
/// floored. Metres.
double FixSigma(const LocalFix& fix, const SmootherOptions& options);

/// The fixes inside the epochs' span, the initial guess and the priors.
struct Preparation {
  std::vector<std::size_t> used;  ///< Indices into fixes, increasing time.
  std::vector<double> fix_times_s;
  std::size_t outside = 0;
  InitialGuess init;
  SpeedModel reference;  ///< The prior, or the defaults when self-calibrating.
  bool self_calibrated = false;
  double log_m_mean = 0.0, log_m_sigma = 1.0, c_mean = 0.0, c_sigma = 1.0;
  double noise_scale = 1.0;      ///< The odometry's variance factor, from the closures at the initial guess.
  double typical_vedba_g = 0.0;  ///< Median VeDBA of the moving epochs (a one-sided prior keeps its speed >= 0).
};
Preparation Prepare(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                    const SmootherOptions& options, const SpeedModel* prior, int num_threads);

/// Copies what the preparation found (sizes, initialiser) into a run's summary; both formulations report it.
void SummarizePreparation(const Preparation& prep, std::size_t epochs, SmootherSummary* summary);

/// The error correlation between used fixes k − 1 and k, exp(−Δt/fix_error_correlation_s) (0 for k = 0, with
/// correlate_fix_errors off, or below 10⁻³).
double FixErrorCorrelation(const Preparation& prep, std::size_t k, const SmootherOptions& options);

/// Adds fix, speed, course, bias-walk and prior residuals; fix k (of prep.used) sits on node fix_nodes[k] and owns
/// bias block k. A rejected fix adds no fix, speed or course residual.
void AddObservations(const Preparation& prep, const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                     const SmootherOptions& options, const std::vector<std::size_t>& fix_nodes,
                     const std::vector<bool>& rejected, ProblemSpec* spec);

/// The solution as seen at the fixes (index k = the k-th used fix, prep.used[k]): the position of each fix node, its
/// 2×2 posterior covariance, and its cross-covariance with the next two fix nodes (position blocks).
struct FixNodeView {
  std::vector<Eigen::Vector2d> position;
  std::vector<Eigen::Matrix2d> covariance;
  std::vector<Eigen::Matrix2d> cross_next;   ///< Cov(node k, node k + 1); one fewer than the fixes.
  std::vector<Eigen::Matrix2d> cross_next2;  ///< Cov(node k, node k + 2); two fewer than the fixes.
};

/// A conservative version of FixInnovations for rejecting fixes: only the fix's own plain information
/// (weight/σ²) is taken out of its node's posterior, as if its error were independent; where it is correlated with
/// its neighbours' their blocks still carry part of it, so the prediction leans towards the fix and a fix whose
/// error its neighbours share is less readily called an outlier (about 3× less at 1 fix per 5 s). Identical to
/// FixInnovations for independent errors.
std::vector<double> OwnBlockInnovations(const Preparation& prep, const std::vector<LocalFix>& fixes,
                                        const SmootherOptions& options, const FixNodeView& view,
                                        const std::vector<double>& weights);

/// The robust loss's weight on each used fix's residual block as Ceres sees it (the pair-whitened residual when the
/// fix's error is correlated with the previous fix's), at fix-node positions `position`; 0 for a fix not in spec
/// (rejected). Index k = the k-th used fix.
std::vector<double> FixBlockWeights(const Preparation& prep, const ProblemSpec& spec,
                                    const std::vector<Eigen::Vector2d>& position);

/// Leave-one-out innovation of every used fix, σ units (a χ with 2 degrees of freedom for a clean fix). The fix's
/// residual blocks are taken out of the joint posterior of its node and its neighbours' (Gaussian, at the solution,
/// with the weights the other blocks carry), and where its error is correlated with its neighbours' their run is
/// bridged (the AR(1) correlation across it is the product of the two). What remains predicts the fix: the node's
/// position plus the error that the neighbouring fixes' errors imply for it (the AR(1) bridge); the fix against that
/// prediction, normalised by the prediction's covariance plus the fix's own error variance given its neighbours'.
/// With independent errors this is the fix against the position the rest of the problem predicts, normalised by
/// that prediction's covariance plus σ². A rejected fix (not in spec) has nothing to take out: it is predicted from
/// its node's posterior and, through the AR(1) bridge, from the errors of its neighbours that are in the problem
/// (correlations from FixErrorCorrelation), with σ² times the bridge's conditional variance.
std::vector<double> FixInnovations(const Preparation& prep, const std::vector<LocalFix>& fixes,
                                   const SmootherOptions& options, const ProblemSpec& spec, const FixNodeView& view,
                                   const std::vector<double>& weights);

/// The output times: every epoch boundary (starts, and the end of an epoch that no epoch follows at once).
std::vector<double> EpochBoundaryTimes(const std::vector<Epoch>& epochs);

/// Conditional mean (and, with marginals, 1-σ) of the position at every time in times_s, given the collapsed
/// state (one node and bias per fix). segments: the odometry between consecutive fixes at the final weighting.
void RecoverPositions(const std::vector<Epoch>& epochs, const std::vector<double>& fix_times_s,
                      const ProblemState& state, const std::vector<OdometrySums>& segments,
                      const WeightingModel& weighting, const SmootherOptions& options, const ChainMarginals* marginals,
                      const std::vector<double>& times_s, int num_threads, std::vector<TrackPoint>* points);

/// The odometry's variance factor f: the median over segments of eᵀ·(f·Q + R)⁻¹·e equals 2·ln 2 (the median of χ²
/// with 2 degrees of freedom), e = R(−b)·(F_{k+1} − F_k) − (m·A + c·B) the segment's closure against its fixes, Q its
/// odometry covariance at scale 1 (segments_unscaled), R the two fixes' variances. Evaluated at the initial guess
/// (one constant bias, 4 parameters fitted to the 2·n closure coordinates, hence a factor 2n/(2n − 4)): the per-fix
/// biases of a solution would absorb part of each closure and bias f low. Clamped to the options' bounds; 1 when
/// estimate_noise_scale is off or there are fewer than 5 segments.
double EstimateNoiseScale(const Preparation& prep, const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                          const std::vector<OdometrySums>& segments_unscaled, const std::vector<double>& bias_rad,
                          double m, double c);

/// The variance factor refined from a solution: f·median(z²)/(2·ln 2) over the fixes not rejected, z their
/// leave-one-out innovations (which, unlike raw closures, account for the bias walk and every parameter's
/// uncertainty). Kept as f with fewer than 5 such fixes or estimate_noise_scale off; clamped to the bounds.
double UpdateNoiseScale(double f, const std::vector<double>& innovations, const std::vector<bool>& rejected,
                        const std::vector<double>& fix_times_s, const SmootherOptions& options);

/// The outliers: fixes whose leave-one-out innovation exceeds options.outlier_threshold_sigma and that no neighbour
/// sharing their error in the problem (both in it, `rejected` being the pass's rejections, and
/// FixErrorCorrelation > 0) beats in innovation (a tie goes to the earlier fix). This is a local maximum: of a
/// burst of bad fixes the worst is flagged, and the next once the worst is rejected (RejectOutliers).
std::vector<bool> OutlierFlags(const Preparation& prep, const std::vector<double>& innovations,
                               const std::vector<bool>& rejected, const SmootherOptions& options);

/// The redundancy behind a rejection: for every used fix with a fix in the problem on each side (the nearest not
/// `rejected`), the closure of dead reckoning between those two neighbours, skipping the fix, against their own
/// positions, σ units (eᵀ(Q + R)⁻¹e with e = R(−b_a)·(F_c − F_a) − (m·A + c·B) over [t_a, t_c], Q the odometry
/// covariance at noise_scale, R the two fixes' variances); NaN for the first and last fix, or where no neighbour
/// is left on a side, and for every fix that is not one of `candidates` (the work is two segments' epochs a fix).
/// Small: the neighbours agree through DR, so a fix that disagrees with both is the fault.
std::vector<double> BridgeClosures(const Preparation& prep, const std::vector<Epoch>& epochs,
                                   const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                                   const ProblemState& state, double noise_scale, const std::vector<bool>& rejected,
                                   const std::vector<bool>& candidates);

/// The outliers to leave out of the next pass: those `flags` (OutlierFlags) whose OwnBlockInnovations also exceeds the
/// threshold (the two agree at sparse fixes; at dense, correlated fixes only a gross outlier is rejected, because
/// a good fix wrongly rejected where dead reckoning erred costs far more than a kept multipath fix, which the robust
/// loss on its whitened block already down-weights: docs/smoother.md, "Outliers among correlated fixes") and whose
/// neighbours agree with each other (BridgeClosures within the threshold: with few fixes and dead reckoning tens of
/// metres off, a fix that disagrees with DR is usually DR's fault, and a fix at the ends has only one side to be
/// judged by); none when that would be more than half of them (then the odometry, not the fixes, is what is wrong)
/// or with fewer than 5.
std::vector<bool> RejectOutliers(const std::vector<bool>& flags, const std::vector<double>& own_block,
                                 const std::vector<double>& bridge, const SmootherOptions& options);

/// Between passes: the fixes to leave out of the next one (RejectOutliers, when options.reject_outliers) and the
/// refined variance factor (UpdateNoiseScale), from this pass's solution and innovations.
void PrepareNextPass(const Preparation& prep, const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                     const SmootherOptions& options, const ProblemState& state, const FixNodeView& view,
                     const std::vector<double>& weights, const std::vector<double>& innovations,
                     std::vector<bool>* rejected, double* noise_scale);

/// Fills the per-fix verdicts, the bias series and the speed model of result from the solution.
void FillSolution(const Preparation& prep, const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                  const std::vector<std::size_t>& fix_nodes, const ProblemState& state,
                  const std::vector<double>& innovations, const std::vector<double>& weights,
                  const std::vector<bool>& rejected,
                  const std::vector<double>& bias_sigma_rad, const Eigen::Matrix2d* speed_cov, SmootherResult* result);

/// Adds one Ceres solve (pass 0, 1, ...) to the summary: the first pass's initial cost, the last final cost,
/// iterations, termination, and Ceres' names for its linear solver and sparse library.
void RecordSolverPass(const ceres::Solver::Summary& s, int pass, SmootherSummary* out);

}  // namespace reckon::graph_internal
