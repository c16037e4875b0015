// PpoTrainer's optimiser state for checkpoints:
//   "ECO-ADAM 1\n", then for the actor's and the critic's Adam: steps (int64), parameter count
//   (int64), first moments (float32 x count), second moments (float32 x count); little-endian.
#include <cstring>
#include <stdexcept>

#include "learn/ppo_trainer.hpp"

namespace eco::learn {
namespace {

constexpr std::string_view kMagic = "ECO-ADAM 1\n";

void put_adam(std::string& out, const Adam& adam) {
  const auto put = [&](const void* p, std::size_t n) {
    out.append(static_cast<const char*>(p), n);
  };
  const std::int64_t steps = adam.step_count();
  const std::int64_t count = adam.first_moment().size();
  put(&steps, sizeof steps);
  put(&count, sizeof count);
  put(adam.first_moment().data(), sizeof(float) * static_cast<std::size_t>(count));
  put(adam.second_moment().data(), sizeof(float) * static_cast<std::size_t>(count));
}

void get_adam(std::string_view& in, Adam& adam, const char* which) {
  const auto take = [&](void* p, std::size_t n) {
    if (in.size() < n) {
      throw std::invalid_argument(std::string("optimiser state: truncated in the ") + which +
                                  "'s moments");
    }
    std::memcpy(p, in.data(), n);
    in.remove_prefix(n);
  };
  std::int64_t steps = 0, count = 0;
  take(&steps, sizeof steps);
  take(&count, sizeof count);
  if (count != adam.first_moment().size()) {
    throw std::invalid_argument(std::string("optimiser state: the ") + which + " has " +
                                std::to_string(adam.first_moment().size()) +
                                " parameters, the state " + std::to_string(count));
  }
  Eigen::VectorXf m(count), v(count);
  take(m.data(), sizeof(float) * static_cast<std::size_t>(count));
  take(v.data(), sizeof(float) * static_cast<std::size_t>(count));
  adam.restore(std::move(m), std::move(v), static_cast<long>(steps));
}

}  // namespace

std::string PpoTrainer::optimizer_state() const {
  std::string out(kMagic);
  put_adam(out, actor_adam_);
  put_adam(out, critic_adam_);
  return out;
}

void PpoTrainer::restore(const GaussianPolicy& actor, const Mlp& critic,
                         const std::string& optimizer_state, long iteration) {
  if (actor.parameter_count() != actor_.parameter_count() ||
      critic.parameter_count() != critic_.parameter_count() ||
      actor.mean_net().layer_sizes() != actor_.mean_net().layer_sizes() ||
      critic.layer_sizes() != critic_.layer_sizes()) {
    throw std::invalid_argument("checkpoint networks differ in shape from the configured ones");
  }
  if (iteration < 0) throw std::invalid_argument("checkpoint iteration is negative");
  std::string_view in(optimizer_state);
  if (in.substr(0, kMagic.size()) != kMagic) {
    throw std::invalid_argument("optimiser state: not an ECO-ADAM 1 file");
  }
  in.remove_prefix(kMagic.size());
  get_adam(in, actor_adam_, "actor");
  get_adam(in, critic_adam_, "critic");
  if (!in.empty()) throw std::invalid_argument("optimiser state: trailing bytes");
  actor_ = actor;
  critic_ = critic;
  actor_params_ = actor_.parameters();
  critic_params_ = critic_.parameters();
  iteration_ = iteration;
}

}  // namespace eco::learn
