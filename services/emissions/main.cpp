// eco-emissions: CO2 of one vehicle over a driving cycle with the NeuralMOVES surrogate, the
// offline counterpart of the emissions the simulator charges each vehicle step by step.
//
//   eco-emissions --vehicle passenger_car:gasoline:2015 --input cycle.csv [--temperature C]
//                 [--humidity PCT] [--model-dir DIR] [--fleet-config FILE] [--output FILE]
//
// stdout (or --output) is a pure CSV table, one row per input row; the total goes to stderr as
// the last line, "total_co2_g=...", so the table can be piped straight into other tools.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <optional>
#include <string>

#include "common/csv.hpp"
#include "common/files.hpp"
#include "emissions/cycle_emissions.hpp"
#include "emissions/driving_cycle.hpp"
#include "emissions/fleet_config.hpp"
#include "emissions/model_location.hpp"
#include "emissions/neural_moves.hpp"
#include "emissions/vehicle_class.hpp"

namespace {

namespace em = eco::emissions;

// Exit code of every fault in what the user gave: arguments, cycle, fleet config, model files.
constexpr int kBadInput = 2;

struct Options {
  std::string vehicle;
  std::string input;
  std::optional<double> temperature_c;
  std::optional<double> humidity_pct;
  std::string model_dir;
  std::string fleet_config;
  std::string output;
};

int fail(const std::string& message) {
  // One line, whatever the underlying message holds.
  std::string line = message;
  std::replace(line.begin(), line.end(), '\n', ' ');
  std::cerr << "eco-emissions: " << line << "\n";
  return kBadInput;
}

std::string cycle_table(const em::DrivingCycle& cycle, const em::CycleEmissions& emissions) {
  using eco::csv::format_number;
  std::string out =
      eco::csv::join_row({"t", "speed_m_s", "accel_m_s2", "grade_pct", "co2_g_per_s", "co2_g"}) +
      "\n";
  for (std::size_t i = 0; i < cycle.samples.size(); ++i) {
    const em::CycleSample& s = cycle.samples[i];
    const em::StepEmission& e = emissions.steps[i];
    out += eco::csv::join_row({format_number(s.t_s), format_number(s.speed_m_per_s),
                               format_number(s.accel_m_per_s2), format_number(s.grade_pct),
                               format_number(e.co2_g_per_s), format_number(e.co2_g)}) +
           "\n";
  }
  return out;
}

int run(const Options& options) {
  const em::VehicleClass vehicle = em::parse_vehicle_class(options.vehicle);

  // Weather and model folder: built-in defaults, then the fleet config, then the flags.
  em::Ambient ambient;
  std::filesystem::path model_dir = em::default_model_dir();
  if (!options.fleet_config.empty()) {
    const em::FleetConfig fleet = em::load_fleet_config(options.fleet_config);
    ambient = fleet.ambient;
    model_dir = fleet.resolved_model_dir();
  }
  if (options.temperature_c) ambient.temperature_c = *options.temperature_c;
  if (options.humidity_pct) ambient.relative_humidity_pct = *options.humidity_pct;
  if (!options.model_dir.empty()) model_dir = options.model_dir;

  // The cycle first: a typo in it is the likelier fault and is found without loading weights.
  const em::DrivingCycle cycle = em::read_driving_cycle(options.input);
  const em::NeuralMoves model = em::NeuralMoves::load(em::model_file(model_dir), {&vehicle, 1});
  const em::CycleEmissions emissions = em::cycle_emissions(cycle, model.submodel(vehicle), ambient);

  const std::string table = cycle_table(cycle, emissions);
  if (options.output.empty()) {
    std::cout << table << std::flush;
  } else {
    eco::write_file_atomically(options.output, table);
  }
  std::cerr << "total_co2_g=" << eco::csv::format_number(emissions.total_co2_g) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"CO2 of one vehicle over a driving cycle (NeuralMOVES surrogate)", "eco-emissions"};
  Options options;
  app.add_option("--vehicle", options.vehicle,
                 "vehicle class source_type:fuel:model_year, e.g. passenger_car:gasoline:2015")
      ->required();
  app.add_option("--input", options.input,
                 "driving cycle CSV with columns t,speed_m_s[,accel_m_s2][,grade_pct]")
      ->required();
  app.add_option("--temperature", options.temperature_c, "ambient temperature in deg C")
      ->check(CLI::Range(em::kMinTemperatureC, em::kMaxTemperatureC));
  app.add_option("--humidity", options.humidity_pct, "relative humidity in percent")
      ->check(CLI::Range(em::kMinHumidityPct, em::kMaxHumidityPct));
  app.add_option("--model-dir", options.model_dir,
                 "folder holding neuralmoves.json (default: fleet config, $ECO_NEURALMOVES_DIR, "
                 "or the build's data folder)");
  app.add_option("--fleet-config", options.fleet_config,
                 "fleet YAML giving ambient defaults and model_dir");
  app.add_option("--output", options.output, "write the CSV here instead of stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(e.what());
  }

  try {
    return run(options);
  } catch (const std::exception& e) {
    // Every anticipated fault (bad class, cycle, fleet config, model file, unwritable output)
    // carries a message naming its source; they all count as bad input.
    return fail(e.what());
  }
}
