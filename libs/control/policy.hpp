#pragma once
// A driving policy for one AV: perception in, acceleration out. The nominal controller, and
// later the residual (MRTL) and from-scratch (MTL) policies, implement it; the in-process
// evaluation and the deployed policy service call the same objects.
#include <memory>
#include <optional>
#include <string>

#include "control/nominal.hpp"
#include "control/perception.hpp"

namespace eco::control {

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  // The acceleration to apply over the next step, already within the safety limits, or none to
  // leave the vehicle to its own driver model for this step.
  virtual std::optional<double> acceleration(const Perception& perception) = 0;
};

class NominalPolicy final : public Policy {
 public:
  explicit NominalPolicy(NominalParams params = {}) : params_(params) {}
  std::string name() const override { return "nominal"; }
  std::optional<double> acceleration(const Perception& p) override {
    const NominalAction action = nominal_action(p, params_);
    if (action.mode == NominalMode::idm) return std::nullopt;  // v_target = v_IDM
    return action.accel_m_s2;
  }
  const NominalParams& params() const { return params_; }

 private:
  NominalParams params_;
};

}  // namespace eco::control
