// Writes the seed corpora of fuzz_dds_samples (one valid sample of every type, as the deployment
// sends them, behind the byte that selects the type) and of fuzz_monitor_samples (one short
// episode as the emission monitor hears it). The fuzzers mutate from there.
//   make_dds_seeds SAMPLES_DIR MONITOR_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "dds_sample_types.hpp"
#include "spat/spat_frame.hpp"
#include "v2x/convert.hpp"

namespace {

void write(const std::filesystem::path& dir, eco::fuzz::SampleKind kind, const std::string& name,
           const std::string& bytes) {
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.put(static_cast<char>(kind));
  out << bytes;
}

// One record of fuzz_monitor_samples' input: kind, payload length (little-endian), payload.
void record(std::string& input, eco::fuzz::MonitorRecord kind, const std::string& payload) {
  input.push_back(static_cast<char>(kind));
  input.push_back(static_cast<char>(payload.size() & 0xff));
  input.push_back(static_cast<char>((payload.size() >> 8) & 0xff));
  input += payload;
}

// Two vehicles over four ticks of one episode, between its start and finish events, with
// wall-clock steps between the ticks as a live simulator leaves them.
std::string monitor_episode() {
  using namespace eco_msgs;
  using eco::fuzz::MonitorRecord;
  using eco::fuzz::serialize;
  std::string input;
  sim::EpisodeEvent event;
  event.episode_id("a0001-p20-s0");
  event.kind(sim::EPISODE_STARTED);
  event.scenario_id("a0001-p20");
  record(input, MonitorRecord::kEpisodeEvent, serialize<sim::EpisodeEventPubSubType>(event));
  for (std::uint64_t tick = 0; tick < 4; ++tick) {
    const double t = 0.5 * static_cast<double>(tick);
    for (const bool av : {false, true}) {
      v2x::VehicleState s;
      s.vehicle_id(av ? "W0.1" : "W0.0");
      s.tick(tick);
      s.time_s(t);
      s.vehicle_type(av ? "av" : "human");
      s.is_av(av);
      s.lane_id("W_in_0");
      s.lane_position_m(10.0 + 5.0 * t + (av ? 0.0 : 20.0));
      s.speed_m_s(10.0);
      s.accel_m_s2(0.5);
      s.sumo_co2_mg_per_s(2500.0);
      record(input, MonitorRecord::kVehicleState, serialize<v2x::VehicleStatePubSubType>(s));
    }
    sim::Clock clock;
    clock.simulation_id("eco-simulator");
    clock.episode_id("a0001-p20-s0");
    clock.tick(tick);
    clock.time_s(t);
    clock.step_s(0.5);
    clock.commands_applied(tick);
    record(input, MonitorRecord::kClock, serialize<sim::ClockPubSubType>(clock));
    record(input, MonitorRecord::kWallStep, std::string(5, '\0'));
  }
  event.kind(sim::EPISODE_FINISHED);
  event.tick(3);
  event.time_s(1.5);
  record(input, MonitorRecord::kEpisodeEvent, serialize<sim::EpisodeEventPubSubType>(event));
  return input;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_dds_seeds SAMPLES_DIR MONITOR_DIR\n");
    return 2;
  }
  using namespace eco_msgs;
  using eco::fuzz::SampleKind;
  using eco::fuzz::serialize;
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);

  const eco::spat::ControllerState controller{
      "C", {{{27, "GGgrrr"}, {3, "yyyrrr"}, {25, "rrrGGg"}, {3, "rrryyy"}}}, 0, 27.0};
  write(dir, SampleKind::kSignalController, "signal_controller",
        serialize<sim::SignalControllerPubSubType>(eco::v2x::to_message(controller, 12, 6.0)));
  write(dir, SampleKind::kSpat, "spat",
        serialize<v2x::SpatPubSubType>(
            eco::v2x::to_message(eco::spat::encode_spat(controller, 12, 6.0))));

  std::vector<eco::sumo::LocalPerception> avs(3);
  for (std::size_t i = 0; i < avs.size(); ++i) {
    avs[i].vehicle_id = "W0." + std::to_string(i);
    avs[i].intersection_id = "C";
    avs[i].signal_group = static_cast<int>(i);
    avs[i].perception.speed_m_s = 8.0 + static_cast<double>(i);
    avs[i].perception.speed_limit_m_s = 13.89;
    avs[i].perception.distance_to_stop_line_m = 40.0 * static_cast<double>(i + 1);
    avs[i].perception.lane_length_m = 300.0;
    avs[i].perception.leader = eco::control::Neighbour{12.0, 7.5};
  }
  write(dir, SampleKind::kPerceptionFrame, "perception_frame",
        serialize<v2x::PerceptionFramePubSubType>(
            eco::v2x::to_message(avs, {"eco-simulator", "a0001-p20-s0", 12, 6.0})));

  control::CommandBatch batch;
  batch.policy_instance("eco-policy@host:1");
  batch.tick(12);
  for (const auto& a : avs) {
    control::ActuationCommand& c = batch.commands().emplace_back();
    c.vehicle_id(a.vehicle_id);
    c.tick(12);
    c.accel_m_s2(-1.25);
    c.nominal_m_s2(-1.0);
    c.residual_m_s2(-0.25);
    c.policy("mrtl");
    c.policy_version(160);
  }
  write(dir, SampleKind::kCommandBatch, "command_batch",
        serialize<control::CommandBatchPubSubType>(batch));

  training::PolicyWeights weights;
  weights.run_id("run");
  weights.version(3);
  const std::string header = "ECO-POLICY 1\n";
  weights.policy_file().assign(header.begin(), header.end());
  write(dir, SampleKind::kPolicyWeights, "policy_weights",
        serialize<training::PolicyWeightsPubSubType>(weights));

  training::RolloutTask task;
  task.run_id("run");
  task.worker_id("w1");
  task.task_id(4);
  task.version(3);
  task.scenario_id("a0001-p20");
  task.net_file("a0001/net.net.xml");
  task.route_file("a0001/p20/routes.rou.xml");
  task.approach_edge("in_S");
  write(dir, SampleKind::kRolloutTask, "rollout_task",
        serialize<training::RolloutTaskPubSubType>(task));

  training::RolloutChunk chunk;
  chunk.run_id("run");
  chunk.task_id(4);
  chunk.chunk(0);
  chunk.chunk_count(1);
  chunk.version(3);
  chunk.worker_id("w1");
  chunk.data({1.0f, 2.0f, 3.0f, 4.0f});
  chunk.co2_g_per_vehicle(110.0);
  chunk.mean_speed_m_s(9.0);
  chunk.throughput_veh_h(700.0);
  chunk.env_steps(2000);
  chunk.decisions(400);
  chunk.wall_s(1.5);
  write(dir, SampleKind::kRolloutChunk, "rollout_chunk",
        serialize<training::RolloutChunkPubSubType>(chunk));

  const std::filesystem::path monitor_dir = argv[2];
  std::filesystem::create_directories(monitor_dir);
  std::ofstream(monitor_dir / "episode", std::ios::binary | std::ios::trunc) << monitor_episode();
  return 0;
}
