// The report writers of `reckon compare`: Table 1, summary.json, the sweep, and gnuplot figures.
#include "eval/report.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/io/output.h"

namespace reckon {
namespace {

// Two rates are the same rate when they agree to this (rates are small numbers given by people).
constexpr double kRateSlack = 1e-9;
// d_t of one individual from two methods that scored the same trials agrees to round-off; more means different
// trials (or intervals) were scored and the shared d_t column would mislead.
constexpr double kDistanceMismatch = 1e-6;

const TrackScore* Pick(const IndividualScore& s, Reference reference) {
  if (reference == Reference::kGps1Hz) return &s.vs_gps;
  return s.has_vs_true ? &s.vs_true : nullptr;
}

const char* ReferenceName(Reference reference) {
  return reference == Reference::kGps1Hz ? "gps_1hz" : "true_path";
}

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "";
  char buf[kMaxFixedChars];
  return std::string(buf, FormatFixed(value, decimals, buf));
}

// Markdown cells show a dash for a missing number (CSV leaves it empty).
std::string Cell(double value, int decimals) {
  const std::string s = Fixed(value, decimals);
  return s.empty() ? "–" : s;
}

bool SameRate(double a, double b) { return std::fabs(a - b) <= kRateSlack * std::max(1.0, std::fabs(a)); }

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// gnuplot single-quoted string: a quote is doubled.
std::string GpQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string SafeName(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.';
    out += ok ? c : '_';
  }
  return out.empty() ? std::string("_") : out;
}

std::string MethodColour(const std::string& method, std::size_t index) {
  static const std::map<std::string, std::string> kKnown = {
      {"gps", "#377eb8"}, {"dr", "#4daf4a"}, {"dcdr", "#e41a1c"}, {"smoother", "#984ea3"}};
  static const char* kOthers[] = {"#ff7f00", "#a65628", "#f781bf", "#999999", "#66c2a5"};
  auto it = kKnown.find(method);
  if (it != kKnown.end()) return it->second;
  return kOthers[index % (sizeof(kOthers) / sizeof(kOthers[0]))];
}

// The methods in order of first appearance.
std::vector<std::string> MethodsInOrder(const std::vector<MethodRateResult>& results) {
  std::vector<std::string> methods;
  for (const MethodRateResult& r : results) {
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  }
  return methods;
}

// Per-individual values of one score set: pooled RMS, D_p, d_a (km).
struct Columns {
  std::vector<double> rms_m, dp, d_a_km;
  std::size_t n = 0;
};

Columns Collect(const MethodRateResult& r, Reference reference) {
  Columns c;
  for (const IndividualScore& s : r.individuals) {
    const TrackScore* t = Pick(s, reference);
    if (t == nullptr) continue;
    c.rms_m.push_back(t->rms_m);
    c.dp.push_back(t->dp);
    c.d_a_km.push_back(t->d_a_m / 1000.0);
    ++c.n;
  }
  return c;
}

nlohmann::json QuartilesJson(const std::vector<double>& values) {
  const Quartiles q = ComputeQuartiles(values);
  return nlohmann::json{{"p25", q.p25}, {"median", q.median}, {"p75", q.p75}};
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

// gnuplot draws each image under this temporary name; RunGnuplot renames it once the image is complete, so a
// failed or killed gnuplot never leaves a half-drawn figure under the final name.
std::string PartialImage(const std::string& image) { return image + ".tmp." + std::to_string(getpid()); }

// Runs gnuplot on `script` inside `dir`; fills ok/message; images must then exist and be non-empty.
void RunGnuplot(const std::string& dir, const std::string& script, const FigureOptions& options,
                FigureSummary* summary) {
  const std::string log = script + ".log";
  const std::string command = "cd " + ShellQuote(dir) + " && " + ShellQuote(options.gnuplot) + " " +
                              ShellQuote(script) + " > " + ShellQuote(log) + " 2>&1";
  const int status = std::system(command.c_str());
  const std::filesystem::path log_path = std::filesystem::path(dir) / log;
  std::string output;
  {
    std::ifstream in(log_path);
    std::stringstream ss;
    ss << in.rdbuf();
    output = ss.str();
  }
  std::error_code ec;
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    for (const std::string& image : summary->images) std::filesystem::remove(PartialImage(image), ec);
    summary->ok = false;
    summary->message = "gnuplot (" + options.gnuplot + ") failed on " + (std::filesystem::path(dir) / script).string() +
                       (WIFEXITED(status) && WEXITSTATUS(status) == 127 ? ": program not found (install gnuplot)"
                                                                        : "") +
                       (output.empty() ? "" : ": " + output);
    return;
  }
  std::filesystem::remove(log_path, ec);  // an empty log of a good run is noise in the output folder
  for (const std::string& image : summary->images) {
    const std::string partial = PartialImage(image);
    if (!std::filesystem::exists(partial) || std::filesystem::file_size(partial) == 0) {
      for (const std::string& other : summary->images) std::filesystem::remove(PartialImage(other), ec);
      summary->ok = false;
      summary->message = "gnuplot ran but did not write " + image + (output.empty() ? "" : ": " + output);
      return;
    }
  }
  for (const std::string& image : summary->images) std::filesystem::rename(PartialImage(image), image);
  summary->ok = true;
}

// The Table 1 model both writers format: rows of numbers per individual and the percentile rows.
struct Table1 {
  std::vector<std::string> methods;
  std::vector<std::string> individuals;
  std::vector<std::string> training;   // per individual
  std::vector<bool> trained_and_scored;
  std::vector<std::size_t> trials_scored;
  std::vector<bool> distance_mismatch;
  // values[row][col]: col 0 = d_t km, then 5 per method.
  std::vector<std::vector<double>> values;
  std::vector<std::vector<double>> percentiles;  // 3 rows
};

Table1 BuildTable1(const std::vector<MethodRateResult>& results, const Table1Options& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  std::vector<const MethodRateResult*> at_rate;
  for (const MethodRateResult& r : results) {
    if (SameRate(r.fixes_per_hour, options.fixes_per_hour)) at_rate.push_back(&r);
  }
  if (at_rate.empty()) {
    throw InputError("Table 1: no result at " + RateKey(options.fixes_per_hour) +
                     " fixes per hour; choose one of the rates the sweep ran");
  }
  Table1 t;
  t.methods = options.methods;
  if (t.methods.empty()) {
    for (const MethodRateResult* r : at_rate) {
      if (std::find(t.methods.begin(), t.methods.end(), r->method) == t.methods.end()) t.methods.push_back(r->method);
    }
  }
  std::vector<const MethodRateResult*> blocks;
  for (const std::string& m : t.methods) {
    auto it = std::find_if(at_rate.begin(), at_rate.end(), [&](const MethodRateResult* r) { return r->method == m; });
    if (it == at_rate.end()) {
      throw InputError("Table 1: method '" + m + "' has no result at " + RateKey(options.fixes_per_hour) +
                       " fixes per hour; run it or leave it out of the table");
    }
    blocks.push_back(*it);
  }
  for (const MethodRateResult* b : blocks) {
    for (const IndividualScore& s : b->individuals) {
      if (Pick(s, options.reference) == nullptr) continue;
      if (std::find(t.individuals.begin(), t.individuals.end(), s.individual) == t.individuals.end()) {
        t.individuals.push_back(s.individual);
      }
    }
  }
  const std::size_t cols = 1 + 5 * blocks.size();
  for (const std::string& ind : t.individuals) {
    std::vector<double> row(cols, kNaN);
    std::string training;
    bool single = false;
    std::size_t trials = 0;
    bool mismatch = false;
    for (std::size_t m = 0; m < blocks.size(); ++m) {
      auto it = std::find_if(blocks[m]->individuals.begin(), blocks[m]->individuals.end(),
                             [&](const IndividualScore& s) { return s.individual == ind; });
      if (it == blocks[m]->individuals.end()) continue;
      const TrackScore* sc = Pick(*it, options.reference);
      if (sc == nullptr) continue;
      if (training.empty() && !it->training_trial.empty()) training = it->training_trial;
      single = single || it->trained_and_scored;
      trials = std::max(trials, it->trials_scored.size());
      const double d_t_km = sc->d_t_m / 1000.0;
      if (std::isnan(row[0])) {
        row[0] = d_t_km;
      } else if (std::fabs(row[0] - d_t_km) > kDistanceMismatch * std::max(1.0, std::fabs(row[0]))) {
        mismatch = true;
      }
      const double d_a_km = sc->d_a_m / 1000.0;
      row[1 + 5 * m] = sc->rms_m;
      row[2 + 5 * m] = d_a_km;
      row[3 + 5 * m] = d_t_km - d_a_km;
      row[4 + 5 * m] = sc->d_t_m > 0.0 ? 100.0 * (sc->d_t_m - sc->d_a_m) / sc->d_t_m : kNaN;
      row[5 + 5 * m] = sc->dp;
    }
    t.values.push_back(row);
    t.training.push_back(training);
    t.trained_and_scored.push_back(single);
    t.trials_scored.push_back(trials);
    t.distance_mismatch.push_back(mismatch);
  }
  for (double p : {25.0, 50.0, 75.0}) {
    std::vector<double> prow(cols, kNaN);
    for (std::size_t c = 0; c < cols; ++c) {
      std::vector<double> column;
      for (const auto& row : t.values) column.push_back(row[c]);
      prow[c] = Percentile(column, p);
    }
    t.percentiles.push_back(prow);
  }
  return t;
}

}  // namespace

std::string RateKey(double fixes_per_hour) {
  if (std::isfinite(fixes_per_hour) && fixes_per_hour == std::floor(fixes_per_hour) &&
      std::fabs(fixes_per_hour) < 1e15) {
    return std::to_string(static_cast<long long>(fixes_per_hour));
  }
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), fixes_per_hour);
  return std::string(buf, res.ptr);
}

std::string MethodLabel(const std::string& method) {
  if (method == "gps") return "GPS";
  if (method == "dr") return "DR";
  if (method == "dcdr") return "DCDR";
  if (method == "smoother") return "Smoother";
  if (method == "smoother_selfcal") return "Smoother self-cal.";
  if (method == "gps_outliers") return "GPS +outliers";
  if (method == "dcdr_outliers") return "DCDR +outliers";
  if (method == "smoother_outliers") return "Smoother +outliers";
  return method;
}

bool Table1Options::IsValid(std::string* error) const {
  if (!(std::isfinite(fixes_per_hour) && fixes_per_hour > 0.0)) {
    if (error != nullptr) *error = "Table 1: fixes_per_hour must be a positive number (paper: 12)";
    return false;
  }
  return true;
}

bool FigureOptions::IsValid(std::string* error) const {
  std::string e;
  if (format != "png" && format != "svg") e = "figure format '" + format + "' is not one of png, svg";
  if (width_px <= 0 || height_px <= 0) e = "figure size must be positive pixels";
  if (gnuplot.empty()) e = "the gnuplot program name is empty";
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

std::string Table1Markdown(const std::vector<MethodRateResult>& results, const Table1Options& options) {
  const Table1 t = BuildTable1(results, options);
  std::ostringstream os;
  const bool trained = std::any_of(t.training.begin(), t.training.end(), [](const std::string& s) {
    return !s.empty();
  });
  os << "**Table 1.** Accuracy at " << RateKey(options.fixes_per_hour) << " fixes per hour against "
     << (options.reference == Reference::kGps1Hz ? "the 1 Hz GPS ground truth" : "the true (simulated) path")
     << ", pooled per individual over the scored trials; percentiles across individuals (MATLAB prctile).";
  if (trained) {
    os << " The speed model of each individual was trained on the trial named in the second column, chosen at "
          "random with seed "
       << options.seed << "; that trial is not scored.";
  }
  os << "\n\n| Individual | Training trial | Trials scored | d_t (km)";
  for (const std::string& m : t.methods) {
    const std::string l = MethodLabel(m);
    os << " | " << l << " 2D-RMS (m) | " << l << " d_a (km) | " << l << " d_t − d_a (km) | " << l << " % diff. | "
       << l << " D_p";
  }
  os << " |\n|---|---|---:|---:";
  for (std::size_t m = 0; m < t.methods.size(); ++m) os << "|---:|---:|---:|---:|---:";
  os << "|\n";
  bool any_single = false;
  bool any_mismatch = false;
  for (std::size_t i = 0; i < t.individuals.size(); ++i) {
    std::string name = t.individuals[i];
    std::string training = t.training[i].empty() ? "–" : t.training[i];
    if (t.trained_and_scored[i]) {
      training += " *";
      any_single = true;
    }
    if (t.distance_mismatch[i]) {
      name += " †";
      any_mismatch = true;
    }
    os << "| " << name << " | " << training << " | " << t.trials_scored[i] << " | " << Cell(t.values[i][0], 2);
    for (std::size_t m = 0; m < t.methods.size(); ++m) {
      os << " | " << Cell(t.values[i][1 + 5 * m], 2) << " | " << Cell(t.values[i][2 + 5 * m], 2) << " | "
         << Cell(t.values[i][3 + 5 * m], 2) << " | " << Cell(t.values[i][4 + 5 * m], 2) << " | "
         << Cell(t.values[i][5 + 5 * m], 2);
    }
    os << " |\n";
  }
  const char* labels[] = {"25th percentile", "median", "75th percentile"};
  for (std::size_t r = 0; r < 3; ++r) {
    os << "| " << labels[r] << " | | | " << Cell(t.percentiles[r][0], 2);
    for (std::size_t c = 1; c < t.percentiles[r].size(); ++c) os << " | " << Cell(t.percentiles[r][c], 2);
    os << " |\n";
  }
  if (any_single || any_mismatch) os << "\n";
  if (any_single) {
    os << "\\* The individual has a single trial: its speed model was trained and scored on it, so its scores are "
          "optimistic.\n";
  }
  if (any_mismatch) {
    os << "† d_t differs between methods for this individual (they scored different trials or intervals); the "
          "column shows the first method's.\n";
  }
  return os.str();
}

std::string Table1Csv(const std::vector<MethodRateResult>& results, const Table1Options& options) {
  const Table1 t = BuildTable1(results, options);
  std::ostringstream os;
  os << "individual,training_trial,trained_and_scored,trials_scored,d_t_km";
  for (const std::string& m : t.methods) {
    const std::string s = SafeName(m);
    os << "," << s << "_rms_m," << s << "_d_a_km," << s << "_diff_km," << s << "_diff_pct," << s << "_dp";
  }
  os << "\n";
  for (std::size_t i = 0; i < t.individuals.size(); ++i) {
    os << t.individuals[i] << "," << t.training[i] << "," << (t.trained_and_scored[i] ? 1 : 0) << ","
       << t.trials_scored[i];
    for (double v : t.values[i]) os << "," << Fixed(v, 4);
    os << "\n";
  }
  const char* labels[] = {"p25", "median", "p75"};
  for (std::size_t r = 0; r < 3; ++r) {
    os << labels[r] << ",,,";
    for (double v : t.percentiles[r]) os << "," << Fixed(v, 4);
    os << "\n";
  }
  return os.str();
}

nlohmann::json SummaryJson(const std::vector<MethodRateResult>& results, std::uint64_t seed,
                           const BatteryModel& battery) {
  nlohmann::json out;
  std::set<std::pair<std::string, std::string>> trials;
  for (Reference reference : {Reference::kGps1Hz, Reference::kTruePath}) {
    nlohmann::json methods = nlohmann::json::object();
    for (const MethodRateResult& r : results) {
      const Columns c = Collect(r, reference);
      if (c.n == 0) continue;
      const bool imu = MethodLogsImu(r.method);
      nlohmann::json entry{{"rms_m", QuartilesJson(c.rms_m)},
                           {"dp", QuartilesJson(c.dp)},
                           {"distance_km", QuartilesJson(c.d_a_km)},
                           {"n_individuals", c.n},
                           {"battery_life_days", BatteryLifeDays(battery, r.fixes_per_hour, imu)},
                           {"mean_current_ma", AverageCurrentMa(battery, r.fixes_per_hour, imu)}};
      methods[r.method][RateKey(r.fixes_per_hour)] = entry;
    }
    if (reference == Reference::kGps1Hz) {
      out["methods"] = methods;
    } else if (!methods.empty()) {
      out["methods_vs_true"] = methods;
    }
  }
  for (const MethodRateResult& r : results) {
    for (const IndividualScore& s : r.individuals) {
      for (const std::string& trial : s.trials_scored) trials.emplace(s.individual, trial);
    }
  }
  out["trials_scored"] = trials.size();
  out["seed"] = seed;
  out["battery_model"] = {{"capacity_mah", battery.capacity_mah},
                          {"sleep_current_ma", battery.sleep_current_ma},
                          {"charge_per_fix_mah", battery.charge_per_fix_mah},
                          {"imu_logging_current_ma", battery.imu_logging_current_ma}};
  return out;
}

std::string SweepCsv(const std::vector<MethodRateResult>& results, const BatteryModel& battery) {
  std::ostringstream os;
  os << "reference,method,fixes_per_hour,n_individuals,rms_p25_m,rms_median_m,rms_p75_m,dp_p25,dp_median,dp_p75,"
        "distance_median_km,battery_life_days\n";
  for (Reference reference : {Reference::kGps1Hz, Reference::kTruePath}) {
    for (const MethodRateResult& r : results) {
      const Columns c = Collect(r, reference);
      if (c.n == 0) continue;
      const Quartiles rms = ComputeQuartiles(c.rms_m);
      const Quartiles dp = ComputeQuartiles(c.dp);
      os << ReferenceName(reference) << "," << r.method << "," << RateKey(r.fixes_per_hour) << "," << c.n << ","
         << Fixed(rms.p25, 4) << "," << Fixed(rms.median, 4) << "," << Fixed(rms.p75, 4) << "," << Fixed(dp.p25, 4)
         << "," << Fixed(dp.median, 4) << "," << Fixed(dp.p75, 4) << ","
         << Fixed(Percentile(c.d_a_km, 50.0), 4) << ","
         << Fixed(BatteryLifeDays(battery, r.fixes_per_hour, MethodLogsImu(r.method)), 2) << "\n";
    }
  }
  return os.str();
}

std::string SweepText(const std::vector<MethodRateResult>& results, const BatteryModel& battery) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof(line), "%-18s %8s %28s %8s %12s\n", "method", "fixes/h", "2D-RMS m: median [p25, p75]",
                "D_p", "battery");
  os << line;
  for (const MethodRateResult& r : results) {
    const Columns c = Collect(r, Reference::kGps1Hz);
    if (c.n == 0) continue;
    const Quartiles rms = ComputeQuartiles(c.rms_m);
    const double days = BatteryLifeDays(battery, r.fixes_per_hour, MethodLogsImu(r.method));
    char life[32];
    if (days >= 60.0) {
      std::snprintf(life, sizeof(life), "%.1f months", days / kDaysPerMonth);
    } else {
      std::snprintf(life, sizeof(life), "%.1f days", days);
    }
    std::snprintf(line, sizeof(line), "%-18s %8s %9.2f [%8.2f, %8.2f] %8.3f %12s\n", MethodLabel(r.method).c_str(),
                  RateKey(r.fixes_per_hour).c_str(), rms.median, rms.p25, rms.p75, Percentile(c.dp, 50.0), life);
    os << line;
  }
  return os.str();
}

FigureSummary WriteSweepFigures(const std::vector<MethodRateResult>& results, const std::string& out_dir,
                                const std::string& stem, const FigureOptions& options) {
  CheckReady(out_dir, options);
  if (results.empty()) throw InputError("sweep figures: no results to draw; run at least one method and rate");
  const std::filesystem::path dir(out_dir);
  FigureSummary summary;
  const std::vector<std::string> methods = MethodsInOrder(results);
  std::set<double> rates;
  struct Curve {
    std::string method, file, colour;
  };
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
      rates.insert(r->fixes_per_hour);
      ++n;
    }
    if (n == 0) continue;
    const std::string file = stem + "_" + SafeName(methods[mi]) + ".dat";
    WriteFileAtomically((dir / file).string(), data.str());
    summary.files.push_back((dir / file).string());
    curves.push_back({methods[mi], file, MethodColour(methods[mi], mi)});
  }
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
    data << "# " << s.label << ": east_m north_m\n";
    for (const TrackPoint& p : s.points) {
      if (!std::isfinite(p.east_m) || !std::isfinite(p.north_m)) continue;
      data << Fixed(p.east_m, 3) << " " << Fixed(p.north_m, 3) << "\n";
    }
    const std::string file = stem + "_" + std::to_string(i) + ".dat";
    WriteFileAtomically((dir / file).string(), data.str());
    summary.files.push_back((dir / file).string());
    gp << (first ? "" : ", \\\n     ") << GpQuote(file) << " using 1:2 ";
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
