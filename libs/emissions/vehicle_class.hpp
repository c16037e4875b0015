#pragma once
// A MOVES vehicle cohort (source type, fuel, model year): the key that selects one NeuralMOVES
// submodel. Written in configuration as "source_type:fuel:model_year", e.g.
// "passenger_car:gasoline:2015", so that fleet files read like the MOVES documentation.
#include <compare>
#include <stdexcept>
#include <string>
#include <string_view>

namespace eco::emissions {

// MOVES source type ids of the vehicles NeuralMOVES covers.
enum class SourceType : int {
  motorcycle = 11,
  passenger_car = 21,
  passenger_truck = 31,
  light_commercial_truck = 32,
  transit_bus = 42,
};

// MOVES fuel type ids.
enum class FuelType : int {
  gasoline = 1,
  diesel = 2,
};

// The model years NeuralMOVES was trained for.
inline constexpr int kFirstModelYear = 2009;
inline constexpr int kLastModelYear = 2019;

// A malformed or unavailable vehicle class specification.
class VehicleClassError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct VehicleClass {
  SourceType source_type = SourceType::passenger_car;
  FuelType fuel_type = FuelType::gasoline;
  int model_year = 2015;

  int source_type_id() const { return static_cast<int>(source_type); }
  int fuel_type_id() const { return static_cast<int>(fuel_type); }

  friend auto operator<=>(const VehicleClass&, const VehicleClass&) = default;
};

// Parses "source_type:fuel:model_year" (names as in the enums above). Throws VehicleClassError
// for unknown names, a year outside 2009-2019, or a combination NeuralMOVES lacks (diesel
// motorcycles).
VehicleClass parse_vehicle_class(std::string_view spec);

// The class from MOVES ids, with the same checks as parse_vehicle_class.
VehicleClass vehicle_class_from_ids(int source_type_id, int fuel_type_id, int model_year);

std::string_view source_type_name(SourceType type);
std::string_view fuel_type_name(FuelType fuel);

// The specification form, "passenger_car:gasoline:2015"; parse_vehicle_class reads it back.
std::string to_string(const VehicleClass& vehicle_class);

}  // namespace eco::emissions
