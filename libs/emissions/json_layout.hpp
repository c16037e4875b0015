#pragma once
// Finding the elements of a top-level JSON array by structure alone (strings, escapes and
// brackets), without converting any number. Loading one vehicle class out of the 99 submodels
// then costs a scan of the text plus a full parse of that one submodel, instead of a parse of
// all ~460 000 weights: number conversion is what dominates parsing.
#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

namespace eco::emissions {

struct TextSpan {
  std::size_t begin = 0;  // offset of the first character
  std::size_t end = 0;    // one past the last character
};

struct ArrayLayout {
  TextSpan array;                  // from '[' to ']' inclusive
  std::vector<TextSpan> elements;  // each element's text, surrounding whitespace excluded
};

// The layout of the array stored under `key` in the top-level object of `text`. nullopt when the
// text is not shaped like one JSON object holding that key once with an array value; the caller
// then parses the whole text, which reports the precise fault. Only structure is checked here, so
// a span may still fail to parse.
std::optional<ArrayLayout> locate_top_level_array(std::string_view text, std::string_view key);

}  // namespace eco::emissions
