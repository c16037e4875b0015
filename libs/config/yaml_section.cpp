#include "config/yaml_section.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace eco::config {
namespace {

std::string format_range(Range r) {
  std::ostringstream out;
  out << "[" << r.min << ", " << r.max << "]";
  return out.str();
}

std::string join(std::initializer_list<std::string_view> items) {
  std::string out;
  for (auto item : items) {
    if (!out.empty()) out += "|";
    out += item;
  }
  return out;
}

Section parse(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(name + ": the top level must be a mapping of keys");
  return Section(root, name, "");
}

}  // namespace

Section::Section(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      read_keys_(std::make_shared<std::set<std::string, std::less<>>>()) {}

std::string Section::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string Section::where(const YAML::Node& node) const {
  const auto mark = node.Mark();
  if (mark.line < 0) return file_;
  return file_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

ConfigError Section::error(std::string_view key, const std::string& what) const {
  const YAML::Node located = has(key) ? child(key) : node_;
  return ConfigError(where(located) + ": key '" + key_path(key) + "': " + what);
}

bool Section::has(std::string_view key) const {
  return node_.IsMap() && node_[std::string(key)].IsDefined();
}

YAML::Node Section::child(std::string_view key) const {
  read_keys_->insert(std::string(key));
  return node_[std::string(key)];
}

double Section::number(std::string_view key, Range allowed) const {
  if (!has(key)) throw error(key, "missing; expected a number in " + format_range(allowed));
  const YAML::Node value = child(key);
  double x = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, x) || !std::isfinite(x)) {
    throw error(key, "expected a number in " + format_range(allowed) + ", got '" +
                         (value.IsScalar() ? value.Scalar() : std::string("a non-scalar")) + "'");
  }
  if (x < allowed.min || x > allowed.max) {
    throw error(key, value.Scalar() + " is out of range; allowed " + format_range(allowed));
  }
  return x;
}

double Section::number_or(std::string_view key, Range allowed, double fallback) const {
  if (!has(key)) {
    read_keys_->insert(std::string(key));
    return fallback;
  }
  return number(key, allowed);
}

long Section::integer(std::string_view key, Range allowed) const {
  const double x = number(key, allowed);
  if (std::floor(x) != x) {
    throw error(key, "expected a whole number in " + format_range(allowed) + ", got " +
                         child(key).Scalar());
  }
  return static_cast<long>(x);
}

long Section::integer_or(std::string_view key, Range allowed, long fallback) const {
  if (!has(key)) {
    read_keys_->insert(std::string(key));
    return fallback;
  }
  return integer(key, allowed);
}

bool Section::boolean_or(std::string_view key, bool fallback) const {
  if (!has(key)) {
    read_keys_->insert(std::string(key));
    return fallback;
  }
  const YAML::Node value = child(key);
  bool b = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, b)) {
    throw error(key, "expected true or false");
  }
  return b;
}

std::string Section::text(std::string_view key) const {
  if (!has(key)) throw error(key, "missing; expected a string");
  const YAML::Node value = child(key);
  if (!value.IsScalar()) throw error(key, "expected a string");
  return value.Scalar();
}

std::string Section::text_or(std::string_view key, std::string fallback) const {
  if (!has(key)) {
    read_keys_->insert(std::string(key));
    return fallback;
  }
  return text(key);
}

std::string Section::choice(std::string_view key,
                            std::initializer_list<std::string_view> allowed) const {
  if (!has(key)) throw error(key, "missing; expected one of " + join(allowed));
  const std::string value = text(key);
  for (auto a : allowed) {
    if (value == a) return value;
  }
  throw error(key, "'" + value + "' is not allowed; expected one of " + join(allowed));
}

std::string Section::choice_or(std::string_view key,
                               std::initializer_list<std::string_view> allowed,
                               std::string fallback) const {
  if (!has(key)) {
    read_keys_->insert(std::string(key));
    return fallback;
  }
  return choice(key, allowed);
}

std::vector<std::string> Section::text_list(std::string_view key) const {
  if (!has(key)) throw error(key, "missing; expected a list of strings");
  const YAML::Node value = child(key);
  if (!value.IsSequence()) throw error(key, "expected a list of strings");
  std::vector<std::string> out;
  for (const auto& item : value) {
    if (!item.IsScalar()) throw error(key, "every item must be a string");
    out.push_back(item.Scalar());
  }
  return out;
}

std::vector<double> Section::number_list(std::string_view key, Range allowed) const {
  if (!has(key))
    throw error(key, "missing; expected a list of numbers in " + format_range(allowed));
  const YAML::Node value = child(key);
  if (!value.IsSequence() || value.size() == 0) {
    throw error(key, "expected a non-empty list of numbers in " + format_range(allowed));
  }
  std::vector<double> out;
  for (const auto& item : value) {
    double x = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, x) || !std::isfinite(x) ||
        x < allowed.min || x > allowed.max) {
      throw ConfigError(where(item) + ": key '" + key_path(key) + "': item '" +
                        (item.IsScalar() ? item.Scalar() : std::string("?")) +
                        "' is not a number in " + format_range(allowed));
    }
    out.push_back(x);
  }
  return out;
}

Section Section::section(std::string_view key) const {
  if (!has(key)) throw error(key, "missing; expected a mapping");
  const YAML::Node value = child(key);
  if (!value.IsMap()) throw error(key, "expected a mapping of keys");
  return Section(value, file_, key_path(key));
}

Section Section::section_or_empty(std::string_view key) const {
  if (!has(key)) {
    read_keys_->insert(std::string(key));
    return Section(YAML::Node(YAML::NodeType::Map), file_, key_path(key));
  }
  return section(key);
}

void Section::reject_unknown_keys() const {
  if (!node_.IsMap()) return;
  for (const auto& item : node_) {
    const std::string key = item.first.Scalar();
    if (!read_keys_->contains(key)) {
      std::string known;
      for (const auto& k : *read_keys_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(where(item.first) + ": unknown key '" + key_path(key) + "'" +
                        (known.empty() ? "" : "; known keys here: " + known));
    }
  }
}

Section load_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string());
}

Section load_text(const std::string& text, const std::string& name) { return parse(text, name); }

Section load_file(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  Section root = load_file(file);
  if (overrides.empty()) return root;
  YAML::Node node = root.node();
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == o.size()) {
      throw ConfigError("override '" + o + "': expected KEY=VALUE, e.g. control_noise.sigma2=0.5");
    }
    const std::string value = o.substr(eq + 1);
    std::vector<std::string> keys;
    std::stringstream path(o.substr(0, eq));
    for (std::string k; std::getline(path, k, '.');) {
      if (k.empty()) throw ConfigError("override '" + o + "': empty key in the dotted path");
      keys.push_back(k);
    }
    // Nodes are references: assigning to at[key] writes into the tree, reset() walks down it.
    YAML::Node at = node;
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
      YAML::Node next = at[keys[i]];
      if (next.IsDefined() && !next.IsNull() && !next.IsMap()) {
        throw ConfigError("override '" + o + "': '" + keys[i] + "' in " + file.string() +
                          " is not a mapping");
      }
      if (!next.IsMap()) next = YAML::Node(YAML::NodeType::Map);
      at.reset(next);
    }
    at[keys.back()] = value;
  }
  return Section(node, file.string() + " (with --set overrides)", "");
}

}  // namespace eco::config
