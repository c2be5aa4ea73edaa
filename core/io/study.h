// A study: the deployments that `reckon compare` scores together. It comes from a study manifest, a folder of
// deployments, or a single deployment (docs/formats.md, "Study manifest").
#pragma once

#include <string>
#include <vector>

namespace reckon {

/// One deployment of a study. individual/trial are empty when the deployment's own description decides them.
struct StudyEntry {
  std::string path;        ///< Deployment description (TOML) or phyphox folder, resolved against the manifest.
  std::string individual;  ///< From the manifest; overrides the description's `individual` when set.
  std::string trial;       ///< From the manifest; overrides the description's `trial` when set.
  /// Why this entry cannot be read (its path does not exist), naming the manifest's line; "" when it can. A study or
  /// batch reports it as that deployment's failure and runs the others.
  std::string problem;
};

struct Study {
  std::string source;  ///< What was given on the command line.
  std::string name;    ///< The manifest's `name`, else the folder or file name.
  std::vector<StudyEntry> entries;
};

/// Loads a study from:
/// - a manifest TOML (a file with `[[deployment]]` tables, each with `path` and optionally `individual`, `trial`;
///   a folder holding `study.toml` means that manifest);
/// - a single deployment: a deployment TOML (a file with `id`), a phyphox export folder, or a folder with
///   `deployment.toml`;
/// - a folder of deployments: every `*.toml` in it and every subfolder holding a `deployment.toml` or a phyphox
///   export, sorted by path.
/// Throws InputError naming the path when it does not exist, the manifest is malformed, or nothing is found. A
/// listed deployment that does not exist is kept, with its `problem`.
Study LoadStudy(const std::string& path);

/// True if `folder` looks like a phyphox export (it has Accelerometer.csv or Location.csv).
bool IsPhyphoxFolder(const std::string& folder);

}  // namespace reckon
