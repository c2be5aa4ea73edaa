// Problem preparation, the first stage of both formulations: the input checked, the fixes inside the epochs' span
// chosen, the closed-form initial guess, the priors on the speed model and the odometry's variance factor at the
// initial guess.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/types.h"
#include "graph/internal/initialiser.h"
#include "graph/internal/odometry.h"
#include "graph/smoother_options.h"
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
  /// The redundancy test's variance factor is at most this (NoiseScales::redundancy_cap); infinite: no cap.
  double redundancy_noise_scale_cap = std::numeric_limits<double>::infinity();
  std::string noise_source = "no closure: the fallback level";  ///< NoiseScales::source.
  bool noise_from_short_closures = false;                         ///< NoiseScales::from_short_closures.
  /// The across-track variance factor every stage after the preparation uses (SmootherOptions::
  /// across_track_scale, estimated from the closures at the initial guess: EstimateAcrossTrackScale).
  double across_track_scale = 1.0;
  std::string across_track_source = "configured";  ///< AcrossTrackShape::source.
  bool across_track_fitted = false;                 ///< AcrossTrackShape::fitted.
  /// Where the shape was fitted (across_track_fitted), the segments it was fitted to, for its refits between passes:
  /// collapsed at the initial guess, unscaled, with the across-track term at the configured factor and off. Empty
  /// elsewhere.
  std::vector<OdometrySums> shape_full_segments, shape_along_segments;
  double typical_vedba_g = 0.0;  ///< Median VeDBA of the moving epochs (a one-sided prior keeps its speed >= 0).
};

/// Checks the input (CheckSmootherInput) and prepares the problem both formulations solve. prior: nullptr =
/// self-calibration. num_threads: for collapsing the odometry (the result does not depend on it).
Preparation PrepareProblem(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                           const SmootherOptions& options, const SpeedModel* prior, int num_threads);

/// Copies what the preparation found (sizes, initialiser) into a run's summary; both formulations report it.
void SummarizePreparation(const Preparation& prep, std::size_t epochs, SmootherSummary* summary);

}  // namespace reckon::graph_internal
