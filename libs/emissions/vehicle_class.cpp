#include "emissions/vehicle_class.hpp"

#include <array>
#include <charconv>
#include <utility>

namespace eco::emissions {
namespace {

constexpr std::array<std::pair<SourceType, std::string_view>, 5> kSourceTypes{{
    {SourceType::motorcycle, "motorcycle"},
    {SourceType::passenger_car, "passenger_car"},
    {SourceType::passenger_truck, "passenger_truck"},
    {SourceType::light_commercial_truck, "light_commercial_truck"},
    {SourceType::transit_bus, "transit_bus"},
}};

constexpr std::array<std::pair<FuelType, std::string_view>, 2> kFuelTypes{{
    {FuelType::gasoline, "gasoline"},
    {FuelType::diesel, "diesel"},
}};

template <typename Table>
std::string names_of(const Table& table) {
  std::string out;
  for (const auto& [value, name] : table) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

// The checks shared by both ways of naming a class.
void check_available(const VehicleClass& c, const std::string& what) {
  if (c.model_year < kFirstModelYear || c.model_year > kLastModelYear) {
    throw VehicleClassError(what + ": model year " + std::to_string(c.model_year) + " is outside " +
                            std::to_string(kFirstModelYear) + "-" + std::to_string(kLastModelYear) +
                            ", the years NeuralMOVES covers");
  }
  if (c.source_type == SourceType::motorcycle && c.fuel_type == FuelType::diesel) {
    throw VehicleClassError(what + ": NeuralMOVES has no diesel motorcycle model");
  }
}

}  // namespace

std::string_view source_type_name(SourceType type) {
  for (const auto& [value, name] : kSourceTypes) {
    if (value == type) return name;
  }
  return "unknown";
}

std::string_view fuel_type_name(FuelType fuel) {
  for (const auto& [value, name] : kFuelTypes) {
    if (value == fuel) return name;
  }
  return "unknown";
}

std::string to_string(const VehicleClass& c) {
  return std::string(source_type_name(c.source_type)) + ":" +
         std::string(fuel_type_name(c.fuel_type)) + ":" + std::to_string(c.model_year);
}

VehicleClass parse_vehicle_class(std::string_view spec) {
  const std::string what = "vehicle class '" + std::string(spec) + "'";
  const auto first = spec.find(':');
  const auto second = first == std::string_view::npos ? first : spec.find(':', first + 1);
  if (second == std::string_view::npos || spec.find(':', second + 1) != std::string_view::npos) {
    throw VehicleClassError(what + ": expected source_type:fuel:model_year, e.g. " +
                            "passenger_car:gasoline:2015");
  }
  const std::string_view type_name = spec.substr(0, first);
  const std::string_view fuel_name = spec.substr(first + 1, second - first - 1);
  const std::string_view year_text = spec.substr(second + 1);

  VehicleClass c;
  bool type_known = false;
  for (const auto& [value, name] : kSourceTypes) {
    if (name == type_name) {
      c.source_type = value;
      type_known = true;
    }
  }
  if (!type_known) {
    throw VehicleClassError(what + ": unknown source type '" + std::string(type_name) +
                            "'; expected one of " + names_of(kSourceTypes));
  }
  bool fuel_known = false;
  for (const auto& [value, name] : kFuelTypes) {
    if (name == fuel_name) {
      c.fuel_type = value;
      fuel_known = true;
    }
  }
  if (!fuel_known) {
    throw VehicleClassError(what + ": unknown fuel '" + std::string(fuel_name) +
                            "'; expected one of " + names_of(kFuelTypes));
  }
  const auto [end, ec] =
      std::from_chars(year_text.data(), year_text.data() + year_text.size(), c.model_year);
  if (year_text.empty() || ec != std::errc() || end != year_text.data() + year_text.size()) {
    throw VehicleClassError(what + ": model year '" + std::string(year_text) +
                            "' is not a whole number");
  }
  check_available(c, what);
  return c;
}

VehicleClass vehicle_class_from_ids(int source_type_id, int fuel_type_id, int model_year) {
  const std::string what = "source type " + std::to_string(source_type_id) + ", fuel " +
                           std::to_string(fuel_type_id) + ", model year " +
                           std::to_string(model_year);
  VehicleClass c;
  c.model_year = model_year;
  bool type_known = false;
  for (const auto& [value, name] : kSourceTypes) {
    if (static_cast<int>(value) == source_type_id) {
      c.source_type = value;
      type_known = true;
    }
  }
  if (!type_known) throw VehicleClassError(what + ": unknown MOVES source type id");
  bool fuel_known = false;
  for (const auto& [value, name] : kFuelTypes) {
    if (static_cast<int>(value) == fuel_type_id) {
      c.fuel_type = value;
      fuel_known = true;
    }
  }
  if (!fuel_known) throw VehicleClassError(what + ": unknown MOVES fuel type id");
  check_available(c, what);
  return c;
}

}  // namespace eco::emissions
