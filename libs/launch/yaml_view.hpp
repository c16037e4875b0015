#pragma once
// Located reading of a compose file's YAML. Each view knows its file, its dotted key path
// ("services.spat.healthcheck.interval") and its line, so every error can say where it is and
// what is allowed, in the style of config::Section. Views also do what yaml-cpp 0.7 leaves out
// but Compose files rely on: merge keys (<<: *anchor) are expanded and duplicate keys refused.
// Scalars are interpolated ($VAR, ${VAR:-default}, $$) when read as text.
#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/yaml_section.hpp"
#include "launch/interpolation.hpp"

namespace eco::launch {

using config::ConfigError;

// What every view of one file shares.
struct YamlContext {
  std::string file;
  VariableLookup lookup;
  std::vector<std::string> unset;  // variables used but not set, each once, in order of use
};

class YamlView {
 public:
  struct Entry;

  YamlView(YAML::Node node, std::shared_ptr<YamlContext> context, std::string path,
           YAML::Mark mark);
  // YAML::Node's operator= writes the right-hand value into the document the node belongs to;
  // assigning a view must rebind it instead (vectors and optionals of views assign).
  YamlView(const YamlView&) = default;
  YamlView& operator=(const YamlView& other);

  bool is_map() const { return node_.IsMap(); }
  bool is_list() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  bool is_null() const { return !node_.IsDefined() || node_.IsNull(); }

  // The entries of a mapping in file order, merge keys expanded (the mapping's own keys win,
  // then the merged mappings in the order given); duplicate keys are an error.
  std::vector<Entry> entries() const;
  // The items of a sequence.
  std::vector<YamlView> items() const;
  // A scalar's text with variables interpolated; an error for anything else.
  std::string text() const;
  // The scalar as written, without interpolation (to check the syntax only).
  const std::string& raw() const { return node_.Scalar(); }

  // "file:line:column: key 'path': what"
  ConfigError error(const std::string& what) const;
  std::string where() const;
  const std::string& path() const { return path_; }
  int line() const { return mark_.line < 0 ? 0 : mark_.line + 1; }
  const std::string& file() const { return context_->file; }
  const std::shared_ptr<YamlContext>& context() const { return context_; }

 private:
  YAML::Node node_;
  std::shared_ptr<YamlContext> context_;
  std::string path_;
  YAML::Mark mark_;
};

struct YamlView::Entry {
  std::string key;
  YamlView value;
};

// Parses a whole file; malformed YAML names file:line:column. `root` is the top-level view.
YamlView parse_yaml(const std::string& text, std::shared_ptr<YamlContext> context);

// Checks the interpolation syntax of every scalar below `view`, as Compose refuses a bad "$"
// anywhere in the file, even in keys eco-launch does not read.
void check_interpolation(const YamlView& view);

}  // namespace eco::launch
