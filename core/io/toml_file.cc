#include "core/io/toml_file.h"

#include <string_view>

#include "core/error.h"
#include "core/io/input_file.h"

namespace reckon {

const char* TomlTypeName(const toml::node& node) {
  if (node.is_string()) return "a string";
  if (node.is_integer()) return "an integer";
  if (node.is_floating_point()) return "a number";
  if (node.is_boolean()) return "a boolean";
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  return "a date or time";
}

std::string JoinedNames(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

TomlSection TomlSubSection(const toml::table& root, const char* name, const std::string* file) {
  const toml::node* n = root.get(name);
  if (n == nullptr) return TomlSection(nullptr, name, file);
  if (!n->is_table()) {
    throw InputError(At(*file, n->source().begin.line,
                        std::string(name) + " must be a table ([" + name + "]), not " + TomlTypeName(*n)));
  }
  return TomlSection(n->as_table(), name, file);
}


toml::table ParseTomlFile(const std::string& path, const std::string& what) {
  const std::string text = ReadInputFile(path, kMaxTomlBytes, what);
  std::string_view view(text);
  if (view.substr(0, 3) == "\xEF\xBB\xBF") view.remove_prefix(3);  // Windows editors write a UTF-8 BOM.
  try {
    return toml::parse(view, path);
  } catch (const toml::parse_error& e) {
    throw InputError(At(path, e.source().begin.line,
                        "not valid TOML: " + ShownText(e.description(), 200) + "; expected " + what));
  }
}

}  // namespace reckon
