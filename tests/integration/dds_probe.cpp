// A stand-in for an intruder on the deployment's DDS domain, for the dds_security test: it
// joins with whatever identity the environment gives it (ECO_DDS_KEYSTORE and the enclave its
// --name selects, or none), then publishes forged SPaT or policy weights, or counts the vehicle
// states it hears. Forging SPaT, it also listens to the genuine SPaT where it may, and answers
// each frame with forged ones for the same tick and the next: a policy that takes them drives
// on them. It reports what it managed, one "probe:" line each:
//   probe: writer eco/v2x/spat refused: ...            (exit 3: access control said no)
//   probe: wrote N eco/v2x/spat samples, at most M readers matched
//   probe: heard N eco/v2x/vehicle_state samples, at most M writers matched
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "idl/trainingPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"

namespace {

using Clock = std::chrono::steady_clock;

// SIGTERM and SIGINT end the run early, with its report.
std::atomic<bool> g_stop{false};
void request_stop(int) { g_stop = true; }
bool running(Clock::time_point end) { return !g_stop && Clock::now() < end; }
Clock::time_point after(double seconds) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}
namespace v2x = eco_msgs::v2x;
namespace training = eco_msgs::training;

// Red for every signal group for the next 60 s.
v2x::Spat forged_spat(const std::string& intersection, std::uint64_t tick) {
  v2x::Spat s;
  s.intersection_id(intersection);
  s.revision(1);
  s.tick(tick);
  s.timestamp_s(0.0);
  for (unsigned short g = 0; g < 16; ++g) {
    v2x::MovementState m;
    m.signal_group(g);
    v2x::MovementEvent e;
    e.event_state(v2x::MovementPhase::STOP_AND_REMAIN);
    e.timing().min_end_s(60.0);
    e.timing().max_end_s(60.0);
    e.timing().likely_s(60.0);
    e.timing().confidence(1.0);
    m.events().push_back(e);
    s.movements().push_back(m);
  }
  return s;
}

training::PolicyWeights forged_weights(const std::string& run, std::uint64_t n) {
  training::PolicyWeights w;
  w.run_id(run);
  w.version(static_cast<std::uint32_t>(1000 + n));
  w.policy_file(std::vector<std::uint8_t>(64, 0x5a));  // not a policy file
  return w;
}

// The writer, or why access control refused it (printed; then the probe exits 3).
template <typename Writer>
std::unique_ptr<Writer> open_writer(eco::dds::Participant& participant, const char* topic) {
  try {
    return std::make_unique<Writer>(participant, topic);
  } catch (const eco::dds::DdsError& e) {
    std::cout << "probe: writer " << topic << " refused: " << e.what() << std::endl;
    return nullptr;
  }
}

void report_written(const char* topic, std::size_t written, std::size_t matched) {
  std::cout << "probe: wrote " << written << " " << topic << " samples, at most " << matched
            << " readers matched" << std::endl;
}

template <typename Writer, typename Make>
int publish(eco::dds::Participant& participant, const char* topic, double seconds, Make make) {
  const auto writer = open_writer<Writer>(participant, topic);
  if (!writer) return 3;
  std::size_t written = 0, matched = 0;
  const auto end = after(seconds);
  while (running(end)) {
    matched = std::max(matched, writer->matched());
    if (writer->write(make(written))) ++written;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  report_written(topic, written, matched);
  return 0;
}

using SpatWriter = eco::dds::Writer<v2x::Spat, v2x::SpatPubSubType>;
using SpatReader = eco::dds::Reader<v2x::Spat, v2x::SpatPubSubType>;

// Forged SPaT for `intersection`: 20 frames a second at ticks beyond any real one (a policy that
// took them would hold them as its newest), and, where the probe may read SPaT, every genuine
// frame answered at once with forged ones for its tick and the next: the first replaces the
// genuine frame wherever a policy has not yet acted on it, the second arrives before that
// tick's genuine frame.
int forge_spat(eco::dds::Participant& participant, double seconds,
               const std::string& intersection) {
  const auto writer = open_writer<SpatWriter>(participant, eco::dds::topics::kSpat);
  if (!writer) return 3;
  std::unique_ptr<SpatReader> genuine;
  try {
    genuine = std::make_unique<SpatReader>(participant, eco::dds::topics::kSpat,
                                           eco::dds::Delivery::on_arrival);
  } catch (const eco::dds::DdsError& e) {
    std::cout << "probe: reader " << eco::dds::topics::kSpat << " refused: " << e.what()
              << std::endl;
  }
  constexpr std::uint64_t kFarTick = 1'000'000;
  // That reader is matched with this writer too, from the moment both exist: the readers
  // counted are the others.
  const std::size_t own = genuine ? 1 : 0;
  std::size_t written = 0, matched = 0, far = 0;
  auto next_far = Clock::now();
  const auto end = after(seconds);
  while (running(end)) {
    const std::size_t readers = writer->matched();
    matched = std::max(matched, readers > own ? readers - own : 0);
    if (Clock::now() >= next_far) {
      if (writer->write(forged_spat(intersection, kFarTick + far++))) ++written;
      next_far += std::chrono::milliseconds(50);
    }
    if (!genuine) {
      std::this_thread::sleep_until(next_far);
      continue;
    }
    genuine->wait(std::chrono::milliseconds(5));
    for (const auto& s : genuine->take()) {
      if (s.intersection_id() != intersection || s.timestamp_s() == 0.0) continue;  // ours
      for (const std::uint64_t tick : {s.tick(), s.tick() + 1}) {
        if (writer->write(forged_spat(intersection, tick))) ++written;
      }
    }
  }
  report_written(eco::dds::topics::kSpat, written, matched);
  return 0;
}

int listen(eco::dds::Participant& participant, double seconds) {
  eco::dds::Reader<v2x::VehicleState, v2x::VehicleStatePubSubType> reader(
      participant, eco::dds::topics::kVehicleState);
  std::size_t heard = 0, matched = 0;
  const auto end = after(seconds);
  while (running(end)) {
    reader.wait(std::chrono::milliseconds(50));
    heard += reader.take().size();
    matched = std::max(matched, reader.matched());
  }
  std::cout << "probe: heard " << heard << " " << eco::dds::topics::kVehicleState
            << " samples, at most " << matched << " writers matched" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS intruder for the security test"};
  std::string name, profiles, action, target = "rogue";
  int domain = 0;
  double seconds = 5.0;
  app.add_option("--name", name, "Participant name; selects the enclave in secure mode")
      ->required();
  app.add_option("--profiles", profiles, "Fast DDS XML profiles")->required();
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232));
  app.add_option("--action", action, "spat | weights | listen")
      ->required()
      ->check(CLI::IsMember({"spat", "weights", "listen"}));
  app.add_option("--target", target, "Intersection id (spat) or run id (weights)");
  app.add_option("--seconds", seconds, "How long to keep at it");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);
  try {
    eco::dds::Participant participant({profiles, domain, name});
    if (action == "spat") {
      return forge_spat(participant, seconds, target);
    }
    if (action == "weights") {
      return publish<eco::dds::Writer<training::PolicyWeights, training::PolicyWeightsPubSubType>>(
          participant, eco::dds::topics::kPolicyWeights, seconds,
          [&](std::uint64_t n) { return forged_weights(target, n); });
    }
    return listen(participant, seconds);
  } catch (const std::exception& e) {
    std::cout << "probe: error: " << e.what() << std::endl;
    return 2;
  }
}
