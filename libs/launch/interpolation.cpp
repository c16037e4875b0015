#include "launch/interpolation.hpp"

#include <cctype>
#include <cstdlib>

namespace eco::launch {
namespace {

bool name_start(char c) { return c == '_' || std::isalpha(static_cast<unsigned char>(c)) != 0; }
bool name_char(char c) { return c == '_' || std::isalnum(static_cast<unsigned char>(c)) != 0; }

class Interpolator {
 public:
  Interpolator(const VariableLookup& lookup, std::vector<std::string>& unset)
      : lookup_(lookup), unset_(unset) {}

  std::string run(std::string_view s) {
    std::string out;
    std::size_t i = 0;
    while (i < s.size()) {
      if (s[i] != '$') {
        out += s[i++];
        continue;
      }
      if (i + 1 >= s.size()) {
        throw InterpolationError("a '$' at the end of the value; write $$ for a literal $");
      }
      const char next = s[i + 1];
      if (next == '$') {
        out += '$';
        i += 2;
      } else if (name_start(next)) {
        std::size_t j = i + 1;
        while (j < s.size() && name_char(s[j])) ++j;
        out += plain(std::string(s.substr(i + 1, j - i - 1)));
        i = j;
      } else if (next == '{') {
        const std::size_t close = matching_brace(s, i + 1);
        out += braced(s.substr(i + 2, close - i - 2));
        i = close + 1;
      } else {
        throw InterpolationError("'$" + std::string(1, next) +
                                 "' is not a variable; write $$ for a literal $ (e.g. $$(...))");
      }
    }
    return out;
  }

 private:
  // The index of the '}' closing the "${" whose '{' is at `open`, skipping nested ${...} and $$.
  static std::size_t matching_brace(std::string_view s, std::size_t open) {
    int depth = 1;
    for (std::size_t i = open + 1; i < s.size(); ++i) {
      if (s[i] == '$' && i + 1 < s.size() && (s[i + 1] == '$' || s[i + 1] == '{')) {
        if (s[i + 1] == '{') ++depth;
        ++i;
      } else if (s[i] == '}' && --depth == 0) {
        return i;
      }
    }
    throw InterpolationError("'${' without a closing '}'");
  }

  std::string plain(const std::string& name) {
    const auto value = lookup_(name);
    if (!value) {
      unset_.push_back(name);
      return "";
    }
    return *value;
  }

  std::string braced(std::string_view body) {
    std::size_t n = 0;
    while (n < body.size() && (n == 0 ? name_start(body[n]) : name_char(body[n]))) ++n;
    if (n == 0) {
      throw InterpolationError("'${" + std::string(body) +
                               "}' does not start with a variable name");
    }
    const std::string name(body.substr(0, n));
    std::string_view rest = body.substr(n);
    if (rest.empty()) return plain(name);
    const bool colon = rest.front() == ':';
    if (colon) rest.remove_prefix(1);
    if (rest.empty() || (rest.front() != '-' && rest.front() != '?' && rest.front() != '+')) {
      throw InterpolationError("'${" + std::string(body) +
                               "}': expected :-, -, :?, ?, :+ or + after the variable name");
    }
    const char op = rest.front();
    rest.remove_prefix(1);
    const auto value = lookup_(name);
    // With a colon an empty value counts as unset, as in the shell.
    const bool set = value.has_value() && (!colon || !value->empty());
    switch (op) {
      case '-':
        return set ? *value : run(rest);
      case '+':
        return set ? run(rest) : std::string();
      default:  // '?'
        if (!set) {
          const std::string message = run(rest);
          throw InterpolationError("required variable " + name + " is not set" +
                                   (message.empty() ? "" : ": " + message));
        }
        return *value;
    }
  }

  const VariableLookup& lookup_;
  std::vector<std::string>& unset_;
};

}  // namespace

VariableLookup environment_lookup() {
  return [](const std::string& name) -> std::optional<std::string> {
    const char* value = std::getenv(name.c_str());
    if (value == nullptr) return std::nullopt;
    return std::string(value);
  };
}

Interpolated interpolate(std::string_view text, const VariableLookup& lookup) {
  Interpolated result;
  result.text = Interpolator(lookup, result.unset).run(text);
  return result;
}

}  // namespace eco::launch
