#include "core/io/study.h"

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "core/io/toml_file.h"

namespace reckon {
namespace fs = std::filesystem;

bool IsPhyphoxFolder(const std::string& folder) {
  return fs::is_directory(folder) &&
         (fs::exists(fs::path(folder) / "Accelerometer.csv") || fs::exists(fs::path(folder) / "Location.csv"));
}

namespace {

constexpr const char* kManifest = "a study manifest ([[deployment]] tables with a path each)";

// Every key of the manifest is checked: a typo such as `individal` would otherwise silently change which trials
// share a speed-model training.
Study FromManifest(const std::string& source, const std::string& manifest_path, const toml::table& table) {
  Study study;
  study.source = source;
  const TomlSection top(&table, "", &manifest_path);
  top.CheckKeys({"name", "deployment"}, " of the study manifest");
  study.name = top.String("name").value_or(fs::path(manifest_path).parent_path().filename().string());
  const toml::node* list_node = table.get("deployment");
  const toml::array* list = list_node == nullptr ? nullptr : list_node->as_array();
  if (list_node != nullptr && (list == nullptr || !list->is_array_of_tables())) {
    throw InputError(At(manifest_path, list_node->source().begin.line,
                        "deployment must be tables written [[deployment]], not " + std::string(TomlTypeName(*list_node))));
  }
  if (list == nullptr || list->empty()) {
    throw InputError(At(manifest_path, 0, "a study manifest needs at least one [[deployment]] table with a path"));
  }
  const fs::path base = fs::path(manifest_path).parent_path();
  for (const toml::node& node : *list) {
    const std::size_t line = node.source().begin.line;
    const TomlSection entry(node.as_table(), "[deployment]", &manifest_path);
    entry.CheckKeys({"path", "individual", "trial"}, "");
    const std::optional<std::string> rel = entry.String("path");
    if (!rel) throw InputError(At(manifest_path, line, "[[deployment]] without `path`; add path = \"dir/x.toml\""));
    StudyEntry e;
    e.path = (base / *rel).lexically_normal().string();
    e.individual = entry.String("individual").value_or(std::string());
    e.trial = entry.String("trial").value_or(std::string());
    if (!fs::exists(e.path)) {
      e.problem = At(manifest_path, entry.Line("path"), "deployment '" + e.path + "' does not exist; fix its path");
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
  if (!fs::is_directory(path)) {
    const toml::table table = ParseTomlFile(path, kManifest + std::string(" or a deployment description"));
    if (table.contains("deployment")) return FromManifest(path, path, table);
    if (!table.contains("id")) {
      throw InputError(At(path, 0, "neither a study manifest (no [[deployment]] tables) nor a deployment "
                                   "description (no id); add [[deployment]] tables with a path each"));
    }
    study.name = fs::path(path).stem().string();
    study.entries.push_back({path, "", "", ""});
    return study;
  }
  const fs::path dir(path);
  if (fs::exists(dir / "study.toml")) {
    const std::string manifest = (dir / "study.toml").string();
    return FromManifest(path, manifest, ParseTomlFile(manifest, kManifest));
  }
  if (IsPhyphoxFolder(path)) {
    study.entries.push_back({path, "", "", ""});
    return study;
  }
  if (fs::exists(dir / "deployment.toml")) {
    study.entries.push_back({(dir / "deployment.toml").string(), "", "", ""});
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
  for (const std::string& f : found) study.entries.push_back({f, "", "", ""});
  return study;
}

}  // namespace reckon
