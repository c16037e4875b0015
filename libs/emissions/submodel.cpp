#include "emissions/submodel.hpp"

namespace eco::emissions {

Submodel::Submodel(VehicleClass vehicle_class, double idling_g_per_s,
                   const Network<double>& network)
    : vehicle_class_(vehicle_class),
      idling_g_per_s_(idling_g_per_s),
      exact_(network),
      fast_(network.cast<float>()) {}

double Submodel::raw_output_g_per_s(const Ambient& ambient, double speed_m_per_s,
                                    double accel_m_per_s2, double grade_pct) const {
  // A batch of one: fixed-size storage on the stack, so the exact path never allocates either.
  Eigen::Matrix<double, Network<double>::kInputs, 1> x;
  x(kTemperatureInput) = ambient.temperature_c;
  x(kHumidityInput) = ambient.relative_humidity_pct;
  x(kSpeedInput) = speed_m_per_s;
  x(kAccelInput) = accel_m_per_s2;
  x(kGradeInput) = grade_pct;
  Eigen::Matrix<double, Network<double>::kHidden, 1> h1;
  Eigen::Matrix<double, Network<double>::kHidden, 1> h2;
  Eigen::Matrix<double, 1, 1> y;
  exact_.forward(x, h1, h2, y);
  return y(0);
}

double Submodel::rate_g_per_s(const Ambient& ambient, double speed_m_per_s, double accel_m_per_s2,
                              double grade_pct) const {
  const double raw = raw_output_g_per_s(ambient, clamp_speed(speed_m_per_s),
                                        clamp_accel(accel_m_per_s2), clamp_grade(grade_pct));
  return std::max(raw, idling_g_per_s_);
}

}  // namespace eco::emissions
