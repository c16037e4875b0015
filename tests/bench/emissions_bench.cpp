// Cost of the emission model on the simulator's hot path (batch of vehicles per step), of the
// exact single-sample path the CLI uses, and of start-up (loading all submodels or one).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "emissions/batch_evaluator.hpp"
#include "emissions/model_location.hpp"
#include "emissions/neural_moves.hpp"

namespace {

namespace em = eco::emissions;

const em::VehicleClass kCar2015{em::SourceType::passenger_car, em::FuelType::gasoline, 2015};

const em::NeuralMoves& car_model() {
  static const em::NeuralMoves model =
      em::NeuralMoves::load(em::model_file(em::default_model_dir()), {&kCar2015, 1});
  return model;
}

// Operating points spread over the envelope, so the numbers are not those of one warm input.
struct Vehicles {
  explicit Vehicles(std::size_t n) : speed(n), accel(n), grade(n), rate(n) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> v(0.0f, 30.0f), a(-3.0f, 3.0f), g(-5.0f, 5.0f);
    for (std::size_t i = 0; i < n; ++i) {
      speed[i] = v(rng);
      accel[i] = a(rng);
      grade[i] = g(rng);
    }
  }
  std::vector<float> speed, accel, grade, rate;
};

// time_per_vehicle: the time of one call divided by the batch size, in seconds with an SI
// prefix (e.g. 430n = 430 ns).
void BM_BatchRates(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  em::BatchEvaluator evaluator(car_model().submodel(kCar2015), {20.0, 50.0}, n);
  Vehicles vehicles(n);
  for (auto _ : state) {
    evaluator.rates_g_per_s(vehicles.speed, vehicles.accel, vehicles.grade, vehicles.rate);
    benchmark::DoNotOptimize(vehicles.rate.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["time_per_vehicle"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}
BENCHMARK(BM_BatchRates)->Arg(1)->Arg(10)->Arg(100)->Arg(1000);

void BM_ExactRate(benchmark::State& state) {
  const em::Submodel& car = car_model().submodel(kCar2015);
  Vehicles vehicles(256);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        car.rate_g_per_s({20.0, 50.0}, vehicles.speed[i], vehicles.accel[i], vehicles.grade[i]));
    i = (i + 1) % vehicles.speed.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ExactRate);

void BM_LoadAllSubmodels(benchmark::State& state) {
  const auto file = em::model_file(em::default_model_dir());
  for (auto _ : state) benchmark::DoNotOptimize(em::NeuralMoves::load(file).size());
}
BENCHMARK(BM_LoadAllSubmodels)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_LoadOneClass(benchmark::State& state) {
  const auto file = em::model_file(em::default_model_dir());
  for (auto _ : state) {
    benchmark::DoNotOptimize(em::NeuralMoves::load(file, {&kCar2015, 1}).size());
  }
}
BENCHMARK(BM_LoadOneClass)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
