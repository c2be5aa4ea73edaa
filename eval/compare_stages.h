// The stages of CompareStudy (eval/compare.h), one file each: reading, training, scoring, diagnostics.
#pragma once

#include <exception>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/study.h"
#include "eval/compare.h"

namespace reckon::compare_stages {

/// The message of whatever was thrown: bad input and bugs alike leave one deployment out, not the study.
std::string ReasonOf(const std::exception& e);

/// 1. Reads and prepares every deployment (eval/compare.cc).
void ReadTrials(const Study& study, unsigned threads, Comparison* c);
/// 2. The speed models and the trained smoother's priors (eval/compare_training.cc).
void AssignSpeedModels(unsigned threads, Comparison* c);
/// 3. Every (scored trial, rate) pair, every method (eval/compare_scoring.cc).
void ScoreAll(unsigned threads, Comparison* c);
/// 4. Pooled per individual, one result per method and rate (eval/compare_scoring.cc).
std::vector<MethodRateResult> PoolResults(const Comparison& c);

/// summary.json's smoother and reference diagnostics and its list of failures (eval/compare_diagnostics.cc).
void AddSmootherDiagnostics(const Comparison& c, nlohmann::json* summary);
void AddReferenceDiagnostics(const Comparison& c, nlohmann::json* summary);
nlohmann::json FailuresJson(const std::vector<Failure>& failures);
/// Why nothing was scored ("" when something was): CompareResult::nothing_scored (eval/compare_diagnostics.cc).
std::string NothingScoredReason(const Comparison& c);

}  // namespace reckon::compare_stages
