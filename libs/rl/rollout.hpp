#pragma once
// One training episode's experience: the AVs sample their actions from the actor's Gaussian
// (seeded), and each AV's consecutive controlled steps become one segment of the batch with the
// paper's reward r_i = w_speed · v_i + w_co2 · e_i (e_i in g/s, NeuralMOVES). A segment ends
// terminal when the AV passes its last signal (its task is done) and truncated where control
// pauses (a lane change, the signal out of sight) or the episode ends, so the critic bootstraps
// there. With RewardSpan::trip the AV's last decision before its line also carries the rest of
// its trip (the driver model's steps to the network's exit), and the segment ends there.
// Observations in the batch are raw: the trainer normalises them with the normaliser the actor
// used, then folds them into the next version's normaliser.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "emissions/fleet_emissions.hpp"
#include "learn/normal.hpp"
#include "learn/rollout_batch.hpp"
#include "rl/actor.hpp"
#include "sumo/av_fleet.hpp"
#include "sumo/episode.hpp"
#include "sumo/traffic_lights.hpp"

namespace eco::rl {

// Whose driving an AV's reward measures. ego: its own (the paper's r_i). lane: the mean of
// r_j over every vehicle on its lane at that step, humans included (the "fleet reward" of the
// authors' IntersectionZoo benchmark): an AV is charged for the stops and accelerations it causes
// behind it, which the ego reward leaves out, and also for the driving ahead of it, which it does
// not cause. platoon: the mean over the AV and the humans behind it on its lane up to the next
// AV, the vehicles it leads; with every vehicle an AV it is the ego reward.
enum class RewardCredit { ego, lane, platoon };

// How far an AV's rewards reach. stop_line: until it passes its last signal, where its task ends.
// trip: on to the network's exit, booked to its last decision, so that the acceleration back to
// the speed limit after a slow crossing, which the evaluation's CO2 per vehicle counts, is
// charged to the driving that caused it.
enum class RewardSpan { stop_line, trip };

struct RewardWeights {
  double speed = 1.0;    // per m/s
  double co2_g = -7.57;  // per g/s of CO2 (the paper's w1)
  // Per step below stop_threshold: − stop_penalty · (threshold − v) / threshold (IntersectionZoo's
  // stop penalty; 0 leaves the paper's reward).
  double stop_penalty = 0.0;
  double stop_threshold_m_s = 1.0;
  // Per step: − time_cost, a cost per second the AV spends before the end of its span. An AV's
  // rewards end at its stop line, so its speed rewards add up to the distance it drove there
  // however fast it went: without this only discounting values its time, and that favours
  // putting the cost of a trip off by driving slower (docs/findings.md). 0: the paper's reward.
  double time_cost = 0.0;
  RewardCredit credit = RewardCredit::ego;
  RewardSpan span = RewardSpan::stop_line;
};

// r = speed · v + co2_g · e − the stop penalty − time_cost.
double step_reward(const RewardWeights& weights, double speed_m_s, double co2_g_per_s);

// Collects the AVs' decisions as steps of a learn::RolloutBatch. A step the driver model drives
// on after a decision (MRTL's IDM mode, a permissive green) lengthens that decision's span: its
// reward enters discounted by `gamma` (the learner's) to the power of its place in the span.
class RolloutCollector final : public sumo::AvController {
 public:
  RolloutCollector(const Actor& actor, RewardWeights weights, double gamma,
                   const std::string& av_type, double step_s,
                   const emissions::FleetEmissions& emissions, std::uint64_t sampler_seed);
  void before_step(double time_s) override;
  void after_step() override;
  // Closes every open segment (truncated at the episode's end) and hands the batch over.
  learn::RolloutBatch finish();

  long decisions() const { return decisions_; }

 private:
  struct Open {
    std::vector<float> observations, actions, log_probs, rewards, durations;
  };
  struct Pending {
    std::string vehicle_id;
    double speed_before = 0.0;
    // The driver model drove this step (MRTL's IDM mode, a permissive green): its reward accrues,
    // discounted, to the AV's last action, whose consequence it is.
    bool driver_model = false;
  };
  void close(const std::string& vehicle_id, learn::SegmentEnd end,
             const Eigen::VectorXf& final_observation);
  std::size_t emission_group(const std::string& vehicle_id);
  // Replaces the reward of each AV listed with the mean over its group (RewardCredit).
  void share_rewards(const std::vector<std::string>& vehicle_ids, std::vector<double>& rewards);
  // Each vehicle on the lane that is in a group → its group's mean r at this step.
  std::map<std::string, double> credit_on_lane(const std::string& lane);
  // r_j of each vehicle listed, in order: speed and CO2 at the end of the step.
  std::vector<double> step_rewards(const std::vector<std::string>& vehicle_ids,
                                   const std::vector<double>& fallback_speed);

  const Actor& actor_;
  RewardWeights weights_;
  double gamma_;
  std::string av_type_;
  sumo::AvFleet fleet_;
  sumo::TrafficLights lights_;
  bool lights_loaded_ = false;
  std::uint64_t tick_ = 0;
  const emissions::FleetEmissions& emissions_;
  emissions::FleetEmissions::Batch emission_batch_;
  learn::NormalSampler noise_;
  learn::MlpWorkspace workspace_;
  Eigen::VectorXf input_, action_;
  std::map<std::string, Open> open_;  // ordered: the batch is the same on every run
  // Open segments of AVs past their last signal (RewardSpan::trip), driven by SUMO to the exit.
  std::set<std::string> crossed_;
  std::vector<Pending> pending_;
  std::map<std::string, std::size_t> emission_group_of_;  // vehicle → batch group, by its type
  learn::RolloutBatch batch_;
  long decisions_ = 0;
};

}  // namespace eco::rl
