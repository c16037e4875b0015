#include "emissions/json_layout.hpp"

#include <array>
#include <string>

namespace eco::emissions {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::size_t skip_space(std::string_view text, std::size_t i) {
  while (i < text.size() && is_space(text[i])) ++i;
  return i;
}

// The characters that can change the structure; everything else (numbers, literals,
// whitespace) is skipped in a tight loop, which is what makes the scan cheap.
constexpr std::array<bool, 256> kStructural = [] {
  std::array<bool, 256> table{};
  for (const char c : std::string_view("\"{}[],")) table[static_cast<unsigned char>(c)] = true;
  return table;
}();

// Offset just past the string whose opening quote is at `i`; npos when it is not terminated.
std::size_t skip_string(std::string_view text, std::size_t i) {
  for (++i; i < text.size(); ++i) {
    if (text[i] == '\\') {
      ++i;
    } else if (text[i] == '"') {
      return i + 1;
    }
  }
  return std::string_view::npos;
}

// End of the element that starts at `begin` and runs up to `stop`, trailing whitespace excluded.
TextSpan trimmed(std::string_view text, std::size_t begin, std::size_t stop) {
  while (stop > begin && is_space(text[stop - 1])) --stop;
  return {begin, stop};
}

}  // namespace

std::optional<ArrayLayout> locate_top_level_array(std::string_view text, std::string_view key) {
  std::size_t i = skip_space(text, 0);
  if (i >= text.size() || text[i] != '{') return std::nullopt;

  std::optional<ArrayLayout> found;
  bool inside = false;  // within the wanted array, which is then open[1]
  std::string open;     // the brackets enclosing the current position, outermost first
  // Where the current element of the wanted array starts; npos between elements.
  std::size_t element_begin = std::string_view::npos;
  const auto next_element = [&](std::size_t after) {
    const std::size_t j = skip_space(text, after);
    element_begin =
        j < text.size() && text[j] != ']' && text[j] != ',' ? j : std::string_view::npos;
  };

  for (;;) {
    while (i < text.size() && !kStructural[static_cast<unsigned char>(text[i])]) ++i;
    if (i >= text.size()) return std::nullopt;  // unbalanced: the text ended inside a bracket
    const char c = text[i];
    if (c == '"') {
      const std::size_t after = skip_string(text, i);
      if (after == std::string_view::npos) return std::nullopt;
      // A key of the top-level object: compare its raw text, escapes and all. A key spelled with
      // escapes is missed, and the caller's full parse handles that file.
      const std::size_t colon = skip_space(text, after);
      if (open.size() == 1 && colon < text.size() && text[colon] == ':' &&
          text.substr(i + 1, after - i - 2) == key) {
        if (found) return std::nullopt;  // the key twice
        const std::size_t value = skip_space(text, colon + 1);
        if (value >= text.size() || text[value] != '[') return std::nullopt;
        found = ArrayLayout{};
        found->array.begin = value;
        inside = true;
        open.push_back('[');
        next_element(value + 1);
        i = value + 1;
      } else {
        i = after;
      }
      continue;
    }
    if (c == '{' || c == '[') {
      open.push_back(c);
    } else if (c == '}' || c == ']') {
      if (open.empty() || open.back() != (c == '}' ? '{' : '[')) return std::nullopt;
      open.pop_back();
      if (inside && open.size() == 1) {
        if (element_begin != std::string_view::npos) {
          found->elements.push_back(trimmed(text, element_begin, i));
        } else if (!found->elements.empty()) {
          return std::nullopt;  // a trailing comma
        }
        found->array.end = i + 1;
        inside = false;
      }
      if (open.empty()) {
        // The top-level object is closed: only whitespace may follow.
        if (skip_space(text, i + 1) != text.size() || !found) return std::nullopt;
        return found;
      }
    } else if (c == ',' && inside && open.size() == 2) {
      if (element_begin == std::string_view::npos) return std::nullopt;  // an empty element
      found->elements.push_back(trimmed(text, element_begin, i));
      next_element(i + 1);
    }
    ++i;
  }
}

}  // namespace eco::emissions
