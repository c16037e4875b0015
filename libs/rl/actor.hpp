#pragma once
// The learned part of an AV's driving, shared by the rollout workers (which sample from it), the
// in-process evaluation and the deployed eco-policy (which act with its mean): when the learner
// acts, how its raw observation is formed and normalised, and how the network's output becomes
// an acceleration.
//   MRTL: a = limit(a_nominal(s, c) + f_θ(s, c))   (the residual on Algorithm 1)
//   MTL:  a = limit(f_θ(s, c))                      (multi-task RL from scratch)
// with f_θ in m/s².
// Who drives an AV at a step. Without a signal ahead or while a lane change is due its own driver
// model does, for both learners (control pauses). MRTL also leaves the vehicle to its driver
// model wherever the nominal controller does (control::nominal_commands: by default its whole
// IDM mode, queued or the green out of reach): the paper's v_target = v_IDM is then SUMO's own
// IDM, which no command reproduces — commanding our IDM there instead, queued AVs included
// (through the AVs' safety layer, zero residual), measured +7.7 % CO2 and −47 % throughput
// against IDM on 60 training approaches at 100 % (the nominal: −0.1 %, −0.9 %), the loss on
// approaches with two or three lanes (throughput −38 % to −87 %; one lane: −4 % to +0.4 %),
// where commanded AVs do not open the gap a lane-changer waits for (seen over TraCI: a vehicle
// bound for the left-turn lane stood 250 s at its lane's end, holding up the lane). So an
// untrained MRTL policy is exactly the nominal one, and the residual acts where the nominal
// commands.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

#include "control/nominal.hpp"
#include "control/policy.hpp"
#include "learn/gaussian_policy.hpp"
#include "learn/observation_normalizer.hpp"
#include "learn/policy_file.hpp"

namespace eco::rl {

enum class PolicyKind { mrtl, mtl };
PolicyKind parse_policy_kind(std::string_view text);  // throws std::invalid_argument
std::string_view to_string(PolicyKind kind);

enum class Driver {
  paused,  // control pauses: the driver model drives, the AV's segment is cut (truncated)
  model,   // MRTL in the nominal's IDM mode: the driver model drives, the segment goes on
  learner  // the policy commands
};
Driver who_drives(PolicyKind kind, const control::Perception& perception,
                  const control::NominalAction& nominal, const control::NominalParams& params);

// The raw (unnormalised) observation and the nominal action it was built with.
struct Observed {
  control::NominalAction nominal;
  Eigen::VectorXf raw;
};
Observed observe(const control::Perception& perception, const control::NominalParams& params);

// The command for a network output (one value per AV).
control::Decision compose(PolicyKind kind, const control::NominalAction& nominal, float output,
                          double speed_m_s, const control::NominalParams& params);

// A trained actor with its normaliser: everything needed to drive from a perception.
class Actor {
 public:
  Actor(PolicyKind kind, learn::GaussianPolicy policy, learn::ObservationNormalizer normalizer,
        control::NominalParams params);
  // Throws std::invalid_argument when the bundle records another nominal controller than
  // `params` (learn::PolicyBundle::nominal).
  static Actor from_bundle(const learn::PolicyBundle& bundle, control::NominalParams params);

  PolicyKind kind() const { return kind_; }
  const learn::GaussianPolicy& policy() const { return policy_; }
  const learn::ObservationNormalizer& normalizer() const { return normalizer_; }
  const control::NominalParams& nominal_params() const { return params_; }

  // Normalised policy input for a raw observation.
  void normalize(const Eigen::VectorXf& raw, Eigen::VectorXf& out) const;

 private:
  PolicyKind kind_;
  learn::GaussianPolicy policy_;
  learn::ObservationNormalizer normalizer_;
  control::NominalParams params_;
};

// The deterministic policy (the Gaussian's mean) as a control::Policy.
class LearnedPolicy final : public control::Policy {
 public:
  LearnedPolicy(Actor actor, std::uint32_t version);
  std::string name() const override { return std::string(to_string(actor_.kind())); }
  std::uint32_t version() const override { return version_; }
  std::optional<control::Decision> decide(const control::Perception& perception) override;

 private:
  Actor actor_;
  std::uint32_t version_;
  learn::MlpWorkspace workspace_;
  Eigen::VectorXf input_;
};

}  // namespace eco::rl
