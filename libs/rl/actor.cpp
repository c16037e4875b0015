#include "rl/actor.hpp"

#include <stdexcept>

#include "control/nominal_config.hpp"
#include "rl/observation.hpp"

namespace eco::rl {

PolicyKind parse_policy_kind(std::string_view text) {
  if (text == "mrtl") return PolicyKind::mrtl;
  if (text == "mtl") return PolicyKind::mtl;
  throw std::invalid_argument("policy kind '" + std::string(text) + "' is not mrtl or mtl");
}

std::string_view to_string(PolicyKind kind) { return kind == PolicyKind::mrtl ? "mrtl" : "mtl"; }

Driver who_drives(PolicyKind kind, const control::Perception& p,
                  const control::NominalAction& nominal, const control::NominalParams& params) {
  if (!p.signal || p.needs_lane_change) return Driver::paused;
  if (kind == PolicyKind::mrtl && !control::nominal_commands(nominal, p, params)) {
    return Driver::model;
  }
  return Driver::learner;
}

Observed observe(const control::Perception& p, const control::NominalParams& params) {
  Observed o{control::nominal_action(p, params), Eigen::VectorXf(kObservationSize)};
  encode_observation(p, o.nominal, {o.raw.data(), static_cast<std::size_t>(o.raw.size())});
  return o;
}

control::Decision compose(PolicyKind kind, const control::NominalAction& nominal, float output,
                          double speed_m_s, const control::NominalParams& params) {
  const double learned = static_cast<double>(output);
  const double base = kind == PolicyKind::mrtl ? nominal.accel_m_s2 : 0.0;
  const double accel = control::limit_acceleration(base + learned, speed_m_s, params);
  return {accel, base, accel - base};
}

Actor::Actor(PolicyKind kind, learn::GaussianPolicy policy, learn::ObservationNormalizer normalizer,
             control::NominalParams params)
    : kind_(kind), policy_(std::move(policy)), normalizer_(std::move(normalizer)), params_(params) {
  if (policy_.observation_size() != kObservationSize || policy_.action_size() != 1) {
    throw std::invalid_argument("policy maps " + std::to_string(policy_.observation_size()) +
                                " inputs to " + std::to_string(policy_.action_size()) +
                                " outputs; the eco-driving MDP has " +
                                std::to_string(kObservationSize) + " inputs and 1 output");
  }
  if (normalizer_.size() != kObservationSize) {
    throw std::invalid_argument("observation normaliser of size " +
                                std::to_string(normalizer_.size()) + ", expected " +
                                std::to_string(kObservationSize));
  }
}

Actor Actor::from_bundle(const learn::PolicyBundle& bundle, control::NominalParams params) {
  // What the policy learned is tied to the nominal controller it was trained on: MRTL adds to
  // its acceleration, and both kinds observe it.
  const PolicyKind kind = parse_policy_kind(bundle.kind);
  if (!bundle.nominal.empty()) {
    std::string trained = bundle.nominal;
    std::string here = control::describe_nominal(params);
    if (kind == PolicyKind::mtl) {  // who drives in IDM mode is no concern of a policy from scratch
      trained = control::observed_nominal(trained);
      here = control::observed_nominal(here);
    }
    const std::string differs = control::nominal_differences(trained, here);
    if (!differs.empty()) {
      throw std::invalid_argument("the policy was trained on another nominal controller (" +
                                  differs + ")");
    }
  }
  return Actor(kind, bundle.actor, bundle.normalizer, params);
}

void Actor::normalize(const Eigen::VectorXf& raw, Eigen::VectorXf& out) const {
  out.resize(raw.size());
  normalizer_.normalize(raw, out);
}

LearnedPolicy::LearnedPolicy(Actor actor, std::uint32_t version)
    : actor_(std::move(actor)),
      version_(version),
      workspace_(actor_.policy().mean_net().make_workspace()) {}

std::optional<control::Decision> LearnedPolicy::decide(const control::Perception& p) {
  const Observed o = observe(p, actor_.nominal_params());
  if (who_drives(actor_.kind(), p, o.nominal, actor_.nominal_params()) != Driver::learner) {
    return std::nullopt;
  }
  actor_.normalize(o.raw, input_);
  const float out = actor_.policy().mean(input_, workspace_)(0);
  return compose(actor_.kind(), o.nominal, out, p.speed_m_s, actor_.nominal_params());
}

}  // namespace eco::rl
