// Tests of eco_emissions: the NeuralMOVES submodels against the independent float64 reference
// evaluation, the float batch path against the exact one, the guards of the loader, and the
// configuration and driving-cycle readers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "common/csv.hpp"
#include "config/yaml_section.hpp"
#include "emissions/batch_evaluator.hpp"
#include "emissions/cycle_emissions.hpp"
#include "emissions/driving_cycle.hpp"
#include "emissions/fleet_config.hpp"
#include "emissions/json_layout.hpp"
#include "emissions/model_location.hpp"
#include "emissions/neural_moves.hpp"
#include "emissions/vehicle_class.hpp"
#include "test_support.hpp"

namespace eco::emissions {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const fs::path kDataDir = ECO_NEURALMOVES_DIR;
const fs::path kModelFile = kDataDir / "neuralmoves.json";
const VehicleClass kCar2015{SourceType::passenger_car, FuelType::gasoline, 2015};

// Relative error with the reference's denominator floor, as the data README prescribes.
double relative_error(double value, double reference) {
  return std::abs(value - reference) / std::max(std::abs(reference), 1e-6);
}

// Tolerance of the float batch path, relative, against the exact path and against the floored
// reference. Measured (g++ 12 -O3, SSE2 baseline, no -march): at most 2.1e-6 against the exact
// path over 99 classes x 101 vehicles in the test's range, 1.7e-5 over 990 000 random points
// spanning the whole envelope (-40..50 deg C, 0..100 %, grades to +-25 %), and 9.0e-6 against the
// floored reference vectors. The cause is float itself: 2^-24 = 6e-8 per operation, amplified
// by the first layer summing temperature and humidity terms of magnitude ~100 x weight that
// largely cancel, plus a few ulp from Eigen's rational tanh. 1e-4 keeps a 6x margin over the
// worst case seen while still catching a real fault (a wrong weight, input or floor moves the
// rate by percent). It is also the bound the README sets for the exact path.
constexpr double kFloatTolerance = 1e-4;

const NeuralMoves& full_model() {
  static const NeuralMoves model = NeuralMoves::load(kModelFile);
  return model;
}

float batch_rate(BatchEvaluator& evaluator, float speed, float accel, float grade) {
  float out = 0.0f;
  evaluator.rates_g_per_s({&speed, 1}, {&accel, 1}, {&grade, 1}, {&out, 1});
  return out;
}

// Expects `body` to throw E with a message holding every one of `parts`.
template <typename E, typename F>
void expect_error(F body, std::initializer_list<std::string> parts) {
  try {
    body();
    ADD_FAILURE() << "no exception thrown";
  } catch (const E& e) {
    const std::string message = e.what();
    for (const auto& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }
}

// A folder of its own for each test that writes files, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("eco_emissions_test_" + std::to_string(::getpid()) + "_" +
                                         info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return path_ / name;
  }

 private:
  fs::path path_;
};

// ---------------------------------------------------------------- reference vectors

TEST(NeuralMovesReference, FullFileHoldsAll99Submodels) {
  EXPECT_EQ(full_model().size(), 99u);
  EXPECT_EQ(full_model().find({SourceType::motorcycle, FuelType::diesel, 2015}), nullptr);
}

// reference_vectors.csv prints its inputs to 6 decimals but its outputs were computed from the
// unrounded inputs, so a row whose output is small and steep can miss 1e-4 relative in any
// float64 evaluation (row 331, motorcycle:gasoline:2015 at 0.0287 g/s, misses by 1.08e-4 also in
// an exactly summed Python evaluation). The bound therefore adds what the rounding of the inputs
// (+-5e-7) can move the output: sum_i |df/dx_i| * 5e-7, with the gradient by central differences.
double input_rounding_allowance(const Submodel& model, const Ambient& ambient, double v, double a,
                                double g) {
  constexpr double kHalfLastDigit = 5e-7;
  constexpr double h = 1e-3;
  const auto f = [&](double dt, double dh, double dv, double da, double dg) {
    return model.raw_output_g_per_s(
        {ambient.temperature_c + dt, ambient.relative_humidity_pct + dh}, v + dv, a + da, g + dg);
  };
  const double slope = std::abs(f(h, 0, 0, 0, 0) - f(-h, 0, 0, 0, 0)) +
                       std::abs(f(0, h, 0, 0, 0) - f(0, -h, 0, 0, 0)) +
                       std::abs(f(0, 0, h, 0, 0) - f(0, 0, -h, 0, 0)) +
                       std::abs(f(0, 0, 0, h, 0) - f(0, 0, 0, -h, 0)) +
                       std::abs(f(0, 0, 0, 0, h) - f(0, 0, 0, 0, -h));
  return slope / (2 * h) * kHalfLastDigit;
}

TEST(NeuralMovesReference, ExactPathMatchesAllReferenceVectors) {
  const csv::Table table = csv::read_file(kDataDir / "reference_vectors.csv");
  ASSERT_EQ(table.size(), 594u);
  double worst_raw = 0.0;
  double worst_floored = 0.0;
  int beyond_relative_bound = 0;
  for (std::size_t row = 0; row < table.size(); ++row) {
    const VehicleClass c =
        vehicle_class_from_ids(static_cast<int>(table.number(row, "source_type_id")),
                               static_cast<int>(table.number(row, "fuel_type_id")),
                               static_cast<int>(table.number(row, "model_year")));
    const Submodel& model = full_model().submodel(c);
    const Ambient ambient{table.number(row, "temperature_C"),
                          table.number(row, "relative_humidity_pct")};
    const double v = table.number(row, "speed_m_per_s");
    const double a = table.number(row, "accel_m_per_s2");
    const double g = table.number(row, "grade_pct");
    const double raw_ref = table.number(row, "raw_output_g_per_s");
    const double floored_ref = table.number(row, "floored_g_per_s");
    const double raw = model.raw_output_g_per_s(ambient, v, a, g);
    const double floored = model.rate_g_per_s(ambient, v, a, g);
    const double allowance = input_rounding_allowance(model, ambient, v, a, g);
    const double denominator = std::max(std::abs(raw_ref), 1e-6);
    EXPECT_LE(std::abs(raw - raw_ref), 1e-4 * denominator + allowance)
        << "line " << row + 2 << " " << to_string(c);
    EXPECT_LE(relative_error(floored, floored_ref), 1e-4)
        << "line " << row + 2 << " " << to_string(c);
    if (relative_error(raw, raw_ref) > 1e-4) {
      ++beyond_relative_bound;
      std::cout << "[ measured ] line " << row + 2 << " " << to_string(c) << ": raw relative error "
                << relative_error(raw, raw_ref) << ", within the input rounding allowance of "
                << allowance / denominator << "\n";
    }
    worst_raw = std::max(worst_raw, relative_error(raw, raw_ref));
    worst_floored = std::max(worst_floored, relative_error(floored, floored_ref));
  }
  EXPECT_LE(beyond_relative_bound, 1);
  std::cout << "[ measured ] exact path, max relative error: raw " << worst_raw << ", floored "
            << worst_floored << "\n";
}

TEST(NeuralMovesReference, FloatBatchMatchesReferenceVectors) {
  const csv::Table table = csv::read_file(kDataDir / "reference_vectors.csv");
  double worst = 0.0;
  for (std::size_t row = 0; row < table.size(); ++row) {
    const VehicleClass c =
        vehicle_class_from_ids(static_cast<int>(table.number(row, "source_type_id")),
                               static_cast<int>(table.number(row, "fuel_type_id")),
                               static_cast<int>(table.number(row, "model_year")));
    BatchEvaluator evaluator(
        full_model().submodel(c),
        {table.number(row, "temperature_C"), table.number(row, "relative_humidity_pct")});
    const float rate = batch_rate(evaluator, static_cast<float>(table.number(row, "speed_m_per_s")),
                                  static_cast<float>(table.number(row, "accel_m_per_s2")),
                                  static_cast<float>(table.number(row, "grade_pct")));
    const double error = relative_error(rate, table.number(row, "floored_g_per_s"));
    EXPECT_LE(error, kFloatTolerance) << "row " << row + 2 << " " << to_string(c);
    worst = std::max(worst, error);
  }
  std::cout << "[ measured ] float batch path vs floored reference, max relative error: " << worst
            << "\n";
}

// Batches of many vehicles, at the sizes the simulator uses, against the exact path one by one.
TEST(NeuralMovesReference, FloatBatchOfManyVehiclesMatchesExactPath) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<float> speed(0.0f, 35.0f);
  std::uniform_real_distribution<float> accel(-5.0f, 5.0f);
  std::uniform_real_distribution<float> grade(-10.0f, 10.0f);
  double worst = 0.0;
  for (const VehicleClass& c : full_model().vehicle_classes()) {
    const Submodel& model = full_model().submodel(c);
    const Ambient ambient{12.5, 65.0};
    BatchEvaluator evaluator(model, ambient, 16);  // smaller than the batch: must grow
    constexpr std::size_t n = 101;
    std::vector<float> v(n), a(n), g(n), out(n);
    for (std::size_t i = 0; i < n; ++i) {
      v[i] = speed(rng);
      a[i] = accel(rng);
      g[i] = grade(rng);
    }
    evaluator.rates_g_per_s(v, a, g, out);
    for (std::size_t i = 0; i < n; ++i) {
      const double exact = model.rate_g_per_s(ambient, v[i], a[i], g[i]);
      const double error = relative_error(out[i], exact);
      EXPECT_LE(error, kFloatTolerance) << to_string(c) << " vehicle " << i;
      worst = std::max(worst, error);
    }
  }
  std::cout << "[ measured ] float batch of 101 vs exact path over 99 classes, max relative "
            << "error: " << worst << "\n";
}

TEST(NeuralMovesReference, SelectiveLoadGivesTheSameSubmodel) {
  const NeuralMoves one = NeuralMoves::load(kModelFile, {&kCar2015, 1});
  ASSERT_EQ(one.size(), 1u);
  const Submodel& a = one.submodel(kCar2015);
  const Submodel& b = full_model().submodel(kCar2015);
  EXPECT_EQ(a.idling_g_per_s(), b.idling_g_per_s());
  EXPECT_EQ(a.raw_output_g_per_s({20, 50}, 13.0, 0.4, 1.0),
            b.raw_output_g_per_s({20, 50}, 13.0, 0.4, 1.0));
  expect_error<EmissionModelError>(
      [&] {
        (void)one.submodel({SourceType::transit_bus, FuelType::diesel, 2010});
      },
      {"transit_bus:diesel:2010", "not loaded"});
}

// ---------------------------------------------------------------- rates

TEST(NeuralMovesRates, IdlingFloorAppliesWhenTheNetworkIsBelowIt) {
  int floored = 0;
  for (const VehicleClass& c : full_model().vehicle_classes()) {
    const Submodel& model = full_model().submodel(c);
    BatchEvaluator evaluator(model, {});
    // Standstill, and hard braking where the network's running-exhaust output drops far down.
    for (const auto& [v, a] : {std::pair{0.0, 0.0}, std::pair{15.0, -4.0}}) {
      const double raw = model.raw_output_g_per_s({}, v, a, 0.0);
      const double rate = model.rate_g_per_s({}, v, a, 0.0);
      const float fast = batch_rate(evaluator, static_cast<float>(v), static_cast<float>(a), 0.0f);
      if (raw < model.idling_g_per_s()) {
        EXPECT_EQ(rate, model.idling_g_per_s()) << to_string(c);
        EXPECT_EQ(fast, static_cast<float>(model.idling_g_per_s())) << to_string(c);
        ++floored;
      } else {
        EXPECT_EQ(rate, raw) << to_string(c);
      }
    }
  }
  EXPECT_GT(floored, 0) << "the floor was never exercised";
}

// The README's sanity numbers for passenger car, gasoline, 2015, 20 deg C, 50 %.
TEST(NeuralMovesRates, PassengerCar2015MatchesReadmeNumbers) {
  const Submodel& car = full_model().submodel(kCar2015);
  const Ambient ambient{20.0, 50.0};
  EXPECT_NEAR(car.rate_g_per_s(ambient, 0.0, 0.0, 0.0), 0.79, 0.79 * 0.05);
  EXPECT_NEAR(car.rate_g_per_s(ambient, 10.0, 0.0, 0.0), 1.7, 1.7 * 0.05);
  EXPECT_NEAR(car.rate_g_per_s(ambient, 10.0, 1.0, 0.0), 4.2, 4.2 * 0.05);
}

TEST(NeuralMovesRates, InputsAreClampedToTheTrainingEnvelope) {
  const Submodel& car = full_model().submodel(kCar2015);
  const Ambient ambient;
  BatchEvaluator evaluator(car, ambient);
  const auto both = [&](double v, double a, double g, double v2, double a2, double g2) {
    EXPECT_EQ(car.rate_g_per_s(ambient, v, a, g), car.rate_g_per_s(ambient, v2, a2, g2));
    EXPECT_EQ(batch_rate(evaluator, float(v), float(a), float(g)),
              batch_rate(evaluator, float(v2), float(a2), float(g2)));
  };
  both(50.0, 0.5, 0.0, 35.0, 0.5, 0.0);
  both(-3.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  both(10.0, 9.0, 0.0, 10.0, 5.0, 0.0);
  both(10.0, -9.0, 0.0, 10.0, -5.0, 0.0);
  both(10.0, 0.0, 40.0, 10.0, 0.0, 25.0);
  both(10.0, 0.0, -40.0, 10.0, 0.0, -25.0);
  // The raw value is not clamped.
  EXPECT_NE(car.raw_output_g_per_s(ambient, 50.0, 0.5, 0.0),
            car.raw_output_g_per_s(ambient, 35.0, 0.5, 0.0));
}

TEST(BatchEvaluator, ChecksLengthsAndAcceptsEmptyBatches) {
  BatchEvaluator evaluator(full_model().submodel(kCar2015), {}, 4);
  std::vector<float> three(3, 1.0f), two(2, 1.0f);
  EXPECT_THROW(evaluator.rates_g_per_s(three, three, two, three), std::invalid_argument);
  EXPECT_THROW(evaluator.rates_g_per_s(three, three, three, two), std::invalid_argument);
  std::vector<float> none;
  EXPECT_NO_THROW(evaluator.rates_g_per_s(none, none, none, none));
}

TEST(BatchEvaluator, AmbientChangesApplyToLaterCalls) {
  const Submodel& car = full_model().submodel(kCar2015);
  BatchEvaluator evaluator(car, {20.0, 50.0});
  evaluator.set_ambient({-5.0, 80.0});
  const double exact = car.rate_g_per_s({-5.0, 80.0}, 12.0, 0.3, 0.0);
  EXPECT_LE(relative_error(batch_rate(evaluator, 12.0f, 0.3f, 0.0f), exact), kFloatTolerance);
  // Growing the scratch keeps the new weather.
  evaluator.reserve(1000);
  EXPECT_LE(relative_error(batch_rate(evaluator, 12.0f, 0.3f, 0.0f), exact), kFloatTolerance);
}

// ---------------------------------------------------------------- loader guards

// A small valid model file: one passenger car submodel whose only non-zero parameter is the
// output bias, so it always says 1.5 g/s.
Json tiny_model(int year = 2015, int source_type = 21, int fuel_type = 1) {
  Json layers = Json::array();
  for (const auto& [outputs, inputs] : {std::pair{64, 5}, std::pair{64, 64}, std::pair{1, 64}}) {
    Json weight = Json::array();
    for (int r = 0; r < outputs; ++r) weight.push_back(std::vector<double>(inputs, 0.0));
    layers.push_back({{"weight", weight}, {"bias", std::vector<double>(outputs, 0.0)}});
  }
  layers[2]["bias"][0] = 1.5;
  return {{"model_year", year},
          {"source_type_id", source_type},
          {"source_type", std::string(source_type_name(static_cast<SourceType>(source_type)))},
          {"fuel_type_id", fuel_type},
          {"fuel_type", std::string(fuel_type_name(static_cast<FuelType>(fuel_type)))},
          {"idling_g_per_s", 0.5},
          {"layers", layers}};
}

Json tiny_file(std::vector<Json> models = {tiny_model()}) {
  return {
      {"name", "test"},
      {"inputs",
       {"temperature_C", "relative_humidity_pct", "speed_m_per_s", "accel_m_per_s2", "grade_pct"}},
      {"layer_weight_layout", "weight[out][in], y = W x + b"},
      {"models", models}};
}

class LoaderGuards : public ::testing::Test {
 protected:
  fs::path write(const Json& file) const { return dir_.write("model.json", file.dump()); }
  fs::path write(const std::string& text) const { return dir_.write("model.json", text); }

  TempDir dir_;
};

TEST_F(LoaderGuards, TinyValidFileLoads) {
  const fs::path file = write(tiny_file());
  const NeuralMoves model = NeuralMoves::load(file);
  ASSERT_EQ(model.size(), 1u);
  EXPECT_EQ(model.submodel(kCar2015).raw_output_g_per_s({}, 3.0, 1.0, 0.0), 1.5);
  EXPECT_EQ(NeuralMoves::load(file, {&kCar2015, 1}).size(), 1u);
}

TEST_F(LoaderGuards, MissingFile) {
  expect_error<EmissionModelError>([&] { NeuralMoves::load(dir_.path() / "absent.json"); },
                                   {"absent.json", "not found"});
}

TEST_F(LoaderGuards, TruncatedJson) {
  const std::string text = tiny_file().dump();
  const fs::path file = write(text.substr(0, text.size() / 2));
  expect_error<EmissionModelError>([&] { NeuralMoves::load(file); },
                                   {file.string(), "not valid JSON"});
  expect_error<EmissionModelError>(
      [&] {
        NeuralMoves::load(file, {&kCar2015, 1});
      },
      {"not valid JSON"});
}

TEST_F(LoaderGuards, SyntaxErrorInsideASubmodelReportsTheWholeFilePosition) {
  std::string text = tiny_file().dump();
  text.insert(text.find("\"idling_g_per_s\""), "]");
  const fs::path file = write(text);
  expect_error<EmissionModelError>(
      [&] { NeuralMoves::load(file); },
      {"not valid JSON", "column " + std::to_string(text.find("]\"idling") + 1)});
}

TEST_F(LoaderGuards, WrongLayerShapes) {
  Json rows_missing = tiny_file();
  rows_missing["models"][0]["layers"][1]["weight"].erase(0);
  expect_error<EmissionModelError>(
      [&] { NeuralMoves::load(write(rows_missing)); },
      {"model year 2015", "source type 21", "fuel 1", "layers[1].weight has 63 rows, expected 64"});

  Json wide_row = tiny_file();
  wide_row["models"][0]["layers"][0]["weight"][3].push_back(0.0);
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(wide_row)); },
                                   {"layers[0].weight[3] has 6 columns, expected 5"});

  Json transposed = tiny_file();
  Json w = Json::array();
  for (int r = 0; r < 5; ++r) w.push_back(std::vector<double>(64, 0.0));
  transposed["models"][0]["layers"][0]["weight"] = w;
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(transposed)); },
                                   {"layers[0].weight has 5 rows, expected 64"});

  Json short_bias = tiny_file();
  short_bias["models"][0]["layers"][2]["bias"] = Json::array();
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(short_bias)); },
                                   {"layers[2].bias has 0 entries, expected 1"});

  Json two_layers = tiny_file();
  two_layers["models"][0]["layers"].erase(2);
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(two_layers)); },
                                   {"array of 3 layers", "got 2 layers"});
}

TEST_F(LoaderGuards, NonFiniteNumbers) {
  Json nan_string = tiny_file();
  nan_string["models"][0]["layers"][1]["weight"][2][7] = "NaN";
  expect_error<EmissionModelError>(
      [&] { NeuralMoves::load(write(nan_string)); },
      {"model year 2015",
       "layers[1].weight[2][7] is the string \"NaN\", expected a finite number"});

  // Beyond double: nlohmann refuses it while parsing.
  std::string text = tiny_file().dump();
  text.replace(text.find("1.5"), 3, "1e999");
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(text)); },
                                   {"not valid JSON", "1e999"});

  // Finite in double but not in the float copy the batch path runs on.
  Json huge = tiny_file();
  huge["models"][0]["layers"][0]["bias"][10] = 1e300;
  expect_error<EmissionModelError>(
      [&] { NeuralMoves::load(write(huge)); },
      {"layers[0].bias[10] = 1e+300", "not a finite number in single precision"});

  Json idle = tiny_file();
  idle["models"][0]["idling_g_per_s"] = -0.1;
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(idle)); },
                                   {"idling_g_per_s = -0.1", "negative"});
}

TEST_F(LoaderGuards, MissingFields) {
  for (const char* name : {"idling_g_per_s", "layers", "fuel_type", "model_year"}) {
    Json file = tiny_file();
    file["models"][0].erase(name);
    expect_error<EmissionModelError>([&] { NeuralMoves::load(write(file)); },
                                     {"models[0]", std::string("missing field '") + name + "'"});
    expect_error<EmissionModelError>(
        [&] {
          NeuralMoves::load(write(file), {&kCar2015, 1});
        },
        {std::string("missing field '") + name + "'"});
  }
  Json no_bias = tiny_file();
  no_bias["models"][0]["layers"][0].erase("bias");
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(no_bias)); },
                                   {"layers[0]: missing field 'bias'"});
  Json no_models = tiny_file();
  no_models.erase("models");
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(no_models)); },
                                   {"missing field 'models'"});
}

TEST_F(LoaderGuards, WrongIdentityOrHeader) {
  Json name_mismatch = tiny_file();
  name_mismatch["models"][0]["source_type"] = "transit_bus";
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(name_mismatch)); },
                                   {"'source_type' is \"transit_bus\"", "passenger_car"});

  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(tiny_file({tiny_model(2031)}))); },
                                   {"models[0]", "model year 2031 is outside 2009-2019"});

  Json fractional_year = tiny_file();
  fractional_year["models"][0]["model_year"] = 2015.5;
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(fractional_year)); },
                                   {"'model_year' is 2015.5, expected a whole number"});

  Json swapped_inputs = tiny_file();
  std::swap(swapped_inputs["inputs"][2], swapped_inputs["inputs"][3]);
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(swapped_inputs)); },
                                   {"'inputs'", "accel_m_per_s2"});

  Json transposed_layout = tiny_file();
  transposed_layout["layer_weight_layout"] = "weight[in][out]";
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(transposed_layout)); },
                                   {"layer_weight_layout"});

  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(std::string("[1, 2]"))); },
                                   {"top level must be an object"});
  expect_error<EmissionModelError>([&] { NeuralMoves::load(write(tiny_file({}))); },
                                   {"no submodels"});
}

TEST_F(LoaderGuards, DuplicateSubmodels) {
  const fs::path file = write(tiny_file({tiny_model(), tiny_model(2016), tiny_model()}));
  expect_error<EmissionModelError>([&] { NeuralMoves::load(file); },
                                   {"models[2] (model year 2015", "duplicate of models[0]"});
  // Also when the duplicate is a class nobody asked for.
  const VehicleClass car2016{SourceType::passenger_car, FuelType::gasoline, 2016};
  expect_error<EmissionModelError>(
      [&] {
        NeuralMoves::load(file, {&car2016, 1});
      },
      {"duplicate of models[0]"});
}

TEST_F(LoaderGuards, SelectiveLoad) {
  Json file = tiny_file({tiny_model(2015), tiny_model(2016), tiny_model(2017)});
  // Only the selected submodels' weights are read: a broken unselected one passes...
  file["models"][1]["layers"][1]["weight"].erase(0);
  const fs::path path = write(file);
  const NeuralMoves one = NeuralMoves::load(path, {&kCar2015, 1});
  EXPECT_EQ(one.size(), 1u);
  EXPECT_EQ(one.vehicle_classes(), std::vector<VehicleClass>{kCar2015});
  // ...and the full load reports it.
  expect_error<EmissionModelError>([&] { NeuralMoves::load(path); },
                                   {"models[1] (model year 2016", "63 rows"});
  // A class the file lacks.
  const VehicleClass diesel{SourceType::passenger_car, FuelType::diesel, 2015};
  expect_error<EmissionModelError>(
      [&] {
        NeuralMoves::load(path, {&diesel, 1});
      },
      {"no submodel for passenger_car:diesel:2015"});
}

TEST_F(LoaderGuards, SelectiveLoadWithIdsAfterTheWeights) {
  // Key order is free in JSON; a file with the weights first still loads, via the full read.
  std::string text = R"({"inputs":["temperature_C","relative_humidity_pct","speed_m_per_s",)"
                     R"("accel_m_per_s2","grade_pct"],"layer_weight_layout":"weight[out][in]",)"
                     R"("models":[)";
  Json model = tiny_model();
  const Json layers = model["layers"];
  model.erase("layers");
  text += R"({"layers":)" + layers.dump() + "," + model.dump().substr(1) + "]}";
  const NeuralMoves loaded = NeuralMoves::load(write(text), {&kCar2015, 1});
  EXPECT_EQ(loaded.submodel(kCar2015).raw_output_g_per_s({}, 0, 0, 0), 1.5);
}

// ---------------------------------------------------------------- JSON layout scan

TEST(JsonLayout, FindsElementsAroundStringsWithBrackets) {
  const std::string text =
      R"( {"a": "x]\"[", "models" : [ {"k": "}]"} , [1, [2]],3 ], "b": {"models": []}} )";
  const auto layout = locate_top_level_array(text, "models");
  ASSERT_TRUE(layout.has_value());
  ASSERT_EQ(layout->elements.size(), 3u);
  const auto part = [&](TextSpan s) { return text.substr(s.begin, s.end - s.begin); };
  EXPECT_EQ(part(layout->elements[0]), R"({"k": "}]"})");
  EXPECT_EQ(part(layout->elements[1]), "[1, [2]]");
  EXPECT_EQ(part(layout->elements[2]), "3");
  EXPECT_EQ(text[layout->array.begin], '[');
  EXPECT_EQ(text[layout->array.end - 1], ']');
}

TEST(JsonLayout, RefusesMisshapenText) {
  for (const char* text :
       {R"({"models": [1, 2)", R"({"models": [1, 2,]})", R"({"models": {}})", R"({"other": []})",
        R"([{"models": []}])", R"({"models": [1]} x)", R"({"models": [1], "models": [2]})",
        R"({"models": [1, , 2]})", R"({"models": [1}])"}) {
    EXPECT_FALSE(locate_top_level_array(text, "models").has_value()) << text;
  }
  EXPECT_TRUE(locate_top_level_array(R"({"models": []})", "models").has_value());
}

// ---------------------------------------------------------------- vehicle classes

TEST(VehicleClass, ParsesSpecs) {
  const VehicleClass car = parse_vehicle_class("passenger_car:gasoline:2015");
  EXPECT_EQ(car.source_type_id(), 21);
  EXPECT_EQ(car.fuel_type_id(), 1);
  EXPECT_EQ(car.model_year, 2015);
  const VehicleClass bus = parse_vehicle_class("transit_bus:diesel:2009");
  EXPECT_EQ(bus.source_type_id(), 42);
  EXPECT_EQ(bus.fuel_type_id(), 2);
  EXPECT_EQ(parse_vehicle_class("motorcycle:gasoline:2019").source_type_id(), 11);
  EXPECT_EQ(parse_vehicle_class("passenger_truck:diesel:2012").source_type_id(), 31);
  EXPECT_EQ(parse_vehicle_class("light_commercial_truck:gasoline:2010").source_type_id(), 32);
  EXPECT_EQ(to_string(bus), "transit_bus:diesel:2009");
  EXPECT_EQ(parse_vehicle_class(to_string(car)), car);
}

TEST(VehicleClass, RefusesBadSpecs) {
  expect_error<VehicleClassError>([] { parse_vehicle_class("car:gas:2015"); },
                                  {"'car:gas:2015'", "unknown source type 'car'", "passenger_car"});
  expect_error<VehicleClassError>([] { parse_vehicle_class("passenger_car:gas:2015"); },
                                  {"unknown fuel 'gas'", "gasoline, diesel"});
  expect_error<VehicleClassError>([] { parse_vehicle_class("passenger_car:gasoline:2030"); },
                                  {"model year 2030 is outside 2009-2019"});
  expect_error<VehicleClassError>([] { parse_vehicle_class("passenger_car:gasoline:2008"); },
                                  {"outside 2009-2019"});
  expect_error<VehicleClassError>([] { parse_vehicle_class("motorcycle:diesel:2015"); },
                                  {"no diesel motorcycle"});
  expect_error<VehicleClassError>([] { parse_vehicle_class("passenger_car:gasoline"); },
                                  {"expected source_type:fuel:model_year"});
  expect_error<VehicleClassError>([] { parse_vehicle_class("passenger_car:gasoline:2015:x"); },
                                  {"expected source_type:fuel:model_year"});
  expect_error<VehicleClassError>([] { parse_vehicle_class("passenger_car:gasoline:20x5"); },
                                  {"'20x5' is not a whole number"});
  expect_error<VehicleClassError>([] { parse_vehicle_class("passenger_car:gasoline:"); },
                                  {"not a whole number"});
  expect_error<VehicleClassError>([] { vehicle_class_from_ids(22, 1, 2015); },
                                  {"unknown MOVES source type id"});
  expect_error<VehicleClassError>([] { vehicle_class_from_ids(21, 3, 2015); },
                                  {"unknown MOVES fuel type id"});
  EXPECT_EQ(vehicle_class_from_ids(32, 2, 2011),
            (VehicleClass{SourceType::light_commercial_truck, FuelType::diesel, 2011}));
}

// ---------------------------------------------------------------- model location and fleet

using eco::test::ScopedEnvironment;

TEST(ModelLocation, EnvironmentOverridesTheCompiledDefault) {
  {
    ScopedEnvironment unset("ECO_NEURALMOVES_DIR", nullptr);
    EXPECT_EQ(default_model_dir(), kDataDir);
  }
  {
    ScopedEnvironment set("ECO_NEURALMOVES_DIR", "/elsewhere/nm");
    EXPECT_EQ(default_model_dir(), fs::path("/elsewhere/nm"));
  }
  {
    ScopedEnvironment empty("ECO_NEURALMOVES_DIR", "");
    EXPECT_EQ(default_model_dir(), kDataDir);
  }
  EXPECT_EQ(model_file("/m"), fs::path("/m/neuralmoves.json"));
}

TEST(FleetConfig, DefaultFileMapsHumanAndAvToPassengerCar2015) {
  ScopedEnvironment unset("ECO_NEURALMOVES_DIR", nullptr);
  const FleetConfig fleet =
      load_fleet_config(fs::path(ECO_SOURCE_DIR) / "configs/emissions/fleet.yaml");
  EXPECT_EQ(fleet.class_for("human"), kCar2015);
  EXPECT_EQ(fleet.class_for("av"), kCar2015);
  EXPECT_EQ(fleet.class_for("some_other_type"), kCar2015);
  EXPECT_EQ(fleet.ambient.temperature_c, 20.0);
  EXPECT_EQ(fleet.ambient.relative_humidity_pct, 50.0);
  EXPECT_FALSE(fleet.model_dir.has_value());
  EXPECT_EQ(fleet.resolved_model_dir(), kDataDir);
  EXPECT_EQ(fleet.classes(), std::vector<VehicleClass>{kCar2015});
}

TEST(FleetConfig, ReadsEveryField) {
  const FleetConfig fleet = parse_fleet_config(
      "ambient: {temperature_c: -5.5, relative_humidity_pct: 80}\n"
      "vehicle_types:\n  bus: transit_bus:diesel:2012\n  car: passenger_car:gasoline:2019\n"
      "model_dir: weights\n",
      "inline.yaml", "/configs");
  EXPECT_EQ(fleet.ambient.temperature_c, -5.5);
  EXPECT_EQ(fleet.ambient.relative_humidity_pct, 80.0);
  EXPECT_EQ(fleet.class_for("bus").source_type, SourceType::transit_bus);
  EXPECT_EQ(fleet.classes().size(), 2u);
  EXPECT_EQ(fleet.resolved_model_dir(), fs::path("/configs/weights"));
  // No default: an unlisted type is an error.
  EXPECT_THROW((void)fleet.class_for("truck"), std::out_of_range);
  // Everything optional: an empty mapping is the built-in defaults.
  const FleetConfig empty = parse_fleet_config("{}", "empty.yaml");
  EXPECT_EQ(empty.ambient.temperature_c, 20.0);
  EXPECT_TRUE(empty.vehicle_types.empty());
}

TEST(FleetConfig, BadKeysAndValuesAreConfigErrors) {
  const auto parse = [](const std::string& text) { return parse_fleet_config(text, "f.yaml"); };
  expect_error<config::ConfigError>([&] { parse("ambiant:\n  temperature_c: 20\n"); },
                                    {"f.yaml", "unknown key 'ambiant'"});
  expect_error<config::ConfigError>([&] { parse("ambient:\n  temperature: 20\n"); },
                                    {"unknown key 'ambient.temperature'"});
  expect_error<config::ConfigError>([&] { parse("ambient:\n  temperature_c: 200\n"); },
                                    {"f.yaml:2", "ambient.temperature_c", "out of range"});
  expect_error<config::ConfigError>([&] { parse("ambient:\n  relative_humidity_pct: wet\n"); },
                                    {"ambient.relative_humidity_pct", "expected a number"});
  expect_error<config::ConfigError>(
      [&] { parse("vehicle_types:\n  av: passenger_car:gas:2015\n"); },
      {"f.yaml:2", "vehicle_types.av", "unknown fuel 'gas'"});
  expect_error<config::ConfigError>([&] { parse("default: motorcycle:diesel:2015\n"); },
                                    {"'default'", "no diesel motorcycle"});
  expect_error<config::ConfigError>([&] { parse("vehicle_types: [human, av]\n"); },
                                    {"vehicle_types", "expected a mapping"});
  expect_error<config::ConfigError>([&] { parse("vehicle_types:\n  av: [1, 2]\n"); },
                                    {"vehicle_types.av", "expected a string"});
  expect_error<config::ConfigError>([&] { parse("model_dir: ''\n"); }, {"model_dir"});
  expect_error<config::ConfigError>([&] { parse("ambient: [\n"); }, {"malformed YAML"});
  expect_error<config::ConfigError>([] { load_fleet_config("/nonexistent/fleet.yaml"); },
                                    {"/nonexistent/fleet.yaml", "cannot be read"});
}

// ---------------------------------------------------------------- driving cycles

DrivingCycle cycle_from(const std::string& text) {
  return driving_cycle_from_table(csv::parse(text, "cycle.csv"));
}

TEST(DrivingCycle, DerivesForwardAccelerations) {
  const DrivingCycle cycle = cycle_from("t,speed_m_s\n0,0\n1,2\n3,8\n4,8\n");
  ASSERT_EQ(cycle.samples.size(), 4u);
  EXPECT_TRUE(cycle.accel_derived);
  EXPECT_EQ(cycle.samples[0].accel_m_per_s2, 2.0);  // (2 - 0) / 1
  EXPECT_EQ(cycle.samples[1].accel_m_per_s2, 3.0);  // (8 - 2) / 2
  EXPECT_EQ(cycle.samples[2].accel_m_per_s2, 0.0);
  EXPECT_EQ(cycle.samples[3].accel_m_per_s2, 0.0);  // repeats the previous
  EXPECT_EQ(cycle.samples[3].grade_pct, 0.0);
}

TEST(DrivingCycle, KeepsGivenAccelerationAndGrade) {
  const DrivingCycle cycle =
      cycle_from("grade_pct,t,accel_m_s2,speed_m_s\n1.5,0,0.25,3\n-2,0.5,-1,3.1\n");
  EXPECT_FALSE(cycle.accel_derived);
  EXPECT_EQ(cycle.samples[0].accel_m_per_s2, 0.25);
  EXPECT_EQ(cycle.samples[1].accel_m_per_s2, -1.0);
  EXPECT_EQ(cycle.samples[1].grade_pct, -2.0);
  EXPECT_EQ(cycle.samples[1].t_s, 0.5);
}

TEST(DrivingCycle, RefusesBadInput) {
  expect_error<csv::CsvError>([] { cycle_from("t,speed_m_s\n0,1\n1,2\n1,3\n"); },
                              {"cycle.csv:4", "column 't'", "not after the previous time"});
  expect_error<csv::CsvError>([] { cycle_from("t,speed_m_s\n0,1\n1,-2\n"); },
                              {"cycle.csv:3", "column 'speed_m_s'", "negative"});
  expect_error<csv::CsvError>([] { cycle_from("t,speed_m_s\n0,1\n1,fast\n"); },
                              {"cycle.csv:3", "column 'speed_m_s'", "'fast'"});
  expect_error<csv::CsvError>([] { cycle_from("t,speed_m_s,accel_m_s2\n0,1,nan\n1,2,0\n"); },
                              {"cycle.csv:2", "column 'accel_m_s2'", "not a finite number"});
  expect_error<csv::CsvError>([] { cycle_from("t,speed_m_s,grade_pct\n0,1,0\n1,2,inf\n"); },
                              {"cycle.csv:3", "column 'grade_pct'"});
  expect_error<csv::CsvError>([] { cycle_from("t,speed_m_s,accel\n0,1,0\n1,2,0\n"); },
                              {"unknown column 'accel'"});
  expect_error<csv::CsvError>([] { cycle_from("t,accel_m_s2\n0,1\n1,2\n"); },
                              {"missing column 'speed_m_s'"});
  expect_error<csv::CsvError>([] { cycle_from("t,speed_m_s\n0,1\n"); }, {"at least two"});
  expect_error<csv::CsvError>([] { cycle_from("t,speed_m_s\n0,1\n1\n"); },
                              {"cycle.csv:3", "1 fields"});
}

TEST(CycleEmissions, ChargesRateTimesTimeToTheNextRow) {
  const Submodel& car = full_model().submodel(kCar2015);
  const DrivingCycle cycle = cycle_from("t,speed_m_s\n0,0\n1,1\n3,5\n3.5,5\n");
  const Ambient ambient{25.0, 40.0};
  const CycleEmissions e = cycle_emissions(cycle, car, ambient);
  ASSERT_EQ(e.steps.size(), 4u);
  const std::vector<double> dt{1.0, 2.0, 0.5, 0.5};
  double total = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const CycleSample& s = cycle.samples[i];
    EXPECT_EQ(e.steps[i].dt_s, dt[i]);
    EXPECT_EQ(e.steps[i].co2_g_per_s,
              car.rate_g_per_s(ambient, s.speed_m_per_s, s.accel_m_per_s2, s.grade_pct));
    EXPECT_EQ(e.steps[i].co2_g, e.steps[i].co2_g_per_s * dt[i]);
    total += e.steps[i].co2_g;
  }
  EXPECT_DOUBLE_EQ(e.total_co2_g, total);
  EXPECT_THROW(cycle_emissions(DrivingCycle{{CycleSample{}}, true}, car, ambient),
               std::invalid_argument);
}

}  // namespace
}  // namespace eco::emissions
