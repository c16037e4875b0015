#pragma once
// Validated reading of YAML configuration: every value is checked against its type and allowed
// range when it is read, and keys nobody asked for are reported, so a typo never passes silently.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace eco::config {

// Thrown for every bad configuration value; the message names the file, the line, the key and
// what is allowed.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Range {
  double min;
  double max;
};

// One YAML mapping of a configuration file, addressed by its dotted key path.
class Section {
 public:
  Section(YAML::Node node, std::string file, std::string path);

  bool has(std::string_view key) const;

  double number(std::string_view key, Range allowed) const;
  double number_or(std::string_view key, Range allowed, double fallback) const;
  long integer(std::string_view key, Range allowed) const;
  long integer_or(std::string_view key, Range allowed, long fallback) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string text(std::string_view key) const;
  std::string text_or(std::string_view key, std::string fallback) const;
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed) const;
  std::string choice_or(std::string_view key, std::initializer_list<std::string_view> allowed,
                        std::string fallback) const;
  std::vector<std::string> text_list(std::string_view key) const;
  std::vector<double> number_list(std::string_view key, Range allowed) const;
  Section section(std::string_view key) const;
  // A mapping that may be absent: then every read falls back to its default.
  Section section_or_empty(std::string_view key) const;

  // Refuses keys of this mapping that no read asked for.
  void reject_unknown_keys() const;

  // Builds an error for this key that carries file, line and key path.
  ConfigError error(std::string_view key, const std::string& what) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  // The parsed mapping itself (shared, not copied).
  YAML::Node node() const { return node_; }

 private:
  YAML::Node child(std::string_view key) const;
  std::string key_path(std::string_view key) const;
  std::string where(const YAML::Node& node) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string, std::less<>>> read_keys_;
};

// Parses a YAML file whose top level is a mapping; syntax errors name the file and line.
Section load_file(const std::filesystem::path& file);
// Same, with command-line overrides `dotted.key=value` set on the parsed file before any value is
// read (missing mappings are created), so they are validated like the file's own values; errors
// about an overridden value name the override instead of a line.
Section load_file(const std::filesystem::path& file, const std::vector<std::string>& overrides);
// Same for YAML text, for tests and inline configuration; `name` stands in for the file name.
Section load_text(const std::string& text, const std::string& name);

}  // namespace eco::config
