#pragma once
// The simulator's hot path: CO2 rates of many vehicles of one class at once, in float, one
// matrix product per layer with Eigen's vectorised tanh. About 100 vehicles per 0.5 s step over
// millions of steps, so after the first call of a given size it allocates nothing.
#include <cstddef>
#include <span>

#include "emissions/network.hpp"
#include "emissions/operating_point.hpp"
#include "emissions/submodel.hpp"

namespace eco::emissions {

// Not thread-safe: it owns the scratch matrices its calls write. Give each thread its own
// evaluator; they may share the Submodel, which is immutable. The Submodel (and so the
// NeuralMoves set holding it) must outlive the evaluator.
class BatchEvaluator {
 public:
  // `capacity`: how many vehicles to size the scratch for up front.
  BatchEvaluator(const Submodel& submodel, const Ambient& ambient, std::size_t capacity = 128);

  // CO2 rates in g/s of speed.size() vehicles into `out`, clamped to the training envelope and
  // floored at idling like Submodel::rate_g_per_s (to float precision). All spans must have the
  // same length (std::invalid_argument otherwise) and hold finite values. Grows the scratch, and
  // so allocates, only when called with more vehicles than ever before.
  void rates_g_per_s(std::span<const float> speed_m_per_s, std::span<const float> accel_m_per_s2,
                     std::span<const float> grade_pct, std::span<float> out);

  // Changes the weather for later calls.
  void set_ambient(const Ambient& ambient);
  const Ambient& ambient() const { return ambient_; }
  const Submodel& submodel() const { return *submodel_; }

  // Sizes the scratch for `vehicles` vehicles so the next calls do not allocate.
  void reserve(std::size_t vehicles);

 private:
  const Submodel* submodel_;
  Ambient ambient_;
  Network<float>::Inputs x_;
  Network<float>::Hidden h1_;
  Network<float>::Hidden h2_;
};

}  // namespace eco::emissions
