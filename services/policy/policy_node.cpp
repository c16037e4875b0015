#include "policy_node.hpp"

#include <unistd.h>

#include <array>
#include <iostream>
#include <limits>
#include <string>

#include "control/nominal_config.hpp"
#include "dds/topics.hpp"
#include "learn/policy_file.hpp"
#include "rl/actor.hpp"
#include "service/runtime.hpp"
#include "service/service_config.hpp"
#include "v2x/convert.hpp"

namespace eco::policy_service {
namespace {

// The pass-through policy: every AV keeps its own driver model (the IDM baseline, deployed).
class PassThrough final : public control::Policy {
 public:
  std::string name() const override { return "idm"; }
  std::optional<control::Decision> decide(const control::Perception&) override {
    return std::nullopt;
  }
};

// Host and process: unique among the policies of a deployment, on one host or several.
std::string instance_name() {
  std::array<char, 256> host{};
  if (::gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
  return "eco-policy@" + std::string(host.data()) + ":" + std::to_string(::getpid());
}

}  // namespace

PolicyConfig load_policy_config(const std::filesystem::path& file) {
  const config::Section root = config::load_file(file);
  PolicyConfig c;
  c.dds = service::read_dds_options(root, "eco-policy");
  c.method = root.choice_or("method", {"nominal", "idm", "mrtl", "mtl"}, "nominal");
  if (root.has("policy_file"))
    c.policy_file = service::config_relative(root, root.text("policy_file"));
  c.follow_run = root.text_or("follow_run", "");
  const double step = root.number_or("step_s", {0.05, 2.0}, 0.5);
  c.spat_wait_ms = static_cast<int>(root.integer_or("spat_wait_ms", {0, 10000}, 40));
  c.max_spat_age_s = root.number_or("max_spat_age_s", {0.0, 60.0}, c.max_spat_age_s);
  c.nominal = control::read_nominal_params(root.section_or_empty("nominal"), step);
  if ((c.method == "mrtl" || c.method == "mtl") && !root.has("policy_file")) {
    throw root.error("policy_file", "method " + c.method + " needs a trained policy file");
  }
  root.reject_unknown_keys();
  return c;
}

// The configured policy; a learned one from its file, refused if the file holds another kind.
std::unique_ptr<control::Policy> make_policy(const PolicyConfig& c) {
  if (c.method == "idm") return std::make_unique<PassThrough>();
  if (c.method == "nominal") return std::make_unique<control::NominalPolicy>(c.nominal);
  const learn::PolicyBundle bundle = learn::load_policy_file(c.policy_file);
  if (bundle.kind != c.method) {
    throw std::runtime_error(c.policy_file.string() + " holds a " + bundle.kind +
                             " policy, the config asks for " + c.method);
  }
  return std::make_unique<rl::LearnedPolicy>(rl::Actor::from_bundle(bundle, c.nominal),
                                             static_cast<std::uint32_t>(bundle.policy_version));
}

PolicyNode::PolicyNode(const PolicyConfig& config, VehicleFilter filter)
    : config_(config),
      filter_(std::move(filter)),
      policy_(make_policy(config)),
      participant_(config.dds),
      perception_(participant_, dds::topics::kPerception, dds::Delivery::on_arrival),
      spat_(participant_, dds::topics::kSpat, dds::Delivery::on_arrival),
      commands_(participant_, dds::topics::kCommand),
      instance_(instance_name()) {
  if (!config_.follow_run.empty()) weights_.emplace(participant_, dds::topics::kPolicyWeights);
}

void PolicyNode::absorb_weights() {
  if (!weights_) return;
  for (const auto& w : weights_->take()) {
    if (w.run_id() != config_.follow_run || w.version() <= policy_->version()) continue;
    const std::string name = "version " + std::to_string(w.version()) + " of run " + w.run_id();
    try {
      const auto& bytes = w.policy_file();
      const learn::PolicyBundle bundle = learn::decode_policy(
          std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), name);
      if (bundle.kind != config_.method) throw std::runtime_error("a " + bundle.kind + " policy");
      policy_ = std::make_unique<rl::LearnedPolicy>(rl::Actor::from_bundle(bundle, config_.nominal),
                                                    w.version());
      std::cerr << "eco-policy: now driving with " << name << "\n";
    } catch (const std::exception& e) {
      // The last good policy keeps driving.
      std::cerr << "eco-policy: refused " << name << ": " << e.what() << "\n";
    }
  }
}

void PolicyNode::absorb_spat() {
  for (const auto& m : spat_.take()) {
    spat::SpatFrame frame;
    if (const auto why = v2x::from_message(m, frame)) {
      if (rejected_++ % 100 == 0) std::cerr << "eco-policy: refused SPaT: " << *why << "\n";
      continue;
    }
    auto& held = recent_spat_[frame.intersection_id];
    held[frame.tick] = std::move(frame);
    while (held.size() > 16) held.erase(held.begin());
  }
}

void PolicyNode::serve_tick(const eco_msgs::v2x::PerceptionFrame& frame) {
  const std::uint64_t tick = frame.tick();
  if (frame.episode_id() == episode_id_ && last_answer_ && last_answer_->tick() == tick) {
    // The simulator sent the tick again: the answer may have been lost. The same answer: a tick
    // is decided once.
    commands_.write(*last_answer_);
    return;
  }
  if (frame.episode_id() != episode_id_) {
    // A new episode: the SPaT held belongs to the old one, except frames of this episode's
    // first ticks that may have arrived before its first perception. Keep those no newer than
    // this tick.
    episode_id_ = frame.episode_id();
    last_answer_.reset();
    for (auto& [id, frames] : recent_spat_) {
      std::erase_if(frames, [&](const auto& f) { return f.first > tick; });
    }
  }
  std::vector<sumo::LocalPerception> served;
  for (const auto& m : frame.perceptions()) {
    if (!filter_.serves(m.vehicle_id())) continue;
    sumo::LocalPerception p;
    if (const auto why = v2x::from_message(m, p)) {
      if (rejected_++ % 100 == 0) std::cerr << "eco-policy: refused perception: " << *why << "\n";
      continue;
    }
    served.push_back(std::move(p));
  }
  if (served.empty()) return;
  // The tick's SPaT comes from eco-spat, over another topic, computed from the signal states
  // published just before this frame: give it a moment to arrive.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(config_.spat_wait_ms);
  const auto spat_complete = [&] {
    for (const auto& p : served) {
      if (p.intersection_id.empty()) continue;
      const auto s = recent_spat_.find(p.intersection_id);
      if (s == recent_spat_.end() || !s->second.contains(tick)) return false;
    }
    return true;
  };
  absorb_spat();
  while (!spat_complete()) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds(0)) break;
    spat_.wait(left);
    absorb_spat();
  }
  eco_msgs::control::CommandBatch batch;
  batch.policy_instance(instance_);
  batch.tick(tick);
  for (auto& local : served) {
    bool stale = false;
    if (!local.intersection_id.empty()) {
      // Without a usable SPaT, or without its signal group in it, the AV drives without a
      // signal (nominal: IDM).
      if (const spat::SpatFrame* spat = usable_spat(local.intersection_id, tick, stale)) {
        control::join_spat(local.perception, *spat, local.signal_group, frame.time_s());
      } else {
        ++without_spat_;
      }
    }
    const std::optional<control::Decision> a = policy_->decide(local.perception);
    eco_msgs::control::ActuationCommand& c = batch.commands().emplace_back();
    c.vehicle_id(local.vehicle_id);
    c.tick(tick);
    if (stale) ++stale_spat_;
    c.stale_spat(stale);
    c.defer(!a.has_value());
    const control::Decision d = a.value_or(control::Decision{});
    c.accel_m_s2(d.accel_m_s2);
    c.nominal_m_s2(d.nominal_m_s2);
    c.residual_m_s2(d.residual_m_s2);
    c.policy(policy_->name());
    c.policy_version(policy_->version());
    ++commands_sent_;
    vehicles_served_.insert(local.vehicle_id);
  }
  commands_.write(batch);
  last_answer_ = std::move(batch);
}

const spat::SpatFrame* PolicyNode::usable_spat(const std::string& intersection, std::uint64_t tick,
                                               bool& stale) {
  const auto s = recent_spat_.find(intersection);
  const spat::SpatFrame* frame = nullptr;
  double age_s = std::numeric_limits<double>::infinity();
  stale = true;
  if (s != recent_spat_.end() && !s->second.empty()) {
    // This tick's SPaT, else the newest held (SPaT is a best-effort broadcast).
    const auto exact = s->second.find(tick);
    const auto& [frame_tick, newest] = exact != s->second.end() ? *exact : *s->second.rbegin();
    stale = exact == s->second.end();
    age_s =
        frame_tick <= tick ? static_cast<double>(tick - frame_tick) * config_.nominal.step_s : 0.0;
    frame = &newest;
  }
  const bool usable = frame != nullptr && age_s <= config_.max_spat_age_s;
  if (!usable && spat_lost_.insert(intersection).second) {
    std::cerr << "eco-policy: SPaT of intersection " << intersection << " is "
              << (frame ? "stale (" + std::to_string(age_s) + " s old)" : std::string("missing"))
              << " at tick " << tick
              << ": its AVs drive without it (nominal: IDM) until it returns\n";
  } else if (usable && spat_lost_.erase(intersection) > 0) {
    spat_seen_.insert(intersection);
    std::cerr << "eco-policy: SPaT of intersection " << intersection << " is back at tick " << tick
              << "\n";
  } else if (usable && spat_seen_.insert(intersection).second) {
    std::cerr << "eco-policy: SPaT of intersection " << intersection << " received at tick " << tick
              << "\n";
  }
  return usable ? frame : nullptr;
}

void PolicyNode::run(const std::filesystem::path& health_file) {
  service::HealthFile health(health_file);
  while (!service::stop_requested()) {
    health.beat();
    simulators_.update(perception_.matched());
    spat_services_.update(spat_.matched());
    if (!perception_.wait(std::chrono::milliseconds(200))) {
      absorb_spat();
      continue;
    }
    // New weights take over between ticks, never within one.
    absorb_weights();
    for (const auto& frame : perception_.take()) serve_tick(frame);
  }
  std::cerr << "eco-policy: sent " << commands_sent_ << " commands to " << vehicles_served_.size()
            << " AVs; " << stale_spat_ << " with stale SPaT, " << without_spat_ << " without SPaT, "
            << rejected_ << " inputs refused\n";
}

}  // namespace eco::policy_service
