#include "training/wire.hpp"

#include <algorithm>
#include <cmath>

namespace eco::training {
namespace {

// Trip means are NaN when no counted trip finished within a short episode; never infinite.
bool plausible_summary(const EpisodeSummary& s) {
  return !std::isinf(s.co2_g_per_vehicle) && !std::isinf(s.mean_speed_m_s) &&
         std::isfinite(s.throughput_veh_h) && std::isfinite(s.wall_s) && s.wall_s >= 0.0;
}

}  // namespace

eco_msgs::training::RolloutTask task_message(const std::string& run_id,
                                             const std::string& worker_id, const TaskSpec& t) {
  eco_msgs::training::RolloutTask m;
  m.run_id(run_id);
  m.worker_id(worker_id);
  m.task_id(t.task_id);
  m.version(t.version);
  m.scenario_id(t.scenario_id);
  m.net_file(t.net_file.string());
  m.route_file(t.route_file.string());
  m.approach_edge(t.approach_edge);
  m.sumo_seed(t.sumo_seed);
  m.sampler_seed(t.sampler_seed);
  return m;
}

TaskSpec task_from_message(const eco_msgs::training::RolloutTask& m) {
  if (m.scenario_id().empty() || m.net_file().empty() || m.route_file().empty()) {
    throw WireError("task " + std::to_string(m.task_id()) + " names no scenario or files");
  }
  TaskSpec t;
  t.task_id = m.task_id();
  t.version = m.version();
  t.scenario_id = m.scenario_id();
  t.net_file = m.net_file();
  t.route_file = m.route_file();
  t.approach_edge = m.approach_edge();
  t.sumo_seed = m.sumo_seed();
  t.sampler_seed = m.sampler_seed();
  return t;
}

std::vector<eco_msgs::training::RolloutChunk> chunk_messages(const std::string& run_id,
                                                             const TaskResult& r,
                                                             std::size_t chunk_floats) {
  const std::vector<float> flat = learn::serialize(r.batch);
  const std::size_t count =
      std::max<std::size_t>(1, (flat.size() + chunk_floats - 1) / chunk_floats);
  std::vector<eco_msgs::training::RolloutChunk> out(count);
  for (std::size_t k = 0; k < count; ++k) {
    auto& c = out[k];
    c.run_id(run_id);
    c.task_id(r.task_id);
    c.chunk(static_cast<std::uint32_t>(k));
    c.chunk_count(static_cast<std::uint32_t>(count));
    c.version(r.version);
    c.worker_id(r.worker_id);
    const auto begin =
        flat.begin() + static_cast<std::ptrdiff_t>(std::min(flat.size(), k * chunk_floats));
    const auto end =
        flat.begin() + static_cast<std::ptrdiff_t>(std::min(flat.size(), (k + 1) * chunk_floats));
    c.data(std::vector<float>(begin, end));
    c.co2_g_per_vehicle(r.summary.co2_g_per_vehicle);
    c.mean_speed_m_s(r.summary.mean_speed_m_s);
    c.throughput_veh_h(r.summary.throughput_veh_h);
    c.env_steps(r.summary.env_steps);
    c.decisions(r.summary.decisions);
    c.wall_s(r.summary.wall_s);
  }
  return out;
}

std::optional<TaskResult> ChunkAssembler::add(const eco_msgs::training::RolloutChunk& c,
                                              std::uint32_t expected_version) {
  const std::string what = "rollout chunk " + std::to_string(c.chunk()) + " of task " +
                           std::to_string(c.task_id()) + " from '" + c.worker_id() + "'";
  if (c.run_id() != run_id_) throw WireError(what + ": run '" + c.run_id() + "' is not this run");
  if (c.version() != expected_version) {
    throw WireError(what + ": policy version " + std::to_string(c.version()) + ", expected " +
                    std::to_string(expected_version) + " (stale, dropped)");
  }
  if (c.chunk_count() == 0 || c.chunk() >= c.chunk_count() || c.chunk_count() > 1'000'000) {
    throw WireError(what + ": chunk index outside its count " + std::to_string(c.chunk_count()));
  }
  Partial& p = partial_[{c.task_id(), c.worker_id()}];
  if (p.count != 0 && p.count != c.chunk_count()) {
    partial_.erase({c.task_id(), c.worker_id()});
    throw WireError(what + ": chunk count changed from " + std::to_string(p.count));
  }
  p.count = c.chunk_count();
  p.chunks[c.chunk()] = c.data();
  p.summary = {c.co2_g_per_vehicle(), c.mean_speed_m_s(), c.throughput_veh_h(),
               c.env_steps(),         c.decisions(),      c.wall_s()};
  if (p.chunks.size() < p.count) return std::nullopt;

  std::vector<float> flat;
  for (const auto& [k, data] : p.chunks) flat.insert(flat.end(), data.begin(), data.end());
  TaskResult r;
  r.task_id = c.task_id();
  r.version = c.version();
  r.worker_id = c.worker_id();
  r.summary = p.summary;
  partial_.erase({c.task_id(), c.worker_id()});
  if (!plausible_summary(r.summary)) throw WireError(what + ": impossible episode statistics");
  try {
    r.batch = learn::deserialize(flat);
  } catch (const learn::BatchError& e) {
    throw WireError(what + ": " + e.what());
  }
  return r;
}

void ChunkAssembler::drop(std::uint32_t task_id, const std::string& worker_id) {
  partial_.erase({task_id, worker_id});
}

}  // namespace eco::training
