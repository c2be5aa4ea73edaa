// The figures of `reckon compare`: the fix-rate sweeps (the paper's Figures 3 and 4) and a Figure-5-style path map,
// written as data files and a gnuplot script, then drawn by gnuplot (eval/gnuplot.h).
#pragma once

#include <string>
#include <vector>

#include "core/types.h"
#include "eval/report.h"

namespace reckon {

struct FigureOptions {
  std::string gnuplot = "gnuplot";  ///< The gnuplot program (found on PATH unless a path is given).
  std::string format = "png";       ///< "png" (pngcairo terminal) or "svg".
  int width_px = 1000;              ///< Image width, pixels (> 0).
  int height_px = 700;              ///< Image height, pixels (> 0).
  Reference reference = Reference::kGps1Hz;  ///< Which scores the sweep figures show.
  bool IsValid(std::string* error) const;
};

/// What a figure writer did. Figures are an extra: when gnuplot is missing or fails, the data and the script are
/// still written (so a person can run it) and ok is false with the reason.
struct FigureSummary {
  bool ok = false;                  ///< gnuplot ran and every image exists.
  std::vector<std::string> images;  ///< Images written (absolute or as given, under out_dir).
  std::vector<std::string> files;   ///< Data files and scripts written.
  std::string message;              ///< Why it failed (gnuplot's output), or empty.
};

/// Figures 3A/B and 4A/B in one pair: `<stem>_rms.<fmt>` (2D-RMS against fixes per hour, log–log) and
/// `<stem>_dp.<fmt>` (D_p against fixes per hour, log x), one line per method at its median across individuals
/// with a shaded band from the 25th to the 75th percentile. Writes `<stem>_<method>.dat` and `<stem>.gp` into
/// out_dir (which must exist) and runs gnuplot there. Throws InputError for invalid options or no results.
FigureSummary WriteSweepFigures(const std::vector<MethodRateResult>& results, const std::string& out_dir,
                                const std::string& stem, const FigureOptions& options);

enum class PathStyle {
  kLine,        ///< A line (paths).
  kLinePoints,  ///< A line with a small mark at every point (down-sampled GPS).
  kMarkers,     ///< Open magenta circles only (the drift-correction fixes, as the paper's Figure 5).
  /// A filled disc of radius 2·sigma_m at every point with a finite sigma_m, in one light colour: their union is the
  /// region within 2 σ of a track. Opaque (transparent discs would add up where they overlap), so it goes first.
  kSigmaBand,
};

/// One curve of a path figure.
struct PathSeries {
  std::string label;               ///< Legend text, e.g. "DCDR (12 fixes/h)".
  std::vector<TrackPoint> points;  ///< East/north metres; times are not drawn.
  PathStyle style = PathStyle::kLine;
};

/// A Figure-5-style map of one trial: east against north in metres with equal scales, the series drawn in order
/// (the first one underneath). Writes `<stem>_<i>.dat`, `<stem>.gp` and `<stem>.<fmt>` into out_dir and runs
/// gnuplot. Throws InputError for invalid options or when no series has a point.
FigureSummary WritePathFigure(const std::string& title, const std::vector<PathSeries>& series,
                              const std::string& out_dir, const std::string& stem, const FigureOptions& options);

}  // namespace reckon
