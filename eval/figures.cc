#include "eval/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/io/output.h"
#include "eval/gnuplot.h"
#include "eval/report_internal.h"

namespace reckon {
namespace {
using namespace report_internal;

// gnuplot single-quoted string: a quote is doubled.
std::string GpQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string MethodColour(const std::string& method, std::size_t index) {
  static const std::map<std::string, std::string> kKnown = {
      {"gps", "#377eb8"}, {"dr", "#4daf4a"}, {"dcdr", "#e41a1c"}, {"smoother", "#984ea3"}};
  static const char* kOthers[] = {"#ff7f00", "#a65628", "#f781bf", "#999999", "#66c2a5"};
  auto it = kKnown.find(method);
  if (it != kKnown.end()) return it->second;
  return kOthers[index % (sizeof(kOthers) / sizeof(kOthers[0]))];
}

void CheckReady(const std::string& out_dir, const FigureOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  if (!std::filesystem::is_directory(out_dir)) {
    throw InputError(out_dir + ": the figure folder does not exist; create it first");
  }
}

std::string TerminalLine(const FigureOptions& options) {
  std::ostringstream os;
  if (options.format == "svg") {
    os << "set terminal svg size " << options.width_px << "," << options.height_px
       << " dynamic noenhanced font 'Sans,14' background rgb 'white'\n";
  } else {
    os << "set terminal pngcairo size " << options.width_px << "," << options.height_px
       << " noenhanced font 'Sans,12' background rgb 'white'\n";
  }
  return os.str();
}

// One sweep curve: a method, its data file (in the figure's folder) and its colour.
struct Curve {
  std::string method, file, colour;
};

// Writes `<stem>_<method>.dat` per method with scores against options.reference (fixes per hour, then the 2D-RMS
// and D_p quartiles) into out_dir; adds the rates drawn to *rates.
std::vector<Curve> WriteSweepData(const std::vector<MethodRateResult>& results, const std::string& out_dir,
                                  const std::string& stem, const FigureOptions& options, std::set<double>* rates,
                                  FigureSummary* summary) {
  const std::vector<std::string> methods = MethodsInOrder(results);
  std::vector<Curve> curves;
  for (std::size_t mi = 0; mi < methods.size(); ++mi) {
    std::vector<const MethodRateResult*> rows;
    for (const MethodRateResult& r : results) {
      if (r.method == methods[mi]) rows.push_back(&r);
    }
    std::sort(rows.begin(), rows.end(), [](const MethodRateResult* a, const MethodRateResult* b) {
      return a->fixes_per_hour < b->fixes_per_hour;
    });
    std::ostringstream data;
    data << "# " << methods[mi] << " against " << ReferenceName(options.reference)
         << ": fixes_per_hour rms_p25_m rms_median_m rms_p75_m dp_p25 dp_median dp_p75\n";
    std::size_t n = 0;
    for (const MethodRateResult* r : rows) {
      const Columns c = Collect(*r, options.reference);
      if (c.n == 0) continue;
      const Quartiles rms = ComputeQuartiles(c.rms_m);
      const Quartiles dp = ComputeQuartiles(c.dp);
      auto num = [](double v) { return std::isfinite(v) ? Fixed(v, 6) : std::string("NaN"); };
      data << RateKey(r->fixes_per_hour) << " " << num(rms.p25) << " " << num(rms.median) << " " << num(rms.p75)
           << " " << num(dp.p25) << " " << num(dp.median) << " " << num(dp.p75) << "\n";
      rates->insert(r->fixes_per_hour);
      ++n;
    }
    if (n == 0) continue;
    const std::string file = stem + "_" + SafeName(methods[mi]) + ".dat";
    WriteFileAtomically((std::filesystem::path(out_dir) / file).string(), data.str());
    summary->files.push_back((std::filesystem::path(out_dir) / file).string());
    curves.push_back({methods[mi], file, MethodColour(methods[mi], mi)});
  }
  return curves;
}

}  // namespace

bool FigureOptions::IsValid(std::string* error) const {
  std::string e;
  if (format != "png" && format != "svg") e = "figure format '" + format + "' is not one of png, svg";
  if (width_px <= 0 || height_px <= 0) e = "figure size must be positive pixels";
  if (gnuplot.empty()) e = "the gnuplot program name is empty";
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

FigureSummary WriteSweepFigures(const std::vector<MethodRateResult>& results, const std::string& out_dir,
                                const std::string& stem, const FigureOptions& options) {
  CheckReady(out_dir, options);
  if (results.empty()) throw InputError("sweep figures: no results to draw; run at least one method and rate");
  const std::filesystem::path dir(out_dir);
  FigureSummary summary;
  std::set<double> rates;
  const std::vector<Curve> curves = WriteSweepData(results, out_dir, stem, options, &rates, &summary);
  if (curves.empty()) throw InputError("sweep figures: no individual has scores for the chosen reference");

  const double lo = *rates.begin();
  const double hi = *rates.rbegin();
  std::ostringstream tics;
  for (double r : rates) tics << (tics.tellp() > 0 ? ", " : "") << "'" << RateKey(r) << "' " << RateKey(r);
  const std::string ext = options.format;
  const std::string rms_image = stem + "_rms." + ext;
  const std::string dp_image = stem + "_dp." + ext;
  const std::string against =
      options.reference == Reference::kGps1Hz ? "against 1 Hz GPS ground truth" : "against the true path";

  std::ostringstream gp;
  gp << "# Figures in the manner of Dewhurst et al. (2016) Figs 3A/B and 4A/B, written by reckon.\n"
     << "# Rerun with: gnuplot " << stem << ".gp\n"
     << TerminalLine(options) << "set logscale x\nset xrange [" << lo / 1.4 << ":" << hi * 1.4 << "]\n"
     << "set xtics (" << tics.str() << ")\nset grid lc rgb '#dddddd'\nset border lw 1.2\n"
     << "set xlabel 'GPS fixes per hour'\nset key top right box opaque\nset style fill transparent solid 0.18 "
        "noborder\n";
  auto plot = [&](const std::string& image, int lo_col, int mid_col, int hi_col, const std::string& extra) {
    gp << "set output " << GpQuote(PartialImage(image)) << "\nplot ";
    bool first = true;
    for (const Curve& c : curves) {
      gp << (first ? "" : ", \\\n     ") << GpQuote(c.file) << " using 1:" << lo_col << ":" << hi_col
         << " with filledcurves lc rgb '" << c.colour << "' notitle, \\\n     " << GpQuote(c.file) << " using 1:"
         << mid_col << " with linespoints lw 2.5 pt 7 ps 1.1 lc rgb '" << c.colour << "' title "
         << GpQuote(MethodLabel(c.method) + " (median, 25th–75th percentile)");
      first = false;
    }
    gp << extra << "\nunset output\n";
  };
  gp << "set title " << GpQuote("2D-RMS position error " + against) << "\nset logscale y\n"
     << "set ylabel '2D-RMS position error (m)'\nset format y '%g'\n";
  plot(rms_image, 2, 3, 4, "");
  gp << "unset logscale y\nset title " << GpQuote("Proportional accuracy D_p = d_a / d_t " + against)
     << "\nset ylabel 'Proportional accuracy D_p'\nset yrange [0:*]\nset key bottom right\n";
  plot(dp_image, 5, 6, 7, ", \\\n     1 with lines dt 2 lw 1.5 lc rgb '#555555' title 'D_p = 1'");
  const std::string script = stem + ".gp";
  WriteFileAtomically((dir / script).string(), gp.str());
  summary.files.push_back((dir / script).string());
  summary.images = {(dir / rms_image).string(), (dir / dp_image).string()};
  RunGnuplot(out_dir, script, options, &summary);
  return summary;
}

FigureSummary WritePathFigure(const std::string& title, const std::vector<PathSeries>& series,
                              const std::string& out_dir, const std::string& stem, const FigureOptions& options) {
  CheckReady(out_dir, options);
  const bool any = std::any_of(series.begin(), series.end(), [](const PathSeries& s) { return !s.points.empty(); });
  if (!any) throw InputError("path figure '" + title + "': no series has a point to draw");
  static const char* kPalette[] = {"#000000", "#377eb8", "#4daf4a", "#ff7f00", "#e41a1c", "#984ea3", "#a65628"};
  const std::filesystem::path dir(out_dir);
  FigureSummary summary;
  std::ostringstream gp;
  const std::string image = stem + "." + options.format;
  gp << "# A path figure in the manner of Dewhurst et al. (2016) Fig. 5, written by reckon.\n"
     << "# Rerun with: gnuplot " << stem << ".gp\n"
     << TerminalLine(options) << "set output " << GpQuote(PartialImage(image)) << "\nset title " << GpQuote(title)
     << "\nset size ratio -1\nset xlabel 'East (m)'\nset ylabel 'North (m)'\nset grid lc rgb '#e5e5e5'\n"
     << "set key below\nplot ";
  std::size_t colour = 0;
  bool first = true;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const PathSeries& s = series[i];
    if (s.points.empty()) continue;
    std::ostringstream data;
    const bool band = s.style == PathStyle::kSigmaBand;
    data << "# " << s.label << (band ? ": east_m north_m radius_m (2 sigma)\n" : ": east_m north_m\n");
    for (const TrackPoint& p : s.points) {
      if (!std::isfinite(p.east_m) || !std::isfinite(p.north_m)) continue;
      if (band && !std::isfinite(p.sigma_m)) continue;
      data << Fixed(p.east_m, 3) << " " << Fixed(p.north_m, 3);
      if (band) data << " " << Fixed(2.0 * p.sigma_m, 3);
      data << "\n";
    }
    const std::string file = stem + "_" + std::to_string(i) + ".dat";
    WriteFileAtomically((dir / file).string(), data.str());
    summary.files.push_back((dir / file).string());
    gp << (first ? "" : ", \\\n     ") << GpQuote(file) << (band ? " using 1:2:3 " : " using 1:2 ");
    switch (s.style) {
      case PathStyle::kLine:
        gp << "with lines lw " << (colour == 0 ? 2.5 : 1.6) << " lc rgb '" << kPalette[colour % 7] << "'";
        ++colour;
        break;
      case PathStyle::kLinePoints:
        gp << "with linespoints lw 1.5 pt 7 ps 0.7 lc rgb '" << kPalette[colour++ % 7] << "'";
        break;
      case PathStyle::kMarkers:
        gp << "with points pt 6 ps 1.8 lw 2 lc rgb '#e000e0'";
        break;
      case PathStyle::kSigmaBand:
        gp << "with circles fs solid 1.0 noborder lc rgb '#fdd9b5'";
        break;
    }
    gp << " title " << GpQuote(s.label);
    first = false;
  }
  gp << "\nunset output\n";
  const std::string script = stem + ".gp";
  WriteFileAtomically((dir / script).string(), gp.str());
  summary.files.push_back((dir / script).string());
  summary.images = {(dir / image).string()};
  RunGnuplot(out_dir, script, options, &summary);
  return summary;
}

}  // namespace reckon
