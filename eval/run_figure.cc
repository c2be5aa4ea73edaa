// The map of `reckon run` (eval/run_figure.h).
#include "eval/run_figure.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "eval/figures.h"

namespace reckon {
namespace {

// Every k-th point, so that at most kMaxFigurePoints (+ the last) remain; taken before any conversion, so that a
// year's 1 Hz reference (31 M fixes) is never copied whole.
template <typename Point>
std::vector<Point> Thinned(const std::vector<Point>& points) {
  if (points.size() <= kMaxFigurePoints) return points;
  const std::size_t k = (points.size() + kMaxFigurePoints - 1) / kMaxFigurePoints;
  std::vector<Point> out;
  for (std::size_t i = 0; i < points.size(); i += k) out.push_back(points[i]);
  if ((points.size() - 1) % k != 0) out.push_back(points.back());
  return out;
}

}  // namespace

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
    const Track dr = RunMethod(Method::kDr, p, *in.fixes, in.dr_model, SmootherOptions{}, nullptr);
    series.push_back({"DR", Thinned(dr.points), PathStyle::kLine});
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
