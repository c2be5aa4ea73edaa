// The files of a comparison: Table 1, summary.json, the sweep, the figures and the tracks.
#include <filesystem>

#include "core/io/output.h"
#include "core/io/output_tables.h"
#include "eval/battery.h"
#include "eval/compare.h"

namespace reckon {
namespace fs = std::filesystem;
namespace {

// Whether some individual has a pooled score at some rate: the sweep figures need one.
bool AnyScores(const std::vector<MethodRateResult>& results) {
  for (const MethodRateResult& r : results) {
    if (!r.individuals.empty()) return true;
  }
  return false;
}

// Figures 3A/B and 4A/B (sweeps) and a Figure-5-style path plot; returns what went wrong, if anything.
std::vector<std::string> WriteFigures(const Comparison& c, const std::vector<MethodRateResult>& results,
                                      const std::string& out_dir) {
  std::vector<std::string> notes;
  if (!c.o.make_figures) return notes;
  if (c.items.empty() || !AnyScores(results)) {
    notes.push_back("none drawn: nothing was scored, so there is no sweep and no scored track to draw");
    return notes;
  }
  const fs::path fig_dir = fs::path(out_dir) / "figures";
  fs::create_directories(fig_dir);
  FigureOptions fo = c.o.figures;
  std::vector<MethodRateResult> main_methods;
  for (const MethodRateResult& r : results) {
    if (r.method.find("outliers") == std::string::npos) main_methods.push_back(r);
  }
  auto note = [&notes](const FigureSummary& f) {
    if (!f.ok) notes.push_back(f.message);
  };
  note(WriteSweepFigures(main_methods, fig_dir.string(), "sweep_vs_gps", fo));
  if (c.has_truth) {
    fo.reference = Reference::kTruePath;
    note(WriteSweepFigures(main_methods, fig_dir.string(), "sweep_vs_true", fo));
    fo.reference = Reference::kGps1Hz;
  }
  // Figure 5: one trial, ground truth, GPS at 12 per hour, DR, DCDR at 2 and 12 per hour, fixes marked.
  const Trial& ft = c.trials[c.figure_trial];
  const std::size_t k_gps = c.MethodIndex("gps"), k_dr = c.MethodIndex("dr"), k_dcdr = c.MethodIndex("dcdr");
  const std::size_t k_smoother = c.MethodIndex("smoother");
  std::vector<PathSeries> series;
  series.push_back({"Ground truth GPS (1 Hz)", ft.truth, PathStyle::kLine});
  for (const Item& it : c.items) {
    if (it.trial != c.figure_trial || it.methods.empty() || !it.methods[k_gps].scored) continue;
    const double rate = c.o.fixes_per_hour[it.rate];
    if (rate != 12.0 && rate != 2.0) continue;
    const std::string tag = " (" + RateKey(rate) + " fixes/h)";
    if (rate == 12.0) {
      series.push_back({"GPS" + tag, it.methods[k_gps].track.points, PathStyle::kLinePoints});
      series.push_back({"DR", it.methods[k_dr].track.points, PathStyle::kLine});
      if (k_smoother < c.methods.size()) {
        series.push_back({"Smoother" + tag, it.methods[k_smoother].track.points, PathStyle::kLine});
      }
      series.push_back({"Drift-correction fixes" + tag, AsTrackPoints(it.fixes), PathStyle::kMarkers});
    }
    series.push_back({"DCDR" + tag, it.methods[k_dcdr].track.points, PathStyle::kLine});
  }
  if (series.size() > 1) {
    note(WritePathFigure("Trial " + ft.data.id, series, fig_dir.string(), "path_" + ft.data.id, fo));
  }
  return notes;
}

// Each reconstructed track as CSV: tracks/<deployment>/<method>_<rate>.csv. Returns whether it wrote any.
bool WriteTracks(const Comparison& c, const std::string& out_dir) {
  bool any = false;
  for (const Item& it : c.items) {
    const double rate = c.o.fixes_per_hour[it.rate];
    if (c.o.tracks == TrackSelection::kNone ||
        (c.o.tracks == TrackSelection::kTable && rate != c.o.table_fixes_per_hour)) {
      continue;
    }
    if (it.methods.empty() || !it.methods[0].scored) continue;
    const Trial& t = c.trials[it.trial];
    const fs::path dir = fs::path(out_dir) / "tracks" / t.data.id;
    fs::create_directories(dir);
    for (const MethodOutcome& m : it.methods) {
      WriteTrackCsv((dir / (m.track.method + "_" + RateKey(rate) + ".csv")).string(), m.track, *t.data.frame);
    }
    any = true;
  }
  return any;
}

}  // namespace

ComparisonFiles WriteComparison(const CompareResult& r, const std::string& out_dir) {
  const Comparison& c = r.c;
  ComparisonFiles files;
  files.written = {"table1.md", "table1.csv"};
  const BatteryModel battery;
  Table1Options table;
  table.fixes_per_hour = c.o.table_fixes_per_hour;
  table.seed = c.o.seed;
  WriteFileAtomically((fs::path(out_dir) / "table1.md").string(), r.table_md);
  WriteFileAtomically((fs::path(out_dir) / "table1.csv").string(), Table1Csv(r.results, table));
  if (c.has_truth) {
    table.reference = Reference::kTruePath;
    WriteFileAtomically((fs::path(out_dir) / "table1_vs_true.md").string(), r.table_true_md);
    WriteFileAtomically((fs::path(out_dir) / "table1_vs_true.csv").string(), Table1Csv(r.results, table));
    files.written.insert(files.written.end(), {"table1_vs_true.md", "table1_vs_true.csv"});
  }
  WriteFileAtomically((fs::path(out_dir) / "summary.json").string(), r.summary.dump(2) + "\n");
  WriteFileAtomically((fs::path(out_dir) / "sweep.csv").string(), SweepCsv(r.results, battery));
  files.written.insert(files.written.end(), {"summary.json", "sweep.csv"});
  files.figure_notes = WriteFigures(c, r.results, out_dir);
  if (fs::is_directory(fs::path(out_dir) / "figures")) files.written.push_back("figures/");
  if (WriteTracks(c, out_dir)) files.written.push_back("tracks/");
  return files;
}

}  // namespace reckon
