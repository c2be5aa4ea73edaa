// Closed-form start for the smoother (graph/internal/initialiser.h).
#include "graph/internal/initialiser.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace reckon::graph_internal {

namespace {

// Cauchy scale for the IRLS weights, in units of each segment's expected 1-σ.
constexpr double kIrlsScaleSigma = 3.0;
constexpr int kIrlsIterations = 6;
// Below this many segments the 4-parameter fit has too little redundancy; only a scale and a rotation are fitted.
constexpr std::size_t kMinSegmentsForFullFit = 4;
// The fallback's speed scale stays within this factor of the given model.
constexpr double kMaxFallbackScale = 3.0;
// Below this the 4×4 normal matrix is treated as singular (relative to its largest eigenvalue).
constexpr double kMinRelativeEigenvalue = 1e-12;

// Expected per-axis variance of segment k's misfit: odometry (half the trace) plus the fixes.
double SegmentVariance(const OdometrySums& s, double sigma2) { return 0.5 * s.q.trace() + sigma2 + 1e-6; }

// The segments as the fits see them; base[k] is segment k's plain weight, 1/its expected per-axis variance.
struct SegmentFit {
  const std::vector<OdometrySums>& segments;
  const std::vector<Eigen::Vector2d>& displacements_m;
  std::vector<double> base;
  double typical_vedba_g = 0.0;
};

// What one iteration of the closed form came to.
enum class FitStep {
  kSingular,  // The normal matrix is singular or the scale vanishes: stop, keeping what was found so far.
  kRefused,   // m <= 0 or a negative speed at the median VeDBA (the mirror): stop and fall back.
  kFitted,    // g holds the new m, c, b and the segments are reweighted.
};

// One iteration of the iteratively reweighted closed form at the weights in g->segment_weight.
FitStep FullFitStep(const SegmentFit& fit, InitialGuess* g) {
  const std::vector<OdometrySums>& segments = fit.segments;
  const std::vector<Eigen::Vector2d>& displacements_m = fit.displacements_m;
  const std::vector<double>& base = fit.base;
  const std::size_t k = segments.size();
  Eigen::Matrix4d n = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < k; ++i) {
    const Eigen::Vector2d& a = segments[i].a;
    const Eigen::Vector2d& b = segments[i].b;
    const Eigen::Vector2d& d = displacements_m[i];
    // D_e = α·A_e + β·A_n + γ·B_e + δ·B_n;  D_n = α·A_n − β·A_e + γ·B_n − δ·B_e.
    Eigen::Matrix<double, 2, 4> row;
    row << a.x(), a.y(), b.x(), b.y(), a.y(), -a.x(), b.y(), -b.x();
    const double w = base[i] * g->segment_weight[i];
    n += w * row.transpose() * row;
    rhs += w * row.transpose() * d;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(n);
  const double lmax = eig.eigenvalues().maxCoeff();
  if (!(lmax > 0.0) || eig.eigenvalues().minCoeff() < kMinRelativeEigenvalue * lmax) return FitStep::kSingular;
  const Eigen::Vector4d x = n.ldlt().solve(rhs);
  const double m4 = std::hypot(x(0), x(1));
  if (!(m4 > 0.0) || !std::isfinite(m4)) return FitStep::kSingular;
  const double bias = std::atan2(x(1), x(0));
  // Refit (m, c) with the rotation held: R(−b)·D ≈ m·A + c·B.
  Eigen::Matrix2d n2 = Eigen::Matrix2d::Zero();
  Eigen::Vector2d r2 = Eigen::Vector2d::Zero();
  const Eigen::Matrix2d back = Rotation(-bias);
  for (std::size_t i = 0; i < k; ++i) {
    Eigen::Matrix2d cols;
    cols.col(0) = segments[i].a;
    cols.col(1) = segments[i].b;
    const double w = base[i] * g->segment_weight[i];
    n2 += w * cols.transpose() * cols;
    r2 += w * cols.transpose() * (back * displacements_m[i]);
  }
  const Eigen::Vector2d mc = n2.ldlt().solve(r2);
  if (!(mc(0) > 0.0) || !std::isfinite(mc(1))) {
    g->note = "closed form gave m = " + std::to_string(mc(0)) + " <= 0";
    return FitStep::kRefused;
  }
  if (!(mc(0) * fit.typical_vedba_g + mc(1) > 0.0)) {
    g->note = "closed form gave a negative speed at the median VeDBA (m = " + std::to_string(mc(0)) +
              ", c = " + std::to_string(mc(1)) + ")";
    return FitStep::kRefused;
  }
  g->m_mps_per_g = mc(0);
  g->c_mps = mc(1);
  g->bias_rad = bias;
  // Reweight: Cauchy on the normalised misfit.
  const Eigen::Matrix2d fwd = Rotation(bias);
  for (std::size_t i = 0; i < k; ++i) {
    const Eigen::Vector2d e = displacements_m[i] - fwd * segments[i].Mean(g->m_mps_per_g, g->c_mps);
    const double z2 = e.squaredNorm() * base[i] / 2.0;
    g->segment_weight[i] = 1.0 / (1.0 + z2 / (kIrlsScaleSigma * kIrlsScaleSigma));
  }
  return FitStep::kFitted;
}

// Fallback: keep the shape of the given speed model, fit only a scale s and the rotation b that best align its DR
// with the fixes (Procrustes with scale): m = s·m0, c = s·c0.
void FallBack(const SegmentFit& fit, const SpeedModel& fallback_model, InitialGuess* g) {
  g->fallback = true;
  if (g->note.empty()) g->note = "closed form singular (no VeDBA variation)";
  double dot = 0.0, cross = 0.0, yy = 0.0;
  for (std::size_t i = 0; i < fit.segments.size(); ++i) {
    const Eigen::Vector2d y = fit.segments[i].Mean(fallback_model.m_mps_per_g, fallback_model.c_mps);
    const Eigen::Vector2d& d = fit.displacements_m[i];
    // R(b)·y = d: in complex form (north + i·east) d = e^{ib}·y, so b = arg Σ conj(y)·d.
    dot += fit.base[i] * (y.y() * d.y() + y.x() * d.x());
    cross += fit.base[i] * (y.y() * d.x() - y.x() * d.y());
    yy += fit.base[i] * y.squaredNorm();
  }
  g->bias_rad = (dot == 0.0 && cross == 0.0) ? 0.0 : std::atan2(cross, dot);
  const double scale = yy > 0.0 ? std::hypot(dot, cross) / yy : 1.0;
  const double s = std::clamp(scale, 1.0 / kMaxFallbackScale, kMaxFallbackScale);
  g->m_mps_per_g = s * fallback_model.m_mps_per_g;
  g->c_mps = s * fallback_model.c_mps;
  g->note += "; fell back to the given model (m = " + std::to_string(fallback_model.m_mps_per_g) +
             ", c = " + std::to_string(fallback_model.c_mps) + ") scaled by " + std::to_string(s) +
             ", with a Procrustes bias";
}

}  // namespace

InitialGuess InitialiseFromSegments(const std::vector<OdometrySums>& segments,
                                    const std::vector<Eigen::Vector2d>& displacements_m,
                                    const std::vector<double>& sigma2_m2, const SpeedModel& fallback_model,
                                    double typical_vedba_g) {
  InitialGuess g;
  const std::size_t k = segments.size();
  g.segment_weight.assign(k, 1.0);
  g.m_mps_per_g = fallback_model.m_mps_per_g;
  g.c_mps = fallback_model.c_mps;
  SegmentFit fit{segments, displacements_m, std::vector<double>(k), typical_vedba_g};
  for (std::size_t i = 0; i < k; ++i) fit.base[i] = 1.0 / SegmentVariance(segments[i], sigma2_m2[i]);

  bool ok = false;
  if (k < kMinSegmentsForFullFit) {
    g.note = "fewer than " + std::to_string(kMinSegmentsForFullFit) + " segments for the 4-parameter closed form";
  }
  for (int iter = 0; iter < kIrlsIterations && k >= kMinSegmentsForFullFit; ++iter) {
    const FitStep step = FullFitStep(fit, &g);
    if (step == FitStep::kSingular) break;
    ok = step == FitStep::kFitted;
    if (!ok) break;
  }
  if (ok) {
    if (g.note.empty()) g.note = "closed form";
    return g;
  }
  FallBack(fit, fallback_model, &g);
  return g;
}

}  // namespace reckon::graph_internal
