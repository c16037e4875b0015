#include "rl/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "rl/observation.hpp"
#include "sumo/policy_controller.hpp"
#include "sumo/sumo_api.hpp"

namespace eco::rl {
double step_reward(const RewardWeights& w, double v, double co2) {
  double r = w.speed * v + w.co2_g * co2 - w.time_cost;
  if (v < w.stop_threshold_m_s)
    r -= w.stop_penalty * (w.stop_threshold_m_s - v) / w.stop_threshold_m_s;
  return r;
}

RolloutCollector::RolloutCollector(const Actor& actor, RewardWeights weights, double gamma,
                                   const std::string& av_type, double step_s,
                                   const emissions::FleetEmissions& emissions,
                                   std::uint64_t sampler_seed)
    : actor_(actor),
      weights_(weights),
      gamma_(gamma),
      av_type_(av_type),
      fleet_(av_type, step_s, actor.nominal_params().safe_following),
      emissions_(emissions),
      emission_batch_(emissions.make_batch()),
      noise_(sampler_seed),
      workspace_(actor.policy().mean_net().make_workspace()),
      action_(1) {
  batch_.observation_size = kObservationSize;
  batch_.action_size = 1;
  emissions_.group_of(av_type);  // an AV type the fleet file cannot price is refused up front
}

void RolloutCollector::close(const std::string& id, learn::SegmentEnd end,
                             const Eigen::VectorXf& final_observation) {
  const auto it = open_.find(id);
  if (it == open_.end()) return;
  Open& o = it->second;
  for (std::size_t k = 0; k < o.rewards.size(); ++k) {
    batch_.add_step({o.observations.data() + k * kObservationSize, kObservationSize},
                    {o.actions.data() + k, 1}, o.log_probs[k], o.rewards[k]);
    batch_.durations.back() = o.durations[k];
  }
  batch_.end_segment(end, {final_observation.data(), kObservationSize});
  open_.erase(it);
}

void RolloutCollector::before_step(double /*time_s*/) {
  if (!lights_loaded_) {
    lights_.load();
    lights_loaded_ = true;
  }
  const auto ids = fleet_.controllable();
  const std::set<std::string> present(ids.begin(), ids.end());
  // AVs no longer controllable have passed their last signal: their task is over, and with the
  // trip span their segment runs on, the driver model's, until they leave the network.
  const Eigen::VectorXf none = Eigen::VectorXf::Zero(kObservationSize);
  pending_.clear();
  std::vector<std::string> done;
  for (const auto& [id, o] : open_) {
    if (present.contains(id)) continue;
    if (weights_.span == RewardSpan::trip) {
      try {
        pending_.push_back({id, sumo::api().vehicle.getSpeed(id), true});
        crossed_.insert(id);
        continue;
      } catch (const libsumo::TraCIException&) {
        // left the network: the trip is over
      }
    }
    done.push_back(id);
  }
  for (const auto& id : done) {
    close(id, learn::SegmentEnd::terminal, none);
    crossed_.erase(id);
  }
  if (ids.empty()) return;

  const auto spat = lights_.spat(tick_++);
  const double now = sumo::api().simulation.getTime();
  for (const auto& id : ids) {
    const control::Perception p = sumo::perceive_with_spat(id, spat, now);
    const Observed o = observe(p, actor_.nominal_params());
    Driver driver = who_drives(actor_.kind(), p, o.nominal, actor_.nominal_params());
    // An action the fleet does not apply (SUMO's driver model drives at a permissive green) has
    // no consequence to learn from: the step is the driver model's, as in MRTL's IDM mode.
    if (driver == Driver::learner && fleet_.ignores_commands(id)) driver = Driver::model;
    if (driver == Driver::paused) {
      close(id, learn::SegmentEnd::truncated, o.raw);  // control pauses: bootstrap here
      fleet_.apply(id, p, std::nullopt);
      continue;
    }
    if (driver == Driver::model) {
      fleet_.apply(id, p, std::nullopt);
      if (open_.contains(id)) pending_.push_back({id, p.speed_m_s, true});
      continue;
    }
    actor_.normalize(o.raw, input_);
    float log_prob = 0.0F;
    actor_.policy().sample(input_, workspace_, noise_, action_, log_prob);
    const control::Decision d =
        compose(actor_.kind(), o.nominal, action_(0), p.speed_m_s, actor_.nominal_params());
    fleet_.apply(id, p, d.accel_m_s2);
    Open& open = open_[id];
    open.observations.insert(open.observations.end(), o.raw.data(), o.raw.data() + o.raw.size());
    open.actions.push_back(action_(0));
    open.log_probs.push_back(log_prob);
    open.rewards.push_back(0.0F);  // set after the step
    open.durations.push_back(1.0F);
    pending_.push_back({id, p.speed_m_s, false});
    ++decisions_;
  }
}

std::size_t RolloutCollector::emission_group(const std::string& id) {
  const auto it = emission_group_of_.find(id);
  if (it != emission_group_of_.end()) return it->second;
  const std::size_t g = emissions_.group_of(sumo::api().vehicle.getTypeID(id));
  emission_group_of_.emplace(id, g);
  return g;
}

std::vector<double> RolloutCollector::step_rewards(const std::vector<std::string>& ids,
                                                   const std::vector<double>& fallback_speed) {
  const auto& vehicle = sumo::api().vehicle;
  emission_batch_.clear();
  std::vector<double> speed(fallback_speed);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    // A vehicle that left the network within the step keeps its speed and emits nothing more.
    try {
      speed[i] = vehicle.getSpeed(ids[i]);
      emission_batch_.add(emission_group(ids[i]), i, speed[i], vehicle.getAcceleration(ids[i]),
                          0.0);
    } catch (const libsumo::TraCIException&) {
    }
  }
  emission_batch_.evaluate();
  std::vector<double> co2(ids.size(), 0.0);
  for (const auto& r : emission_batch_.results()) co2[r.vehicle] = r.co2_g_per_s;
  std::vector<double> rewards(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    rewards[i] = step_reward(weights_, speed[i], co2[i]);
  }
  return rewards;
}

std::map<std::string, double> RolloutCollector::credit_on_lane(const std::string& lane) {
  const auto& vehicle = sumo::api().vehicle;
  std::vector<std::string> on_lane = sumo::api().lane.getLastStepVehicleIDs(lane);
  // The group each vehicle's reward is pooled in: lane, one; platoon, from the front of the lane
  // back, a new one at each AV, so that the humans ahead of the first AV are in none.
  std::vector<int> group(on_lane.size(), 0);
  int groups = on_lane.empty() ? 0 : 1;
  if (weights_.credit == RewardCredit::platoon) {
    std::vector<std::pair<double, std::string>> by_position;
    for (const auto& id : on_lane) by_position.emplace_back(-vehicle.getLanePosition(id), id);
    std::sort(by_position.begin(), by_position.end());
    groups = 0;
    for (std::size_t k = 0; k < by_position.size(); ++k) {
      on_lane[k] = by_position[k].second;
      if (vehicle.getTypeID(on_lane[k]) == av_type_) ++groups;
      group[k] = groups - 1;
    }
  }
  const std::vector<double> r = step_rewards(on_lane, std::vector<double>(on_lane.size()));
  std::vector<double> sum(groups, 0.0);
  std::vector<int> count(groups, 0);
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (group[k] < 0) continue;
    sum[group[k]] += r[k];
    ++count[group[k]];
  }
  std::map<std::string, double> credited;
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (group[k] >= 0) credited.emplace(on_lane[k], sum[group[k]] / count[group[k]]);
  }
  return credited;
}

void RolloutCollector::share_rewards(const std::vector<std::string>& ids,
                                     std::vector<double>& rewards) {
  std::map<std::string, std::map<std::string, double>> by_lane;  // each lane's, computed once
  for (std::size_t i = 0; i < ids.size(); ++i) {
    std::string lane;
    try {
      lane = sumo::api().vehicle.getLaneID(ids[i]);
    } catch (const libsumo::TraCIException&) {
      continue;  // left the network: its own reward stands
    }
    auto it = by_lane.find(lane);
    if (it == by_lane.end()) it = by_lane.emplace(lane, credit_on_lane(lane)).first;
    const auto credited = it->second.find(ids[i]);
    if (credited != it->second.end()) rewards[i] = credited->second;
  }
}

void RolloutCollector::after_step() {
  fleet_.settle();
  std::vector<std::string> ids;
  std::vector<double> speeds;
  for (const auto& p : pending_) {
    ids.push_back(p.vehicle_id);
    speeds.push_back(p.speed_before);
  }
  std::vector<double> rewards = step_rewards(ids, speeds);
  if (weights_.credit != RewardCredit::ego) share_rewards(ids, rewards);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    Open& o = open_.at(ids[i]);
    if (pending_[i].driver_model) {
      // The span's k-th step (k = its duration so far) is k steps after the decision.
      o.rewards.back() += static_cast<float>(std::pow(gamma_, o.durations.back()) * rewards[i]);
      o.durations.back() += 1.0F;
    } else {
      o.rewards.back() = static_cast<float>(rewards[i]);
    }
  }
  pending_.clear();
}

learn::RolloutBatch RolloutCollector::finish() {
  const auto spat = lights_loaded_ ? lights_.spat(tick_) : std::map<std::string, spat::SpatFrame>{};
  const double now = sumo::api().simulation.getTime();
  std::vector<std::string> ids;
  for (const auto& [id, o] : open_) ids.push_back(id);
  const Eigen::VectorXf none = Eigen::VectorXf::Zero(kObservationSize);
  for (const auto& id : ids) {
    if (crossed_.contains(id)) {
      // Past its line there is no decision state to bootstrap from: the rest of the trip that
      // the episode cuts off is left out.
      close(id, learn::SegmentEnd::terminal, none);
      continue;
    }
    try {
      const control::Perception p = sumo::perceive_with_spat(id, spat, now);
      close(id, learn::SegmentEnd::truncated, observe(p, actor_.nominal_params()).raw);
    } catch (const libsumo::TraCIException&) {
      close(id, learn::SegmentEnd::terminal, none);
    }
  }
  crossed_.clear();
  return std::move(batch_);
}

}  // namespace eco::rl
