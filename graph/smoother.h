// The least-squares path smoother: dead-reckoning odometry, GPS fixes, the speed model and the heading bias of one
// deployment estimated jointly (Ceres, SPARSE_NORMAL_CHOLESKY on SuiteSparse). docs/smoother.md has the derivation.
#pragma once

#include <string>
#include <vector>

#include "core/types.h"
#include "graph/noise_calibration.h"
#include "graph/smoother_options.h"
#include "graph/smoother_result.h"
#include "graph/vedba_curve.h"

namespace reckon {

/// Smooths one deployment with the collapsed formulation (one parameter block per fix; docs/smoother.md,
/// "Collapsing the epochs").
///
/// epochs: 2 s epochs sorted by time, non-overlapping (gaps allowed); heading_rad magnetic, clockwise from north.
/// An epoch with a NaN VeDBA or heading is treated as a gap (counted in summary.epochs_without_odometry).
/// fixes: local east/north metres, strictly increasing times, h_acc_m 1-σ per axis (NaN = unknown); fixes outside
/// the epochs' span are ignored and counted. prior: a training fit of v = m·VeDBA + c (paper, Methods) used as a
/// prior on m and c; nullptr = self-calibration from the fixes alone (needs ≥ 2 fixes).
/// Returns the track at every epoch boundary (sigma_m = sqrt(σ_east² + σ_north²), the DRMS: a circle of radius
/// 2·sigma_m holds 95–98 % of a 2-D Gaussian), m and c with 1-σ, the bias at every fix, the per-fix residuals and
/// outlier flags, and a summary. Throws InputError for unusable input or options. Results are identical for every
/// options.num_threads.
SmootherResult Smooth(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                      const SmootherOptions& options, const SpeedModel* prior /* nullptr = self-calibrate */);
/// As above, with the epochs given up: where nothing in the smoother reads them after its recovery (the shape's
/// choice does not run again on them), the recovery gives their pages back as it passes them, so that a year's
/// epochs and its track are never resident whole together (docs/performance.md, "The smoother's epochs given up").
/// The result is the same, bit for bit; epochs is left empty.
SmootherResult Smooth(std::vector<Epoch>&& epochs, const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                      const SpeedModel* prior);

/// The smoother's training fit: its speed model self-calibrated on a training deployment with dense fixes (its
/// whole 1 Hz GPS), i.e. m and c fitted to the displacement between fixes, as the smoother uses them. The paper's
/// fit (core/speed_model.h FitSpeedModel) regresses the 2 s GPS speed on VeDBA instead, and that line is biased:
/// the GPS speed is a magnitude, so its noise adds in quadrature and lifts slow and resting epochs (c too high, m
/// too low), and noise in VeDBA flattens the slope further (regression dilution). A wide prior shrugs this off, but
/// it pulls a deployment with only one to three segments (2–4 fixes per hour) off course. Displacements carry the
/// GPS noise as zero-mean vectors, so the module's speed at the fixes is not used here (options.use_fix_speed is
/// overridden). Returns m, c with r2 = NaN and n = the epochs used; throws InputError (naming `context`) when the
/// smoother cannot run on the training data or does not converge.
SpeedModel TrainSpeedModelByDisplacement(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                                         const SmootherOptions& options, const std::string& context);

/// What a training deployment with dense GPS teaches the smoother about one individual.
struct SmootherTraining {
  SpeedModel speed_model;   ///< TrainSpeedModelByDisplacement's fit.
  NoiseScaleCurve noise;    ///< The DR noise level against span on the same data (MeasureNoiseScale).
  /// The speed model's VeDBA scale bent to this individual's gaits (FitVedbaCurve), identity where the line
  /// predicts as well. speed_model, noise and the spreads are all measured on that scale.
  VedbaCurveFit curve;
  /// How much the speed model itself varies within the individual: the same fit on each half of the trial,
  /// |log m₁ − log m₂|/√2 and |c₁ − c₂|/√2 (the 1-σ of one half's fit about their mean, one degree of freedom).
  /// NaN where a half is too short to fit (fewer than kMinFixesPerHalf fixes) or does not converge.
  double m_sigma_log = kNaN;
  double c_sigma_mps = kNaN;
};

/// Floor on a prior width taken from split-half spreads (log m, and c in m/s): one degree of freedom can come out
/// near zero by chance, and a zero width would pin the speed model.
inline constexpr double kMinSpeedModelSpread = 0.01;

/// Fewest dense fixes in each half of a training trial for the split-half spread of the speed model.
inline constexpr std::size_t kMinFixesPerHalf = 300;

/// What a training deployment gives a trained smoother's options, for a deployment with fixes about
/// `fix_spacing_s` apart: the speed curve, the DR noise level measured at that span where the deployment's own
/// closures are too few (`fallback_noise_scale`), and the prior widths on log m and c from the split-half spread,
/// floored at kMinSpeedModelSpread (left as they are where the spread is NaN). The one place both `run --train-on`
/// and `compare` turn a training into options.
void ApplyTraining(const SmootherTraining& training, double fix_spacing_s, SmootherOptions* options);

/// The speed curve (FitVedbaCurve, on the heading bias of a first solve with the plain line), then on its scale
/// TrainSpeedModelByDisplacement, the DR noise level measured on the same dense fixes with that speed model and the
/// heading bias the same solve found (graph/noise_calibration.h), and the split-half spread of the speed model.
/// Throws InputError as the former.
SmootherTraining TrainSmoother(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                               const SmootherOptions& options, const std::string& context);

}  // namespace reckon
