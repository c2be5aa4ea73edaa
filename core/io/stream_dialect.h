// A stream's CSV dialect from its section of a declared-columns description (`delimiter`, `decimal`; docs/formats.md,
// "format = \"columns\""), kept out of deployment.cc so that the description's reader stays one screenful a key.
#pragma once

#include <string>

#include "core/io/csv.h"
#include "core/io/toml_file.h"

namespace reckon {

/// The dialect `section` declares (defaults: ',' and '.'). Throws InputError at the key's line for a word that is
/// not one of the allowed ones.
CsvDialect StreamDialect(const TomlSection& section, const std::string& path);

}  // namespace reckon
