#include "emissions/fleet_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <stdexcept>

#include "common/files.hpp"
#include "config/yaml_section.hpp"
#include "emissions/model_location.hpp"

namespace eco::emissions {
namespace {

VehicleClass read_class(const config::Section& section, std::string_view key) {
  const std::string spec = section.text(key);
  try {
    return parse_vehicle_class(spec);
  } catch (const VehicleClassError& e) {
    throw section.error(key, e.what());
  }
}

}  // namespace

const VehicleClass& FleetConfig::class_for(std::string_view vehicle_type_id) const {
  if (const auto it = vehicle_types.find(vehicle_type_id); it != vehicle_types.end()) {
    return it->second;
  }
  if (default_class) return *default_class;
  throw std::out_of_range("vehicle type '" + std::string(vehicle_type_id) +
                          "' is not in the fleet config, which has no default class");
}

std::vector<VehicleClass> FleetConfig::classes() const {
  std::vector<VehicleClass> out;
  if (default_class) out.push_back(*default_class);
  for (const auto& [type_id, c] : vehicle_types) out.push_back(c);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::filesystem::path FleetConfig::resolved_model_dir() const {
  return model_dir ? *model_dir : default_model_dir();
}

FleetConfig parse_fleet_config(const std::string& text, const std::string& name,
                               const std::filesystem::path& base_dir) {
  // load_text checks the syntax and the top-level mapping and reports faults as ConfigError.
  const config::Section root = config::load_text(text, name);
  FleetConfig fleet;

  const config::Section ambient = root.section_or_empty("ambient");
  fleet.ambient.temperature_c =
      ambient.number_or("temperature_c", {kMinTemperatureC, kMaxTemperatureC}, 20.0);
  fleet.ambient.relative_humidity_pct =
      ambient.number_or("relative_humidity_pct", {kMinHumidityPct, kMaxHumidityPct}, 50.0);
  ambient.reject_unknown_keys();

  if (root.has("default")) fleet.default_class = read_class(root, "default");

  const config::Section types = root.section_or_empty("vehicle_types");
  if (root.has("vehicle_types")) {
    // Section reads keys it is asked for but cannot list them, and the keys here are the
    // scenario's vType ids, so they come from the YAML tree itself. The text parsed above, so
    // this parse succeeds.
    const YAML::Node node = YAML::Load(text)["vehicle_types"];
    for (const auto& item : node) {
      if (!item.first.IsScalar()) {
        throw root.error("vehicle_types", "every vehicle type id must be a plain string");
      }
      const std::string type_id = item.first.Scalar();
      fleet.vehicle_types.emplace(type_id, read_class(types, type_id));
    }
  }
  types.reject_unknown_keys();

  if (root.has("model_dir")) {
    const std::filesystem::path dir = root.text("model_dir");
    if (dir.empty()) throw root.error("model_dir", "must not be empty; omit it for the default");
    fleet.model_dir = dir.is_absolute() ? dir : base_dir / dir;
  }
  root.reject_unknown_keys();
  return fleet;
}

FleetConfig load_fleet_config(const std::filesystem::path& file) {
  std::string text;
  try {
    text = read_text_file(file);
  } catch (const std::runtime_error& e) {
    throw config::ConfigError(e.what());
  }
  return parse_fleet_config(text, file.string(), file.parent_path());
}

}  // namespace eco::emissions
