#include "launch/yaml_view.hpp"

#include <algorithm>
#include <utility>

namespace eco::launch {
namespace {

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// Null values ("key:" with nothing after it) carry the mark of the next token, often on the
// following line; the key's own mark is where the user looks.
YAML::Mark value_mark(const YAML::Node& key, const YAML::Node& value) {
  if (!value.IsDefined() || value.IsNull() || value.Mark().line < 0) return key.Mark();
  return value.Mark();
}

}  // namespace

YamlView::YamlView(YAML::Node node, std::shared_ptr<YamlContext> context, std::string path,
                   YAML::Mark mark)
    : node_(std::move(node)), context_(std::move(context)), path_(std::move(path)), mark_(mark) {}

YamlView& YamlView::operator=(const YamlView& other) {
  if (this != &other) {
    node_.reset(other.node_);
    context_ = other.context_;
    path_ = other.path_;
    mark_ = other.mark_;
  }
  return *this;
}

std::string YamlView::where() const {
  if (mark_.line < 0) return context_->file;
  return context_->file + ":" + std::to_string(mark_.line + 1) + ":" +
         std::to_string(mark_.column + 1);
}

ConfigError YamlView::error(const std::string& what) const {
  if (path_.empty()) return ConfigError(where() + ": " + what);
  return ConfigError(where() + ": key '" + path_ + "': " + what);
}

std::vector<YamlView::Entry> YamlView::entries() const {
  if (!node_.IsMap()) throw error("expected a mapping of keys");
  std::vector<Entry> own;
  std::vector<YamlView> merged;
  for (const auto& item : node_) {
    if (!item.first.IsScalar()) {
      throw YamlView(item.first, context_, path_, item.first.Mark())
          .error("keys must be plain strings");
    }
    const std::string key = item.first.Scalar();
    if (key == "<<") {
      const YamlView source(item.second, context_, child_path(path_, key),
                            value_mark(item.first, item.second));
      if (source.is_map()) {
        merged.push_back(source);
      } else if (source.is_list()) {
        for (const auto& m : source.items()) {
          if (!m.is_map()) throw m.error("'<<' merges mappings only");
          merged.push_back(m);
        }
      } else {
        throw source.error("'<<' merges a mapping or a list of mappings (an alias like *name)");
      }
      continue;
    }
    for (const auto& e : own) {
      if (e.key == key) {
        throw YamlView(item.first, context_, child_path(path_, key), item.first.Mark())
            .error("defined twice (first on line " + std::to_string(e.value.line()) + ")");
      }
    }
    own.push_back({key, YamlView(item.second, context_, child_path(path_, key),
                                 value_mark(item.first, item.second))});
  }
  for (const auto& source : merged) {
    for (auto& e : source.entries()) {
      const bool present =
          std::any_of(own.begin(), own.end(), [&](const Entry& o) { return o.key == e.key; });
      // Merged values keep the anchor's location (where they are written) and this map's path.
      if (!present) {
        own.push_back(
            {e.key, YamlView(e.value.node_, context_, child_path(path_, e.key), e.value.mark_)});
      }
    }
  }
  return own;
}

std::vector<YamlView> YamlView::items() const {
  if (!node_.IsSequence()) throw error("expected a list");
  std::vector<YamlView> out;
  std::size_t i = 0;
  for (const auto& item : node_) {
    const YAML::Mark mark = item.Mark().line < 0 ? mark_ : item.Mark();
    out.emplace_back(item, context_, path_ + "[" + std::to_string(i++) + "]", mark);
  }
  return out;
}

std::string YamlView::text() const {
  if (!node_.IsScalar()) throw error("expected a string");
  try {
    auto result = interpolate(node_.Scalar(), context_->lookup);
    for (auto& name : result.unset) {
      if (std::find(context_->unset.begin(), context_->unset.end(), name) ==
          context_->unset.end()) {
        context_->unset.push_back(name);
      }
    }
    return result.text;
  } catch (const InterpolationError& e) {
    throw error(std::string("invalid interpolation: ") + e.what());
  }
}

YamlView parse_yaml(const std::string& text, std::shared_ptr<YamlContext> context) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(context->file + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
  const YAML::Mark mark = root.IsDefined() ? root.Mark() : YAML::Mark::null_mark();
  return YamlView(root, std::move(context), "", mark);
}

void check_interpolation(const YamlView& view) {
  if (view.is_map()) {
    for (const auto& e : view.entries()) check_interpolation(e.value);
  } else if (view.is_list()) {
    for (const auto& item : view.items()) check_interpolation(item);
  } else if (view.is_scalar()) {
    const VariableLookup anything = [](const std::string&) -> std::optional<std::string> {
      return std::string("x");
    };
    try {
      interpolate(view.raw(), anything);
    } catch (const InterpolationError& e) {
      throw view.error(std::string("invalid interpolation: ") + e.what());
    }
  }
}

}  // namespace eco::launch
