// GPS preparation: rate detection, 1 Hz ground truth, the regular fix schedule and per-epoch GPS speed.
#include "core/prep/gps_prep.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace reckon {
namespace {

constexpr double kAntiAliasCutoff_hz = 0.5;  // paper: 0.5 Hz anti-aliasing filter before 1 Hz
constexpr double kFirHalfWidth_s = 4.0;      // Blackman-windowed sinc: transition ~0.17–0.83 Hz at this length

// Linear-phase low-pass weights h[−K..K] for sampling rate fs, unit DC gain.
std::vector<double> LowPassTaps(double fs_hz) {
  const int half = std::max(1, static_cast<int>(std::lround(kFirHalfWidth_s * fs_hz)));
  std::vector<double> taps(2 * half + 1);
  const double wc = 2.0 * kAntiAliasCutoff_hz / fs_hz;  // cutoff as a fraction of the Nyquist rate
  double sum = 0.0;
  for (int j = -half; j <= half; ++j) {
    const double x = kPi * wc * j;
    const double sinc = j == 0 ? 1.0 : std::sin(x) / x;
    const double r = static_cast<double>(j) / half;
    const double blackman = 0.42 + 0.5 * std::cos(kPi * r) + 0.08 * std::cos(2.0 * kPi * r);
    taps[j + half] = wc * sinc * blackman;
    sum += taps[j + half];
  }
  for (double& h : taps) h /= sum;
  return taps;
}

// y[i] = Σ h[j]·x[i+j] over the samples of [begin, end) that exist and are finite, renormalised by the weights
// used, so that a run's ends and missing values keep unit gain at DC. NaN where too little weight is available.
void FilterRun(const std::vector<double>& x, std::size_t begin, std::size_t end, const std::vector<double>& taps,
               std::vector<double>* y) {
  const long long half = static_cast<long long>(taps.size() / 2);
  for (std::size_t i = begin; i < end; ++i) {
    double acc = 0.0, weight = 0.0;
    const long long lo = std::max(static_cast<long long>(begin), static_cast<long long>(i) - half);
    const long long hi = std::min(static_cast<long long>(end) - 1, static_cast<long long>(i) + half);
    for (long long k = lo; k <= hi; ++k) {
      const double v = x[static_cast<std::size_t>(k)];
      if (!std::isfinite(v)) continue;
      const double h = taps[static_cast<std::size_t>(k - static_cast<long long>(i) + half)];
      acc += h * v;
      weight += h;
    }
    (*y)[i] = weight > 0.25 ? acc / weight : kNaN;
  }
}

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
}

}  // namespace

double RateOfIntervalsHz(std::vector<double> intervals_s) {
  const double median = Median(std::move(intervals_s));
  return median > 0.0 ? 1.0 / median : kNaN;
}

double DetectRateHz(const std::vector<double>& t_s) {
  if (t_s.size() < 2) return kNaN;
  std::vector<double> intervals(t_s.size() - 1);
  for (std::size_t i = 1; i < t_s.size(); ++i) intervals[i - 1] = t_s[i] - t_s[i - 1];
  return RateOfIntervalsHz(std::move(intervals));
}

std::vector<LocalFix> GroundTruth1Hz(const std::vector<LocalFix>& fixes, std::size_t* unfiltered_seconds) {
  if (unfiltered_seconds != nullptr) *unfiltered_seconds = 0;
  std::vector<double> t(fixes.size());
  for (std::size_t i = 0; i < fixes.size(); ++i) t[i] = fixes[i].t_s;
  const double rate_hz = DetectRateHz(t);
  if (!(rate_hz > kGroundTruthFilterAboveHz)) return fixes;

  const std::vector<double> taps = LowPassTaps(rate_hz);
  std::vector<double> east(fixes.size()), north(fixes.size()), speed(fixes.size());
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    east[i] = fixes[i].east_m;
    north[i] = fixes[i].north_m;
    speed[i] = fixes[i].speed_mps;
  }
  std::vector<double> east_f(fixes.size()), north_f(fixes.size()), speed_f(fixes.size());
  std::vector<LocalFix> out;
  // Dense GPS gives fewer seconds than fixes; the span is no bound (one stray stamp years away would size it).
  out.reserve(std::min(static_cast<std::size_t>(t.back() - t.front()) + 2, fixes.size() + 2));
  std::size_t begin = 0;
  while (begin < fixes.size()) {
    std::size_t end = begin + 1;
    while (end < fixes.size() && t[end] - t[end - 1] <= kGroundTruthMaxGap_s) ++end;
    FilterRun(east, begin, end, taps, &east_f);
    FilterRun(north, begin, end, taps, &north_f);
    FilterRun(speed, begin, end, taps, &speed_f);
    // Whole seconds inside the run, each interpolated between the filtered fixes that bracket it.
    std::size_t i = begin;
    for (double s = std::ceil(t[begin]); s <= t[end - 1]; s += 1.0) {
      while (i + 1 < end && t[i + 1] < s) ++i;
      const std::size_t a = i;  // t[a] <= s <= t[a + 1], or a is the run's last fix and s == t[a]
      LocalFix fix;
      fix.t_s = s;
      if (t[a] == s || a + 1 >= end) {
        fix.east_m = east_f[a];
        fix.north_m = north_f[a];
        fix.speed_mps = speed_f[a];
      } else {
        const double f = (s - t[a]) / (t[a + 1] - t[a]);
        fix.east_m = (1.0 - f) * east_f[a] + f * east_f[a + 1];
        fix.north_m = (1.0 - f) * north_f[a] + f * north_f[a + 1];
        fix.speed_mps = (1.0 - f) * speed_f[a] + f * speed_f[a + 1];
      }
      if (!std::isfinite(fix.east_m) || !std::isfinite(fix.north_m)) {
        // Too short a run to low-pass: a NaN position here once reached the methods as a fix and stopped a
        // whole study ("fix N: time or position is not finite").
        if (unfiltered_seconds != nullptr) ++*unfiltered_seconds;
        continue;
      }
      const std::size_t nearest = (a + 1 < end && t[a + 1] - s < s - t[a]) ? a + 1 : a;
      fix.h_acc_m = fixes[nearest].h_acc_m;
      fix.speed_acc_mps = fixes[nearest].speed_acc_mps;
      fix.course_rad = fixes[nearest].course_rad;
      fix.course_acc_rad = fixes[nearest].course_acc_rad;
      out.push_back(fix);
    }
    begin = end;
  }
  return out;
}

std::vector<LocalFix> FixesInsideEpochs(const std::vector<LocalFix>& fixes, const std::vector<Epoch>& epochs) {
  std::vector<LocalFix> inside;
  if (epochs.empty()) return inside;
  const double begin = epochs.front().t_s, end = epochs.back().t_s + epochs.back().dt_s;
  for (const LocalFix& f : fixes) {
    if (f.t_s >= begin && f.t_s <= end) inside.push_back(f);
  }
  return inside;
}

std::vector<LocalFix> RegularFixSchedule(const std::vector<LocalFix>& truth_1hz, double fixes_per_hour) {
  if (!(fixes_per_hour > 0.0) || !std::isfinite(fixes_per_hour)) {
    std::ostringstream message;
    message << "fix rate " << fixes_per_hour << " per hour: it must be a positive number (the paper uses 2 to 720)";
    throw InputError(message.str());
  }
  std::vector<LocalFix> out;
  if (truth_1hz.empty()) return out;
  const double interval_s = 3600.0 / fixes_per_hour;
  const double t0 = truth_1hz.front().t_s;
  const double t_last = truth_1hz.back().t_s;
  std::size_t j = 0;                       // first sample at or after the scheduled time
  std::size_t last_taken = truth_1hz.size();  // none yet
  for (long long k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * interval_s;
    if (t > t_last + kScheduleMatch_s) break;
    while (j < truth_1hz.size() && truth_1hz[j].t_s < t) ++j;
    std::size_t best = truth_1hz.size();
    double best_d = kScheduleMatch_s;
    for (std::size_t c : {j - 1, j}) {  // j − 1 wraps to a huge index when j == 0 and is rejected below
      if (c >= truth_1hz.size()) continue;
      const double d = std::fabs(truth_1hz[c].t_s - t);
      if (d <= best_d) {
        best_d = d;
        best = c;
      }
    }
    if (best != truth_1hz.size() && best != last_taken) {  // else an outage, or a rate above the truth's
      out.push_back(truth_1hz[best]);
      last_taken = best;
    }
    // Across a gap in the truth, go straight to the slot before the first one that can match its next sample
    // (one earlier, against rounding): the loop then runs per sample, not per slot of a span that one stray stamp
    // can make decades long.
    if (j < truth_1hz.size()) {
      const double next_slot = std::ceil((truth_1hz[j].t_s - kScheduleMatch_s - t0) / interval_s);
      if (next_slot - 2.0 > static_cast<double>(k)) k = static_cast<long long>(next_slot) - 2;
    }
  }
  return out;
}

void AttachGpsMeanSpeed(const std::vector<LocalFix>& gps, std::vector<Epoch>* epochs) {
  const bool have_speed =
      std::any_of(gps.begin(), gps.end(), [](const LocalFix& f) { return std::isfinite(f.speed_mps); });
  const std::size_t n = gps.size();
  std::size_t j = 0;
  for (Epoch& e : *epochs) {
    const double t_start = e.t_s, t_end = e.t_s + e.dt_s;
    e.gps_speed_mps = kNaN;
    if (have_speed) {
      while (j < n && gps[j].t_s < t_start) ++j;
      double sum = 0.0;
      std::size_t count = 0;
      for (std::size_t i = j; i < n && gps[i].t_s < t_end; ++i) {
        if (!std::isfinite(gps[i].speed_mps)) continue;
        sum += gps[i].speed_mps;
        ++count;
      }
      if (count > 0) e.gps_speed_mps = sum / static_cast<double>(count);
      continue;
    }
    // Path length: from the interpolated position at t_start through the fixes inside to that at t_end.
    while (j < n && gps[j].t_s <= t_start) ++j;  // j: first fix after t_start
    if (j == 0 || j >= n) continue;
    const auto gap_ok = [&](std::size_t i) { return gps[i + 1].t_s - gps[i].t_s <= kGroundTruthMaxGap_s; };
    const auto at = [&](std::size_t a, double tau, double* x, double* y) {
      const double f = (tau - gps[a].t_s) / (gps[a + 1].t_s - gps[a].t_s);
      *x = (1.0 - f) * gps[a].east_m + f * gps[a + 1].east_m;
      *y = (1.0 - f) * gps[a].north_m + f * gps[a + 1].north_m;
    };
    if (!gap_ok(j - 1)) continue;
    double px = 0.0, py = 0.0;
    at(j - 1, t_start, &px, &py);
    double length = 0.0;
    bool ok = true;
    std::size_t i = j;
    for (; i < n && gps[i].t_s < t_end; ++i) {
      length += std::hypot(gps[i].east_m - px, gps[i].north_m - py);
      px = gps[i].east_m;
      py = gps[i].north_m;
      if (i + 1 < n && !gap_ok(i)) ok = false;
    }
    if (!ok || i >= n) continue;
    double qx = 0.0, qy = 0.0;
    at(i - 1, t_end, &qx, &qy);
    length += std::hypot(qx - px, qy - py);
    e.gps_speed_mps = length / e.dt_s;
  }
}

}  // namespace reckon
