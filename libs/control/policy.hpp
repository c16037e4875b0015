#pragma once
// A driving policy for one AV: perception in, acceleration out. The nominal controller, and
// later the residual (MRTL) and from-scratch (MTL) policies, implement it; the in-process
// evaluation and the deployed policy service call the same objects.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "control/nominal.hpp"
#include "control/perception.hpp"

namespace eco::control {

// One command: the acceleration to apply and, for a residual policy, its two parts
// (accel = limit(nominal + residual)); a non-residual policy reports its whole output as nominal.
struct Decision {
  double accel_m_s2 = 0.0;
  double nominal_m_s2 = 0.0;
  double residual_m_s2 = 0.0;
};

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  // The learned policy's version (its training iteration); 0 for fixed controllers.
  virtual std::uint32_t version() const { return 0; }
  // The command for the next step, already within the safety limits, or none to leave the
  // vehicle to its own driver model for this step.
  virtual std::optional<Decision> decide(const Perception& perception) = 0;
  std::optional<double> acceleration(const Perception& perception) {
    const auto d = decide(perception);
    return d ? std::optional<double>(d->accel_m_s2) : std::nullopt;
  }
};

class NominalPolicy final : public Policy {
 public:
  explicit NominalPolicy(NominalParams params = {}) : params_(params) {}
  std::string name() const override { return "nominal"; }
  std::optional<Decision> decide(const Perception& p) override {
    const NominalAction action = nominal_action(p, params_);
    if (!nominal_commands(action, p, params_)) return std::nullopt;  // v_target = v_IDM
    return Decision{action.accel_m_s2, action.accel_m_s2, 0.0};
  }
  const NominalParams& params() const { return params_; }

 private:
  NominalParams params_;
};

}  // namespace eco::control
