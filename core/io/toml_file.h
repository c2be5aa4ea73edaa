// Reading a TOML file (deployment description, study manifest) through the input rules of core/io/input_file.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/io/ranges.h"

namespace reckon {

/// The most bytes a description or manifest may have: a study of thousands of deployments fits in far less.
inline constexpr std::size_t kMaxTomlBytes = std::size_t{1} << 20;

/// Parses the TOML file at `path` (a regular file of at most kMaxTomlBytes; a UTF-8 byte order mark is skipped).
/// `what` names the kind of file for messages ("a deployment description"). Throws InputError "FILE:LINE: not
/// valid TOML: ..." for a syntax error.
toml::table ParseTomlFile(const std::string& path, const std::string& what);

/// "a string", "an integer", ... : the TOML type of a node, for messages.
const char* TomlTypeName(const toml::node& node);

/// "a, b, c".
std::string JoinedNames(const std::vector<std::string>& items);

/// One TOML table of a description or manifest with its name ("" for the top level) for messages. Every accessor
/// checks the value's type and throws InputError "FILE:LINE: key must be ..., not ..." for the wrong one.
class TomlSection {
 public:
  TomlSection(const toml::table* table, std::string name, const std::string* file)
      : table_(table), name_(std::move(name)), file_(file) {}

  bool present() const { return table_ != nullptr; }

  // Unknown keys are typos until proven otherwise: stop and list the valid ones.
  void CheckKeys(const std::vector<std::string>& valid, const std::string& context) const {
    if (table_ == nullptr) return;
    for (auto&& [key, node] : *table_) {
      bool known = false;
      for (const std::string& v : valid) known = known || key.str() == v;
      if (!known) {
        throw InputError(At(*file_, key.source().begin.line,
                            "unknown key '" + ShownText(key.str()) + "'" + Where() + context +
                                "; valid keys: " + JoinedNames(valid)));
      }
    }
  }

  const toml::node* Get(const char* key) const { return table_ == nullptr ? nullptr : table_->get(key); }

  std::optional<std::string> String(const char* key) const {
    const toml::node* n = Get(key);
    if (n == nullptr) return std::nullopt;
    if (!n->is_string()) TypeError(*n, key, "a string");
    return *n->value<std::string>();
  }

  std::optional<double> Number(const char* key) const {
    const toml::node* n = Get(key);
    if (n == nullptr) return std::nullopt;
    if (!n->is_number()) TypeError(*n, key, "a number");
    return *n->value<double>();
  }

  /// As Number, and the value must lie in `range` (core/io/ranges.h): "FILE:LINE: key: value ... is outside ...".
  std::optional<double> Number(const char* key, const ValueRange& range, const std::string& unit) const {
    const std::optional<double> v = Number(key);
    if (v && !range.Contains(*v)) {
      throw InputError(At(*file_, Line(key), Key(key) + ": " + OutOfRangeText(*v, range, unit)));
    }
    return v;
  }

  std::optional<std::vector<std::string>> StringList(const char* key) const {
    const toml::node* n = Get(key);
    if (n == nullptr) return std::nullopt;
    if (n->is_string()) return std::vector<std::string>{*n->value<std::string>()};
    if (!n->is_array()) TypeError(*n, key, "an array of strings");
    std::vector<std::string> out;
    for (const toml::node& item : *n->as_array()) {
      if (!item.is_string()) TypeError(item, key, "an array of strings");
      out.push_back(*item.value<std::string>());
    }
    return out;
  }

  // Axes as ["+y","+x","-z"] or "+y,+x,-z", returned as the comma-joined spec.
  std::optional<std::string> Axes(const char* key) const {
    std::optional<std::vector<std::string>> list = StringList(key);
    if (!list) return std::nullopt;
    std::string spec;
    for (std::size_t i = 0; i < list->size(); ++i) spec += (i > 0 ? "," : "") + (*list)[i];
    return spec;
  }

  std::vector<std::size_t> Lines(const char* key) const {
    const toml::node* n = Get(key);
    if (n == nullptr) return {};
    if (!n->is_array()) TypeError(*n, key, "an array of line numbers");
    std::vector<std::size_t> out;
    for (const toml::node& item : *n->as_array()) {
      if (!item.is_integer() || *item.value<std::int64_t>() < 1) TypeError(item, key, "an array of line numbers");
      out.push_back(static_cast<std::size_t>(*item.value<std::int64_t>()));
    }
    return out;
  }

  std::size_t Line(const char* key) const {
    const toml::node* n = Get(key);
    return n == nullptr ? 0 : n->source().begin.line;
  }
  std::string Where() const { return name_.empty() ? "" : " in [" + name_ + "]"; }
  std::string Key(const char* key) const { return name_.empty() ? key : "[" + name_ + "] " + key; }
  const std::string& file() const { return *file_; }

  [[noreturn]] void TypeError(const toml::node& node, const char* key, const char* wanted) const {
    throw InputError(At(*file_, node.source().begin.line,
                        Key(key) + " must be " + wanted + ", not " + TomlTypeName(node)));
  }

 private:
  const toml::table* table_;
  std::string name_;
  const std::string* file_;
};

/// The table `name` of `root` (an absent one is an empty section); a `name` that is not a table is an InputError.
TomlSection TomlSubSection(const toml::table& root, const char* name, const std::string* file);

}  // namespace reckon
