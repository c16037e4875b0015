// Writes the seed corpus of fuzz_dds_samples: one valid sample of every type, as the deployment
// sends them, behind the byte that selects the type. The fuzzer mutates from there.
//   make_dds_seeds DIR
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

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_dds_seeds DIR\n");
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
  return 0;
}
