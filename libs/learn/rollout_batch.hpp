#pragma once
// What the rollout side sends the trainer: steps in time order, cut into segments (one
// environment's consecutive steps). A segment ends either in a terminal state (no value beyond
// it) or is truncated (time limit, or the rollout simply stopped), in which case the return is
// bootstrapped with the critic's value of `final_observation`.
//
// Observations are the policy's inputs, i.e. already normalised with the normaliser the rollout
// side used. `values` may be left empty, and the trainer then evaluates its critic itself; the
// values of final observations always come from the trainer's critic.
//
// A step is one action. Where the driver model drives on after it without a new decision (MRTL's
// IDM mode, a permissive green), the action spans several environment steps (`durations`): its
// reward is then the sum of theirs discounted within the span, r_0 + γ r_1 + … + γ^(d-1) r_(d-1),
// and the next step is d environment steps away, discounted by γ^d (a semi-MDP, as for options).
//
// Flat float encoding (serialize/deserialize), all counts as exact float integers (< 2^24):
//   [magic 0x4c52 (19538), version 2, obs_size, action_size, step_count, segment_count,
//    has_values (0|1)]
//   observations (step_count x obs_size), actions (step_count x action_size),
//   log_probs (step_count), rewards (step_count), durations (step_count),
//   values (step_count if has_values),
//   then per segment: [step_count, end (0 terminal | 1 truncated), final_observation (obs_size)]
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

namespace eco::learn {

class BatchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class SegmentEnd : std::uint8_t { terminal = 0, truncated = 1 };

struct Segment {
  std::size_t step_count = 0;
  SegmentEnd end = SegmentEnd::truncated;
  // The observation after the segment's last step; only used (and only needs to be
  // meaningful) when the segment is truncated, but always carried so sizes stay uniform.
  std::vector<float> final_observation;
};

struct RolloutBatch {
  int observation_size = 0;
  int action_size = 0;
  std::vector<float> observations;  // step-major: obs_size floats per step
  std::vector<float> actions;       // action_size floats per step
  std::vector<float> log_probs;     // log-density of the action when it was sampled
  std::vector<float> rewards;
  std::vector<float> durations;   // environment steps each action spans: a whole number ≥ 1
  std::vector<float> values;      // critic value per step at sampling time, or empty
  std::vector<Segment> segments;  // consecutive, covering all steps in order

  std::size_t step_count() const { return rewards.size(); }

  // A step of one environment step; the collector lengthens `durations.back()` where it spans more.
  void add_step(std::span<const float> observation, std::span<const float> action, float log_prob,
                float reward);
  void add_step(std::span<const float> observation, std::span<const float> action, float log_prob,
                float reward, float value);
  // Closes the steps added since the previous segment as one segment.
  void end_segment(SegmentEnd end, std::span<const float> final_observation);
  // Appends another batch of the same shape (e.g. from another worker).
  void append(const RolloutBatch& other);
};

// Throws BatchError naming the first inconsistency: sizes, segment coverage, non-finite values.
void validate(const RolloutBatch& batch);

std::vector<float> serialize(const RolloutBatch& batch);
// Validates the buffer's layout and then the batch.
RolloutBatch deserialize(std::span<const float> buffer);

}  // namespace eco::learn
