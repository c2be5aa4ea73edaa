// Options of the least-squares path smoother (graph/smoother.h): the noise model of dead reckoning and fixes, the
// priors, the robust loss and the solver settings. Every default is explained in docs/smoother.md.
#pragma once

#include <cstddef>
#include <string>

#include "graph/vedba_curve.h"

namespace reckon {

/// Robust loss applied to the whitened fix residuals.
enum class RobustLoss {
  kNone,    ///< Plain least squares: every fix is trusted with its h_acc.
  kHuber,   ///< Quadratic inside the scale, linear outside: bounded influence, convex.
  kCauchy,  ///< log(1 + s/scale²): influence falls off for far outliers, so a 300 m fix is all but ignored.
};

/// The shape's choice by held-out fixes (SmootherOptions::choose_shape_by_held_out_fixes) runs only where at least
/// this many interior fixes were kept: with the 1-3 of a walk with a fix every 2 minutes the choice went by chance
/// (on the choosing walks 0.71 → 0.82 × DCDR there). 6 reached more walks with a fix a minute and traded one case
/// against another (docs/smoother.md, "The shape chosen by held-out fixes").
inline constexpr std::size_t kMinShapeFolds = 8;
/// ... and holds out at most this many of them, evenly spread: each costs one solve per candidate.
inline constexpr std::size_t kMaxShapeFolds = 20;
/// The width of the prior on log m and on c, m/s, with which the speed model's candidate "as given" holds a given
/// model (SmootherOptions::choose_speed_by_held_out_fixes): small enough that m and c stay where they were given,
/// as DR and DCDR take them, and not zero, which the prior's residual cannot divide by.
inline constexpr double kHeldSpeedModelSigma = 1e-3;

/// The smoother's settings. Units are in the names; σ are 1-σ standard deviations.
struct SmootherOptions {
  // --- Dead-reckoning noise model (per 2 s epoch, white between epochs) -----------------------------------------
  /// Speed error floor, m/s: the along-track 1-σ of the speed v = m·VeDBA + c at v = 0. It also sets the
  /// across-track floor, so that a nearly still animal's shuffling is allowed in every direction.
  double speed_sigma_mps = 0.2;
  /// Speed error growing with speed: along-track 1-σ = speed_sigma_mps + speed_sigma_fraction·v (paper Fig. 2A:
  /// residuals widen with speed and the linear model is biased by gait).
  double speed_sigma_fraction = 0.15;
  /// Heading error per epoch, radians 1-σ: across-track 1-σ = v·heading_sigma_rad (paper Fig. 2B).
  double heading_sigma_rad = 0.15;
  /// Correlation time of the speed error, seconds. Speed errors persist over a gait bout (the reckon simulator's
  /// 2 s speed residuals correlate 0.5 at 2 s, 0.35 at 10 s, 0.1 at 40 s), so over a segment they add up faster
  /// than white noise. Each epoch carries the long-run variance of such an error, (σ·dt)²·(1 + 2·τ/dt) along
  /// track; 0 = white.
  double speed_error_correlation_s = 20.0;
  /// The same for the heading error across track, seconds (simulator: correlation 0.23 at 2 s).
  double heading_error_correlation_s = 2.0;
  /// Multiplies the across-track variance of every epoch: the shape of DR's error, across against along. 1 keeps
  /// the model above. Set from the deployment's own closures where estimate_across_track_scale is on and they are
  /// enough (docs/smoother.md, "The error's shape"); the level (estimate_noise_scale) multiplies both directions.
  double across_track_scale = 1.0;
  /// Estimate across_track_scale from the closures between consecutive fixes (a two-parameter robust fit of the
  /// closures' covariance, along and across track), where there are at least 3 of them and fewer than 5 closures of
  /// fix_error_correlation_s or more (a short deployment, or one with few fixes). The configured value is kept
  /// otherwise.
  bool estimate_across_track_scale = true;
  /// Where the shape was estimated, fit it again between passes on the closures between the fixes the pass kept,
  /// with a prior as wide as the shape can physically be (docs/smoother.md, "The error's shape": the first fit's
  /// narrow prior is what keeps an unjudged bad fix from reading as DR's error). Off: the first fit stands.
  bool refit_across_track_scale = true;
  /// Where the shape was fitted and at least kMinShapeFolds interior fixes were kept, choose among the shape
  /// refitted between passes, its first fit alone and the configured shape by the deployment's own fixes: each of
  /// up to kMaxShapeFolds of them (evenly spread) left out in turn, the track of the rest predicts it, and the
  /// candidate with the least RMS error at them is the one run (docs/smoother.md, "The shape chosen by held-out
  /// fixes"). Off: the shape as refit_across_track_scale says.
  bool choose_shape_by_held_out_fixes = true;
  /// Where that choice ran and a speed model was given (the prior of Smooth), judge by the same held-out fixes the
  /// chosen shape with m and c held where they were given (kHeldSpeedModelSigma) against m and c fitted to the
  /// fixes within the prior's widths, and run the better (docs/smoother.md, "The speed model chosen by held-out
  /// fixes"). A displacement fit over spans of many epochs lengthens m by 1/E[cos] of the headings' jitter, which
  /// a model trained on GPS speed does not have; with few fixes nothing else tells which is right. Off: fitted.
  bool choose_speed_by_held_out_fixes = true;
  /// Where that choice ran (and compute_uncertainty is on), scale the track's 1-σ so that it matches the errors
  /// at the held-out fixes: every sigma_m (and ellipse axis) times sqrt(median(e²/sigma_m²)/ln 2) over the chosen
  /// candidate's held-out fixes, e its error there and sigma_m its 1-σ at that time (for a round Gaussian e²/DRMS²
  /// is exponential with median ln 2). The positions do not change (docs/smoother.md, "The 1-σ from held-out
  /// fixes"). Off: the model's 1-σ as it is.
  bool calibrate_sigma_by_held_out_fixes = true;
  /// Stationary epochs (Epoch::stationary) contribute zero displacement with this isotropic 1-σ speed, m/s:
  /// the zero-velocity weight. Smaller = stiffer "did not move".
  double stationary_sigma_mps = 0.05;
  /// Estimate a variance factor for the odometry from the data (the fixes' closure of each segment, robustly: the
  /// median of the whitened squared closures is set to that of a χ² with 2 degrees of freedom). Real DR errors are
  /// correlated over a gait bout and partly systematic, so the white per-epoch model above understates a
  /// segment's error; without the factor the smoother trusts DR too much and rejects good fixes.
  bool estimate_noise_scale = true;
  /// Bounds on that factor (a variance ratio). The lower bound matters when the estimate runs low (see
  /// fix_error_correlation_s); letting it fall to 0.02 doubled the 2D-RMS at 240–720 fixes/h on the simulator.
  double noise_scale_min = 0.25;
  double noise_scale_max = 1e4;
  /// The factor used where the deployment's own closures are too few to estimate it (fewer than 5 spans): 1 keeps
  /// the noise model as configured. `reckon compare` and `run --train-on` set it, per individual and fix rate, to
  /// the factor measured on the training trial's 1 Hz GPS at the fix spacing (graph/noise_calibration.h), so that
  /// with a handful of fixes the DR noise level is still the animal's, not the defaults'.
  double fallback_noise_scale = 1.0;
  /// Fixes closer together than this share their position error (GNSS multipath and atmospheric errors correlate
  /// over tens of seconds to minutes), seconds. The variance factor is estimated from closures over spans at least
  /// this long, and not refined from leave-one-out innovations when the median fix spacing is shorter: neighbouring
  /// fixes that share a fix's error predict it, so both would understate DR's error and trust DR too much.
  double fix_error_correlation_s = 120.0;
  /// Model that shared error: consecutive fixes Δt apart have errors correlated ρ = exp(−Δt/fix_error_correlation_s)
  /// per axis (a first-order Gauss–Markov error, whitened pairwise: graph/internal/residuals.h CorrelatedFixResidual). Dense
  /// fixes then no longer average their common error away, so the 1-σ stays honest at 1 fix per 5 s; sparse fixes
  /// (12 per hour: ρ = 0.08) are hardly affected. false = independent fixes.
  bool correlate_fix_errors = true;
  /// Time not covered by any epoch (a sensor gap): zero expected displacement with this isotropic 1-σ speed, m/s.
  double gap_sigma_mps = 1.5;

  // --- Heading bias: true course = magnetic heading + bias ------------------------------------------------------
  /// Random walk of the bias between fixes, radians per sqrt(second): a collar that slowly turns on the neck.
  double bias_random_walk_rad_per_sqrt_s = 0.002;
  /// Prior on the constant component (declination + mounting) at the first fix: mean, radians clockwise.
  double bias_prior_mean_rad = 0.0;
  /// ... and its 1-σ, radians. 0.1 rad (≈ 6°) is the error budget of a fitted collar once the declination is in
  /// the mean: board mounting ≈ 3°, neck taper × sin(rotation round the neck) ≈ 10° × sin 20° ≈ 3.5°, a residual
  /// of the magnetometer calibration ≈ 3°, in quadrature. With many fixes it hardly matters; with one or two
  /// segments a weak prior (1 rad) let a rotation absorb the whole closure (docs/smoother.md, "Few fixes"). Set it
  /// wide (1 rad) when the mounting or the declination is unknown.
  double bias_prior_sigma_rad = 0.1;

  // --- Fixes --------------------------------------------------------------------------------------------------
  /// Per-axis 1-σ of a fix whose h_acc_m is missing (NaN), metres.
  double fix_sigma_missing_m = 5.0;
  /// Lower bound on a fix's per-axis 1-σ, metres: modules are over-optimistic when they report h_acc below this.
  double fix_sigma_floor_m = 1.0;
  /// Robust loss on the whitened fix residuals, and its scale in σ units (the residual norm where it bends).
  RobustLoss robust_loss = RobustLoss::kCauchy;
  double robust_scale_sigma = 3.0;
  /// A fix is an outlier when it disagrees with the rest beyond this: its leave-one-out innovation (the fix against
  /// the position its neighbours predict through the odometry, normalised by the combined covariance), σ units of a
  /// 2-D Gaussian (4 σ: a clean fix exceeds it with probability e^(−8) ≈ 3·10⁻⁴).
  double outlier_threshold_sigma = 4.0;
  /// Drop the fixes found to be outliers after a pass from the next pass (re-admitted if they come back inside).
  /// The robust loss alone cannot tell a 50 m outlier from a fix when the odometry between fixes is that loose.
  bool reject_outliers = true;
  /// Use the module's speed at a fix (LocalFix::speed_mps) as a measurement of the speed model there.
  bool use_fix_speed = true;
  /// 1-σ floor of that speed residual (module error + the 2 s mean vs. instant mismatch), m/s.
  double fix_speed_sigma_floor_mps = 0.5;
  /// Use the module's course at a fix as a measurement of heading + bias (only above fix_course_min_speed_mps:
  /// course is meaningless at low speed, paper Fig. 2D).
  bool use_fix_course = true;
  double fix_course_sigma_floor_rad = 0.35;
  double fix_course_min_speed_mps = 1.0;

  // --- Speed model priors -------------------------------------------------------------------------------------
  /// With a prior SpeedModel (a training fit): 1-σ of log m (≈ the relative error of m) and of c, m/s. Weak on
  /// purpose: a fit of GPS speed on VeDBA is attenuated by the noise in VeDBA (regression dilution), while the
  /// fixes measure displacement directly; on the reckon simulator a tight prior (0.3) made the trained smoother
  /// worse than the self-calibrated one at 12 fixes/h (20.2 m against 15.5 m median 2D-RMS).
  double m_prior_sigma_log = 1.0;
  double c_prior_sigma_mps = 1.0;
  /// Self-calibration (no prior): weak priors centred on the data's closed-form fit; same units.
  double selfcal_m_sigma_log = 1.0;
  double selfcal_c_sigma_mps = 1.0;
  /// Used when neither a prior nor the data give a usable speed model (initialiser fallback), (m/s)/g and m/s.
  double default_m_mps_per_g = 5.0;
  double default_c_mps = 0.2;
  /// The speed model's VeDBA scale, bent to an individual's gaits (graph/vedba_curve.h): Smooth bends the epochs'
  /// VeDBA with it before anything reads them, so the speed is m·w + c. Set from a training trial (ApplyTraining);
  /// empty = the plain line (the default, and always without a training trial).
  VedbaCurve vedba_curve;
  /// Whether a training trial fits that curve (TrainSmoother; `--smoother-speed-curve`). Off by default: it gained
  /// 5–12 % at 12 fixes/h and sparser on the tuning seeds but was worse at 4–360 fixes/h on the reporting seeds
  /// (docs/smoother.md, "The speed curve").
  bool fit_vedba_curve = false;

  // --- Solver -------------------------------------------------------------------------------------------------
  /// Ceres trust-region iterations per solve.
  int max_iterations = 100;
  /// Solves with the noise model re-evaluated at the latest speed model between them (the odometry weights
  /// depend on the speed) and outliers rejected (reject_outliers). 1 = initial weights, no rejection.
  int weight_passes = 3;
  /// Ceres convergence: relative cost change. The solve's tail converges linearly (each cost change about 0.6 of the
  /// one before, docs/performance.md), so stopping at a relative change δ leaves about 1.5·δ·cost to the optimum:
  /// with a cost of order the number of fixes, the slowest direction of the parameters is then within
  /// sqrt(3·δ·cost) of its own 1-σ, 0.02 σ for a year of 12 fixes/h at 1e-9. 1e-12 (the earlier default) spent
  /// 13 iterations per pass on the last thousandth of that.
  double function_tolerance = 1e-9;
  /// The same for every pass but the last. Those passes only screen: their solution gives the fixes' innovations
  /// for the outlier test and the level's update, and it is the start of the next pass, which solves to
  /// function_tolerance. At 1e-7 the slowest direction is within sqrt(3·δ·cost) = 0.17 σ of its optimum on a year
  /// (the outlier test's threshold is 4 σ), and the first pass's slow tail goes: on the simulated year 70 → 24
  /// iterations and the solve 23-31 → 14-16 s, the same 364 fixes flagged and the track within 2.1 cm (RMS 0.44 mm)
  /// of the one screened at 1e-9 (docs/performance.md, "The screening passes").
  double screening_function_tolerance = 1e-7;
  /// Threads for the per-epoch passes (collapsing, recovery) and the shape's held-out runs (one run a thread). Work
  /// is split by segment or run and joined in a fixed order, and Ceres itself runs on one thread, so results are
  /// identical for every thread count.
  int num_threads = 1;
  /// Give every position its 1-σ; false leaves sigma_m NaN (the fix marginals are still computed: the outlier
  /// test needs them).
  bool compute_uncertainty = true;

  /// True when every field is in range; otherwise false with the offending field named in *error.
  bool IsValid(std::string* error) const;
};

}  // namespace reckon
