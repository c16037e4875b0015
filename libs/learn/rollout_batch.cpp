#include "learn/rollout_batch.hpp"

#include <cmath>
#include <string>

namespace eco::learn {
namespace {

constexpr float kMagic = 19538.0f;        // "LR"
constexpr float kVersion = 2.0f;          // 2: with durations
constexpr double kMaxCount = 16777216.0;  // 2^24: every integer below is exact in float

bool all_finite(const std::vector<float>& v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

void check_finite(const std::vector<float>& v, const char* what) {
  if (!all_finite(v)) throw BatchError(std::string("rollout batch: ") + what + " are not finite");
}

void check_length(std::size_t got, std::size_t expected, const char* what) {
  if (got != expected) {
    throw BatchError(std::string("rollout batch: ") + what + " hold " + std::to_string(got) +
                     " floats, expected " + std::to_string(expected));
  }
}

// Reads the flat buffer front to back, refusing to run past its end.
class Reader {
 public:
  explicit Reader(std::span<const float> buffer) : buffer_(buffer) {}

  std::size_t count(const char* what, double max = kMaxCount) {
    const float x = take(1).front();
    if (!std::isfinite(x) || x < 0 || x > max || std::floor(x) != x) {
      throw BatchError(std::string("rollout batch buffer: ") + what + " is not a count in [0, " +
                       std::to_string(static_cast<long>(max)) + "]");
    }
    return static_cast<std::size_t>(x);
  }

  std::vector<float> floats(std::size_t n) {
    const auto part = take(n);
    return {part.begin(), part.end()};
  }

  std::span<const float> take(std::size_t n) {
    if (buffer_.size() - pos_ < n) {
      throw BatchError("rollout batch buffer is truncated: needs more than its " +
                       std::to_string(buffer_.size()) + " floats");
    }
    const auto part = buffer_.subspan(pos_, n);
    pos_ += n;
    return part;
  }

  std::size_t remaining() const { return buffer_.size() - pos_; }

 private:
  std::span<const float> buffer_;
  std::size_t pos_ = 0;
};

}  // namespace

void RolloutBatch::add_step(std::span<const float> observation, std::span<const float> action,
                            float log_prob, float reward) {
  observations.insert(observations.end(), observation.begin(), observation.end());
  actions.insert(actions.end(), action.begin(), action.end());
  log_probs.push_back(log_prob);
  rewards.push_back(reward);
  durations.push_back(1.0f);
}

void RolloutBatch::add_step(std::span<const float> observation, std::span<const float> action,
                            float log_prob, float reward, float value) {
  add_step(observation, action, log_prob, reward);
  values.push_back(value);
}

void RolloutBatch::end_segment(SegmentEnd end, std::span<const float> final_observation) {
  std::size_t covered = 0;
  for (const Segment& s : segments) covered += s.step_count;
  segments.push_back(
      {step_count() - covered, end, {final_observation.begin(), final_observation.end()}});
}

void RolloutBatch::append(const RolloutBatch& other) {
  if (other.observation_size != observation_size || other.action_size != action_size ||
      other.values.empty() != values.empty()) {
    throw BatchError("rollout batches of different shapes cannot be appended");
  }
  observations.insert(observations.end(), other.observations.begin(), other.observations.end());
  actions.insert(actions.end(), other.actions.begin(), other.actions.end());
  log_probs.insert(log_probs.end(), other.log_probs.begin(), other.log_probs.end());
  rewards.insert(rewards.end(), other.rewards.begin(), other.rewards.end());
  durations.insert(durations.end(), other.durations.begin(), other.durations.end());
  values.insert(values.end(), other.values.begin(), other.values.end());
  segments.insert(segments.end(), other.segments.begin(), other.segments.end());
}

void validate(const RolloutBatch& b) {
  if (b.observation_size < 1 || b.action_size < 1) {
    throw BatchError("rollout batch: observation and action sizes must be positive");
  }
  const std::size_t n = b.step_count();
  const auto obs = static_cast<std::size_t>(b.observation_size);
  check_length(b.observations.size(), n * obs, "observations");
  check_length(b.actions.size(), n * static_cast<std::size_t>(b.action_size), "actions");
  check_length(b.log_probs.size(), n, "log_probs");
  check_length(b.durations.size(), n, "durations");
  if (!b.values.empty()) check_length(b.values.size(), n, "values");
  check_finite(b.observations, "observations");
  check_finite(b.actions, "actions");
  check_finite(b.log_probs, "log_probs");
  check_finite(b.rewards, "rewards");
  check_finite(b.values, "values");
  for (std::size_t i = 0; i < n; ++i) {
    const float d = b.durations[i];
    if (!(d >= 1.0f) || d > kMaxCount || std::floor(d) != d) {
      throw BatchError("rollout batch: step " + std::to_string(i) + " spans " + std::to_string(d) +
                       " environment steps, expected a whole number >= 1");
    }
  }
  std::size_t covered = 0;
  for (std::size_t i = 0; i < b.segments.size(); ++i) {
    const Segment& s = b.segments[i];
    const std::string which = "rollout batch: segment " + std::to_string(i);
    if (s.step_count == 0) throw BatchError(which + " is empty");
    if (s.end != SegmentEnd::terminal && s.end != SegmentEnd::truncated) {
      throw BatchError(which + " has an unknown end flag");
    }
    if (s.final_observation.size() != obs) {
      throw BatchError(which + " has a final observation of " +
                       std::to_string(s.final_observation.size()) + " floats, expected " +
                       std::to_string(obs));
    }
    if (!all_finite(s.final_observation))
      throw BatchError(which + ": final observation not finite");
    covered += s.step_count;
  }
  if (covered != n) {
    throw BatchError("rollout batch: segments cover " + std::to_string(covered) + " of " +
                     std::to_string(n) + " steps");
  }
}

std::vector<float> serialize(const RolloutBatch& b) {
  validate(b);
  const auto as_float = [](std::size_t n) {
    if (static_cast<double>(n) > kMaxCount) {
      throw BatchError("rollout batch too large for the float encoding (counts must be < 2^24)");
    }
    return static_cast<float>(n);
  };
  std::vector<float> out = {kMagic,
                            kVersion,
                            as_float(static_cast<std::size_t>(b.observation_size)),
                            as_float(static_cast<std::size_t>(b.action_size)),
                            as_float(b.step_count()),
                            as_float(b.segments.size()),
                            b.values.empty() ? 0.0f : 1.0f};
  for (const auto* part :
       {&b.observations, &b.actions, &b.log_probs, &b.rewards, &b.durations, &b.values}) {
    out.insert(out.end(), part->begin(), part->end());
  }
  for (const Segment& s : b.segments) {
    out.push_back(as_float(s.step_count));
    out.push_back(static_cast<float>(s.end));
    out.insert(out.end(), s.final_observation.begin(), s.final_observation.end());
  }
  return out;
}

RolloutBatch deserialize(std::span<const float> buffer) {
  Reader in(buffer);
  const auto header = in.take(2);
  if (header[0] != kMagic) throw BatchError("rollout batch buffer: not a rollout batch (magic)");
  if (header[1] != kVersion) {
    throw BatchError("rollout batch buffer: unknown version " + std::to_string(header[1]));
  }
  RolloutBatch b;
  b.observation_size = static_cast<int>(in.count("observation size", 65536));
  b.action_size = static_cast<int>(in.count("action size", 65536));
  const std::size_t n = in.count("step count");
  const std::size_t segments = in.count("segment count");
  const std::size_t has_values = in.count("value flag", 1);
  b.observations = in.floats(n * static_cast<std::size_t>(b.observation_size));
  b.actions = in.floats(n * static_cast<std::size_t>(b.action_size));
  b.log_probs = in.floats(n);
  b.rewards = in.floats(n);
  b.durations = in.floats(n);
  if (has_values == 1) b.values = in.floats(n);
  for (std::size_t i = 0; i < segments; ++i) {
    Segment s;
    s.step_count = in.count("segment step count");
    s.end = static_cast<SegmentEnd>(in.count("segment end flag", 1));
    s.final_observation = in.floats(static_cast<std::size_t>(b.observation_size));
    b.segments.push_back(std::move(s));
  }
  if (in.remaining() != 0) {
    throw BatchError("rollout batch buffer has " + std::to_string(in.remaining()) +
                     " trailing floats");
  }
  validate(b);
  return b;
}

}  // namespace eco::learn
