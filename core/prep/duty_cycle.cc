#include "core/prep/duty_cycle.h"

#include <algorithm>

namespace reckon {
namespace {

double MedianOf(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

StreamCoverage MeasureCoverage(const std::vector<double>& t_s, double gap_s) {
  StreamCoverage c;
  c.rows = t_s.size();
  if (t_s.size() < 2) return c;
  c.span_s = t_s.back() - t_s.front();
  std::vector<double> burst_s, period_s;
  double burst_start = t_s.front();
  std::size_t steps_inside = 0;
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    const double step = t_s[i] - t_s[i - 1];
    if (step <= gap_s) {
      c.recording_s += step;
      ++steps_inside;
      continue;
    }
    burst_s.push_back(t_s[i - 1] - burst_start);
    period_s.push_back(t_s[i] - burst_start);
    burst_start = t_s[i];
  }
  burst_s.push_back(t_s.back() - burst_start);
  c.bursts = burst_s.size();
  c.duty_cycle = c.span_s > 0.0 ? c.recording_s / c.span_s : kNaN;
  c.mean_rate_hz = c.recording_s > 0.0 ? static_cast<double>(steps_inside) / c.recording_s : kNaN;
  c.median_burst_s = MedianOf(burst_s);
  c.median_period_s = MedianOf(period_s);
  return c;
}

}  // namespace reckon
