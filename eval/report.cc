// The report formatters of `reckon compare`: Table 1, summary.json and the sweep (the figures are
// eval/figures.cc).
#include "eval/report.h"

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
#include "eval/report_internal.h"

namespace reckon {
namespace report_internal {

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

std::string SafeName(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.';
    out += ok ? c : '_';
  }
  return out.empty() ? std::string("_") : out;
}

// The methods in order of first appearance.
std::vector<std::string> MethodsInOrder(const std::vector<MethodRateResult>& results) {
  std::vector<std::string> methods;
  for (const MethodRateResult& r : results) {
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  }
  return methods;
}

Columns Collect(const MethodRateResult& r, Reference reference) {
  Columns c;
  for (const IndividualScore& s : r.individuals) {
    const TrackScore* t = Pick(s, reference);
    if (t == nullptr) continue;
    c.rms_m.push_back(t->rms_m);
    c.dp.push_back(t->dp);
    c.d_a_km.push_back(t->d_a_m / 1000.0);
    ++c.n;
    // One whose 2D-RMS is NaN (no second of the reference in its scored span) is not one of the n reported.
    if (std::isfinite(t->rms_m)) ++c.n_scored;
  }
  return c;
}

}  // namespace report_internal

using namespace report_internal;

namespace {

// Two rates are the same rate when they agree to this (rates are small numbers given by people).
constexpr double kRateSlack = 1e-9;
// d_t of one individual from two methods that scored the same trials agrees to round-off; more means different
// trials (or intervals) were scored and the shared d_t column would mislead.
constexpr double kDistanceMismatch = 1e-6;

// Markdown cells show a dash for a missing number (CSV leaves it empty).
std::string Cell(double value, int decimals) {
  const std::string s = Fixed(value, decimals);
  return s.empty() ? "–" : s;
}

bool SameRate(double a, double b) { return std::fabs(a - b) <= kRateSlack * std::max(1.0, std::fabs(a)); }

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

// The results at the table's rate, one per method in table order (*methods: options.methods, or every method at
// that rate in order of appearance). Throws InputError when the rate or a requested method has no result.
std::vector<const MethodRateResult*> MethodBlocks(const std::vector<MethodRateResult>& results,
                                                  const Table1Options& options, std::vector<std::string>* methods) {
  std::vector<const MethodRateResult*> at_rate;
  for (const MethodRateResult& r : results) {
    if (SameRate(r.fixes_per_hour, options.fixes_per_hour)) at_rate.push_back(&r);
  }
  if (at_rate.empty()) {
    throw InputError("Table 1: no result at " + RateKey(options.fixes_per_hour) +
                     " fixes per hour; choose one of the rates the sweep ran");
  }
  *methods = options.methods;
  if (methods->empty()) {
    for (const MethodRateResult* r : at_rate) {
      if (std::find(methods->begin(), methods->end(), r->method) == methods->end()) methods->push_back(r->method);
    }
  }
  std::vector<const MethodRateResult*> blocks;
  for (const std::string& m : *methods) {
    auto it = std::find_if(at_rate.begin(), at_rate.end(), [&](const MethodRateResult* r) { return r->method == m; });
    if (it == at_rate.end()) {
      throw InputError("Table 1: method '" + m + "' has no result at " + RateKey(options.fixes_per_hour) +
                       " fixes per hour; run it or leave it out of the table");
    }
    blocks.push_back(*it);
  }
  return blocks;
}

Table1 BuildTable1(const std::vector<MethodRateResult>& results, const Table1Options& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  Table1 t;
  const std::vector<const MethodRateResult*> blocks = MethodBlocks(results, options, &t.methods);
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

nlohmann::json QuartilesJson(const std::vector<double>& values) {
  const Quartiles q = ComputeQuartiles(values);
  return nlohmann::json{{"p25", q.p25}, {"median", q.median}, {"p75", q.p75}};
}

nlohmann::json NoiseCurveJson(const NoiseScaleCurve& curve) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < curve.span_s.size(); ++i) {
    out.push_back({{"span_s", curve.span_s[i]}, {"factor", curve.factor[i]}, {"windows", curve.windows[i]}});
  }
  return out;
}

nlohmann::json VedbaCurveJson(const VedbaCurveFit& fit) {
  if (fit.candidates.empty()) return nullptr;  // Not fitted (the option off, or too few windows).
  nlohmann::json candidates = nlohmann::json::array();
  for (const VedbaCurveCandidate& c : fit.candidates) {
    candidates.push_back({{"bins", c.bins}, {"cv_rms_m", c.cv_rms_m}});
  }
  return {{"bins", fit.bins},
          {"windows", fit.windows},
          {"knots_g", fit.curve.knots_g},
          {"values_g", fit.curve.values_g},
          {"line", fit.curve.IsIdentity() ? nlohmann::json(nullptr)
                                          : nlohmann::json{{"m_mps_per_g", fit.line.m_mps_per_g},
                                                           {"c_mps", fit.line.c_mps}}},
          {"candidates", candidates}};
}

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
                           {"n_individuals", c.n_scored},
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
      os << ReferenceName(reference) << "," << r.method << "," << RateKey(r.fixes_per_hour) << "," << c.n_scored << ","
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

}  // namespace reckon
