#include "core/study.h"

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"

namespace reckon {
namespace fs = std::filesystem;

bool IsPhyphoxFolder(const std::string& folder) {
  return fs::is_directory(folder) &&
         (fs::exists(fs::path(folder) / "Accelerometer.csv") || fs::exists(fs::path(folder) / "Location.csv"));
}

namespace {

toml::table ParseToml(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(At(path, e.source().begin.line, std::string("not valid TOML: ") + std::string(e.description())));
  }
}

Study FromManifest(const std::string& source, const std::string& manifest_path, const toml::table& table) {
  Study study;
  study.source = source;
  study.name = table["name"].value_or(fs::path(manifest_path).parent_path().filename().string());
  const toml::array* list = table["deployment"].as_array();
  if (list == nullptr || list->empty()) {
    throw InputError(At(manifest_path, 0, "a study manifest needs at least one [[deployment]] table with a path"));
  }
  const fs::path base = fs::path(manifest_path).parent_path();
  for (const toml::node& node : *list) {
    const toml::table* entry = node.as_table();
    const std::size_t line = node.source().begin.line;
    if (entry == nullptr) throw InputError(At(manifest_path, line, "each deployment entry must be a table"));
    const std::optional<std::string> rel = (*entry)["path"].value<std::string>();
    if (!rel) throw InputError(At(manifest_path, line, "[[deployment]] without `path`; add path = \"dir/x.toml\""));
    StudyEntry e;
    e.path = (base / *rel).lexically_normal().string();
    e.individual = (*entry)["individual"].value_or(std::string());
    e.trial = (*entry)["trial"].value_or(std::string());
    if (!fs::exists(e.path)) {
      throw InputError(At(manifest_path, line, "deployment '" + e.path + "' does not exist; fix its path"));
    }
    study.entries.push_back(e);
  }
  return study;
}

}  // namespace

Study LoadStudy(const std::string& path) {
  if (!fs::exists(path)) {
    throw InputError(path + ": no such file or folder; give a study manifest, a folder of deployments or a deployment");
  }
  Study study;
  study.source = path;
  study.name = fs::path(path).lexically_normal().filename().string();
  if (fs::is_regular_file(path)) {
    const toml::table table = ParseToml(path);
    if (table.contains("deployment")) return FromManifest(path, path, table);
    study.name = fs::path(path).stem().string();
    study.entries.push_back({path, "", ""});
    return study;
  }
  const fs::path dir(path);
  if (fs::exists(dir / "study.toml")) {
    const std::string manifest = (dir / "study.toml").string();
    return FromManifest(path, manifest, ParseToml(manifest));
  }
  if (IsPhyphoxFolder(path)) {
    study.entries.push_back({path, "", ""});
    return study;
  }
  if (fs::exists(dir / "deployment.toml")) {
    study.entries.push_back({(dir / "deployment.toml").string(), "", ""});
    return study;
  }
  std::vector<std::string> found;
  for (const auto& item : fs::directory_iterator(dir)) {
    const fs::path p = item.path();
    if (item.is_regular_file() && p.extension() == ".toml") found.push_back(p.string());
    if (item.is_directory()) {
      if (fs::exists(p / "deployment.toml")) found.push_back((p / "deployment.toml").string());
      else if (IsPhyphoxFolder(p.string())) found.push_back(p.string());
    }
  }
  std::sort(found.begin(), found.end());
  if (found.empty()) {
    throw InputError(path + ": no deployments found (no study.toml, no *.toml, no subfolder with deployment.toml or a "
                            "phyphox export)");
  }
  for (const std::string& f : found) study.entries.push_back({f, "", ""});
  return study;
}

}  // namespace reckon
