#include "emissions/batch_evaluator.hpp"

#include <stdexcept>

namespace eco::emissions {

BatchEvaluator::BatchEvaluator(const Submodel& submodel, const Ambient& ambient,
                               std::size_t capacity)
    : submodel_(&submodel), ambient_(ambient) {
  reserve(capacity);
}

void BatchEvaluator::reserve(std::size_t vehicles) {
  const auto columns = static_cast<Eigen::Index>(vehicles);
  if (columns <= x_.cols()) return;
  x_.resize(Eigen::NoChange, columns);
  h1_.resize(Eigen::NoChange, columns);
  h2_.resize(Eigen::NoChange, columns);
  // The weather rows are the same for every vehicle, so they are written here and in
  // set_ambient() rather than on every call.
  set_ambient(ambient_);
}

void BatchEvaluator::set_ambient(const Ambient& ambient) {
  ambient_ = ambient;
  x_.row(kTemperatureInput).setConstant(static_cast<float>(ambient.temperature_c));
  x_.row(kHumidityInput).setConstant(static_cast<float>(ambient.relative_humidity_pct));
}

void BatchEvaluator::rates_g_per_s(std::span<const float> speed_m_per_s,
                                   std::span<const float> accel_m_per_s2,
                                   std::span<const float> grade_pct, std::span<float> out) {
  const std::size_t n = speed_m_per_s.size();
  if (accel_m_per_s2.size() != n || grade_pct.size() != n || out.size() != n) {
    throw std::invalid_argument(
        "BatchEvaluator::rates_g_per_s: speed, accel, grade and out differ in length");
  }
  if (n == 0) return;
  reserve(n);
  const auto columns = static_cast<Eigen::Index>(n);
  using Row = Eigen::Map<const Eigen::Array<float, 1, Eigen::Dynamic>>;
  x_.row(kSpeedInput).head(columns) = Row(speed_m_per_s.data(), columns)
                                          .max(static_cast<float>(kMinSpeedMPerS))
                                          .min(static_cast<float>(kMaxSpeedMPerS))
                                          .matrix();
  x_.row(kAccelInput).head(columns) = Row(accel_m_per_s2.data(), columns)
                                          .max(static_cast<float>(kMinAccelMPerS2))
                                          .min(static_cast<float>(kMaxAccelMPerS2))
                                          .matrix();
  x_.row(kGradeInput).head(columns) = Row(grade_pct.data(), columns)
                                          .max(static_cast<float>(kMinGradePct))
                                          .min(static_cast<float>(kMaxGradePct))
                                          .matrix();
  Eigen::Map<Network<float>::Outputs> rates(out.data(), columns);
  submodel_->fast_network().forward(x_.leftCols(columns), h1_.leftCols(columns),
                                    h2_.leftCols(columns), rates);
  rates = rates.cwiseMax(static_cast<float>(submodel_->idling_g_per_s()));
}

}  // namespace eco::emissions
