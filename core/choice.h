// Choices that the command line and the description files name by a word (methods, selections, sources): each is
// an enum with a ToString(E) beside it, and ParseChoice finds the one a word names, so that the words are written
// once, in ToString.
#pragma once

#include <initializer_list>
#include <string>

namespace reckon {

/// The member of `all` whose ToString is `text`; false (and *choice untouched) when none is.
template <typename Enum>
bool ParseChoice(const std::string& text, std::initializer_list<Enum> all, Enum* choice) {
  for (Enum e : all) {
    if (ToString(e) == text) {
      *choice = e;
      return true;
    }
  }
  return false;
}

}  // namespace reckon
