// The map of `reckon run` (eval/run_figure.h).
#include "eval/run_figure.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "baselines/dead_reckoning.h"
#include "eval/figures.h"

namespace reckon {
namespace {

// The thinning stride for n points: 1 when they fit.
std::size_t ThinningStride(std::size_t n) {
  return n <= kMaxFigurePoints ? 1 : (n + kMaxFigurePoints - 1) / kMaxFigurePoints;
}

// Whether point i of n stays at stride k: every k-th, and the last.
bool KeptByThinning(std::size_t i, std::size_t n, std::size_t k) { return i % k == 0 || i + 1 == n; }

// Thinned before any conversion, so that a year's 1 Hz reference (31 M fixes) is never copied whole.
template <typename Point>
std::vector<Point> Thinned(const std::vector<Point>& points) {
  const std::size_t n = points.size(), k = ThinningStride(n);
  if (k == 1) return points;
  std::vector<Point> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (KeptByThinning(i, n, k)) out.push_back(points[i]);
  }
  return out;
}

}  // namespace

std::vector<TrackPoint> ThinnedForFigure(const std::vector<TrackPoint>& points) { return Thinned(points); }

std::vector<TrackPoint> ThinnedDeadReckoning(const std::vector<Epoch>& epochs, const SpeedModel& model,
                                             const LocalFix& start) {
  // Twice through the epochs: the count sets the stride, as Thinned's would from the whole track.
  std::size_t n = 0;
  DeadReckonEach(epochs, model, start, [&](const TrackPoint&) { ++n; });
  const std::size_t k = ThinningStride(n);
  std::vector<TrackPoint> out;
  std::size_t i = 0;
  DeadReckonEach(epochs, model, start, [&](const TrackPoint& q) {
    if (KeptByThinning(i++, n, k)) out.push_back(q);
  });
  return out;
}

std::vector<std::string> WriteRunFigure(const RunFigureInput& in, const std::string& out_dir, std::ostream& log) {
  namespace fs = std::filesystem;
  const PreparedDeployment& p = *in.deployment;
  const std::string rate = std::to_string(in.fixes->size()) + " fixes";
  const std::vector<TrackPoint> track = Thinned(in.track->points);
  std::vector<PathSeries> series;
  const bool has_sigma =
      std::any_of(track.begin(), track.end(), [](const TrackPoint& t) { return std::isfinite(t.sigma_m); });
  if (has_sigma) series.push_back({in.track->method + " 2-sigma region", track, PathStyle::kSigmaBand});  // Under all.
  if (!p.truth_1hz.empty()) series.push_back({"GPS (1 Hz)", AsTrackPoints(Thinned(p.truth_1hz)), PathStyle::kLine});
  if (in.method != Method::kGps && in.method != Method::kDr && in.dr_model) {
    series.push_back({"DR", in.dr_line ? *in.dr_line : ThinnedDeadReckoning(p.epochs, *in.dr_model, in.fixes->front()),
                      PathStyle::kLine});
  }
  series.push_back({in.track->method + " (" + rate + ")", track, PathStyle::kLine});
  series.push_back({"Fixes used", AsTrackPoints(Thinned(*in.fixes)), PathStyle::kMarkers});
  const fs::path dir = fs::path(out_dir) / "figure";
  fs::create_directories(dir);
  FigureOptions options;
  const FigureSummary s = WritePathFigure("Deployment " + p.id, series, dir.string(), "track", options);
  std::vector<std::string> out;
  for (const std::string& f : s.files) out.push_back((fs::path("figure") / fs::path(f).filename()).string());
  if (s.ok) {
    for (const std::string& f : s.images) out.push_back((fs::path("figure") / fs::path(f).filename()).string());
  } else {
    log << "  note: no track figure drawn (" << s.message << "); its data and gnuplot script are in figure/\n";
  }
  return out;
}

}  // namespace reckon
