// The command-line side of `reckon run` and `reckon batch`: their options, parsed once into RunOptions
// (eval/run.h).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "eval/run.h"

namespace reckon::app {

/// The choices of run's options as the command line gives them, parsed once into RunOptions by ParseRunChoices.
struct RunChoiceText {
  std::string smoother_prior = "displacement";
  std::string format = "csv";
};

/// Adds run's options other than --method and --out (--speed-model, --train-on, --smoother-prior,
/// --fixes-per-hour, --cross-validate, --format and the read overrides) to `command`, filling `options` and, for
/// the choices, `text`.
void AddRunOptions(CLI::App* command, RunOptions* options, RunChoiceText* text);

/// Parses --method's name; throws InputError naming the option and the choices otherwise.
Method ParseMethodOption(const std::string& text);
/// Parses the choices in `text` into `options`; throws InputError naming the option otherwise.
void ParseRunChoices(const RunChoiceText& text, RunOptions* options);


}  // namespace reckon::app
