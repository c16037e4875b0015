// Control-loop latency of the deployment: the simulator side of one tick (signal controller
// state, then one frame with N AV perceptions) published over DDS on loopback to a real eco-spat
// and a real eco-policy, until all N commands are back. Prints p50/p99/max per N. SUMO is not
// involved: the perceptions are synthetic, so the figure is the V2X loop alone.
//   lockstep_bench BUILD_DIR SOURCE_DIR [ticks]
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "idl/controlPubSubTypes.h"
#include "idl/simPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"
#include "spat/spat_frame.hpp"
#include "sumo/av_fleet.hpp"
#include "v2x/convert.hpp"

extern char** environ;

namespace {

pid_t start(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) {
    std::fprintf(stderr, "cannot start %s\n", argv[0].c_str());
    std::exit(2);
  }
  return pid;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: lockstep_bench BUILD_DIR SOURCE_DIR [ticks]\n");
    return 2;
  }
  const std::string build = argv[1], src = argv[2];
  const int ticks = argc > 3 ? std::atoi(argv[3]) : 300;
  const int domain = 200 + static_cast<int>(getpid() % 30);
  const std::string d = std::to_string(domain);
  const pid_t spat = start({build + "/services/spat/eco-spat", "--config",
                            src + "/configs/services/spat.yaml", "--domain", d});
  const pid_t policy = start({build + "/services/policy/eco-policy", "--config",
                              src + "/configs/services/policy.yaml", "--domain", d});

  eco::dds::Participant participant({src + "/configs/dds/loopback.xml", domain, "lockstep-bench"});
  eco::dds::Writer<eco_msgs::sim::SignalController, eco_msgs::sim::SignalControllerPubSubType>
      signals(participant, eco::dds::topics::kSignalController);
  eco::dds::Writer<eco_msgs::v2x::PerceptionFrame, eco_msgs::v2x::PerceptionFramePubSubType>
      perception(participant, eco::dds::topics::kPerception);
  eco::dds::Reader<eco_msgs::control::CommandBatch, eco_msgs::control::CommandBatchPubSubType>
      commands(participant, eco::dds::topics::kCommand);
  while (commands.matched() == 0 || signals.matched() == 0 || perception.matched() == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let discovery settle

  const eco::spat::ControllerState controller{
      "C", {{{27, "GGgrrr"}, {3, "yyyrrr"}, {25, "rrrGGg"}, {3, "rrryyy"}}}, 0, 27.0};
  std::printf("%6s %8s %10s %10s %10s\n", "AVs", "ticks", "p50_ms", "p99_ms", "max_ms");
  std::uint64_t tick = 0;
  for (int n : {10, 100, 1000}) {
    std::vector<double> latencies;
    for (int k = 0; k < ticks + 20; ++k, ++tick) {
      const double now = 0.5 * static_cast<double>(tick % 54);
      eco::spat::ControllerState c = controller;
      c.next_switch_s = 27.0 > now ? 27.0 : 55.0;
      c.phase = now < 27.0 ? 0 : 1;
      const auto begin = std::chrono::steady_clock::now();
      signals.write(eco::v2x::to_message(c, tick, now));
      std::vector<eco::sumo::LocalPerception> avs;
      std::set<std::string> waiting;
      for (int i = 0; i < n; ++i) {
        eco::sumo::LocalPerception& p = avs.emplace_back();
        p.vehicle_id = "av" + std::to_string(i);
        p.perception.speed_m_s = 8.0 + 0.001 * i;
        p.perception.speed_limit_m_s = 13.9;
        p.perception.distance_to_stop_line_m = 20.0 + 0.3 * i;
        p.perception.lane_length_m = 400.0;
        p.intersection_id = "C";
        p.signal_group = i % 6;
        waiting.insert(p.vehicle_id);
      }
      perception.write(eco::v2x::to_message(avs, {"bench", "bench", tick, now}));
      const auto deadline = begin + std::chrono::seconds(2);
      while (!waiting.empty() && std::chrono::steady_clock::now() < deadline) {
        commands.wait(std::chrono::milliseconds(1));
        for (const auto& batch : commands.take()) {
          if (batch.tick() != tick) continue;
          for (const auto& c : batch.commands()) waiting.erase(c.vehicle_id());
        }
      }
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin)
              .count();
      if (k >= 20 && waiting.empty()) latencies.push_back(ms);  // the first ticks warm up
    }
    std::sort(latencies.begin(), latencies.end());
    const auto q = [&](double f) {
      return latencies.empty() ? NAN
                               : latencies[static_cast<std::size_t>(f * (latencies.size() - 1))];
    };
    std::printf("%6d %8zu %10.3f %10.3f %10.3f\n", n, latencies.size(), q(0.5), q(0.99),
                latencies.empty() ? NAN : latencies.back());
  }
  kill(spat, SIGTERM);
  kill(policy, SIGTERM);
  waitpid(spat, nullptr, 0);
  waitpid(policy, nullptr, 0);
  return 0;
}
