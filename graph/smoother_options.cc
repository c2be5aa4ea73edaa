// Range checks of SmootherOptions (graph/smoother_options.h).
#include "graph/smoother_options.h"

#include <cmath>

namespace reckon {

namespace {

bool Positive(double v, const char* name, std::string* error) {
  if (std::isfinite(v) && v > 0.0) return true;
  if (error) *error = std::string(name) + " must be finite and > 0 (got " + std::to_string(v) + ")";
  return false;
}

bool NonNegative(double v, const char* name, std::string* error) {
  if (std::isfinite(v) && v >= 0.0) return true;
  if (error) *error = std::string(name) + " must be finite and >= 0 (got " + std::to_string(v) + ")";
  return false;
}

}  // namespace

bool SmootherOptions::IsValid(std::string* error) const {
  if (!vedba_curve.IsValid(error)) return false;
  if (!Positive(speed_sigma_mps, "speed_sigma_mps", error)) return false;
  if (!NonNegative(speed_sigma_fraction, "speed_sigma_fraction", error)) return false;
  if (!NonNegative(heading_sigma_rad, "heading_sigma_rad", error)) return false;
  if (!Positive(stationary_sigma_mps, "stationary_sigma_mps", error)) return false;
  if (!Positive(gap_sigma_mps, "gap_sigma_mps", error)) return false;
  if (!NonNegative(fix_error_correlation_s, "fix_error_correlation_s", error)) return false;
  if (!NonNegative(speed_error_correlation_s, "speed_error_correlation_s", error)) return false;
  if (!NonNegative(heading_error_correlation_s, "heading_error_correlation_s", error)) return false;
  if (!Positive(across_track_scale, "across_track_scale", error)) return false;
  if (!Positive(noise_scale_min, "noise_scale_min", error)) return false;
  if (!(std::isfinite(noise_scale_max) && noise_scale_max >= noise_scale_min)) {
    if (error) *error = "noise_scale_max must be finite and >= noise_scale_min";
    return false;
  }
  if (!Positive(fallback_noise_scale, "fallback_noise_scale", error)) return false;
  if (!Positive(bias_random_walk_rad_per_sqrt_s, "bias_random_walk_rad_per_sqrt_s", error)) return false;
  if (!std::isfinite(bias_prior_mean_rad)) {
    if (error) *error = "bias_prior_mean_rad must be finite";
    return false;
  }
  if (!Positive(bias_prior_sigma_rad, "bias_prior_sigma_rad", error)) return false;
  if (!Positive(fix_sigma_missing_m, "fix_sigma_missing_m", error)) return false;
  if (!Positive(fix_sigma_floor_m, "fix_sigma_floor_m", error)) return false;
  if (!Positive(robust_scale_sigma, "robust_scale_sigma", error)) return false;
  if (!Positive(outlier_threshold_sigma, "outlier_threshold_sigma", error)) return false;
  if (!Positive(fix_speed_sigma_floor_mps, "fix_speed_sigma_floor_mps", error)) return false;
  if (!Positive(fix_course_sigma_floor_rad, "fix_course_sigma_floor_rad", error)) return false;
  if (!NonNegative(fix_course_min_speed_mps, "fix_course_min_speed_mps", error)) return false;
  if (!Positive(m_prior_sigma_log, "m_prior_sigma_log", error)) return false;
  if (!Positive(c_prior_sigma_mps, "c_prior_sigma_mps", error)) return false;
  if (!Positive(selfcal_m_sigma_log, "selfcal_m_sigma_log", error)) return false;
  if (!Positive(selfcal_c_sigma_mps, "selfcal_c_sigma_mps", error)) return false;
  if (!Positive(default_m_mps_per_g, "default_m_mps_per_g", error)) return false;
  if (!std::isfinite(default_c_mps)) {
    if (error) *error = "default_c_mps must be finite";
    return false;
  }
  if (max_iterations < 1) {
    if (error) *error = "max_iterations must be >= 1";
    return false;
  }
  if (weight_passes < 1) {
    if (error) *error = "weight_passes must be >= 1";
    return false;
  }
  if (!Positive(function_tolerance, "function_tolerance", error)) return false;
  if (!Positive(screening_function_tolerance, "screening_function_tolerance", error)) return false;
  if (num_threads < 1) {
    if (error) *error = "num_threads must be >= 1";
    return false;
  }
  return true;
}

}  // namespace reckon
