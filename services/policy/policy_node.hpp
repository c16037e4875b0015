#pragma once
// A vehicle's policy service: for each perception frame of the simulator it joins every served
// AV's perception with its intersection's SPaT of the same tick, asks the driving policy, and
// sends the tick's commands as one batch.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "control/policy.hpp"
#include "dds/participant.hpp"
#include "dds/peer_watch.hpp"
#include "idl/controlPubSubTypes.h"
#include "idl/trainingPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"
#include "spat/spat_history.hpp"
#include "sumo/av_fleet.hpp"

namespace eco::policy_service {

struct PolicyConfig {
  dds::ParticipantOptions dds;
  std::string method = "nominal";     // nominal | idm | mrtl | mtl
  std::filesystem::path policy_file;  // the trained policy of mrtl / mtl
  // A training run whose published versions (eco/train/weights) replace the policy between
  // ticks as they arrive; empty: the file's policy stays.
  std::string follow_run;
  control::NominalParams nominal;
  int spat_wait_ms = 40;
  // SPaT older than this is not glided on: the intersection's AVs drive without a signal (the
  // nominal controller: IDM) until a fresh frame arrives, and the log says so.
  double max_spat_age_s = 3.0;
};

PolicyConfig load_policy_config(const std::filesystem::path& file);

// Which AVs this process serves: the listed ones (an on-board unit), or all but the excluded.
struct VehicleFilter {
  std::set<std::string> only;
  std::set<std::string> exclude;
  bool serves(const std::string& id) const {
    return only.empty() ? !exclude.contains(id) : only.contains(id);
  }
};

class PolicyNode {
 public:
  PolicyNode(const PolicyConfig& config, VehicleFilter filter);
  // Stops the receive-thread handlers before the members they use go.
  ~PolicyNode();
  PolicyNode(const PolicyNode&) = delete;
  PolicyNode& operator=(const PolicyNode&) = delete;
  // Serves until stop is requested. Ticks are answered on DDS's receive thread, as soon as a
  // tick's perception and its SPaT are both in; this thread answers those whose SPaT is overdue,
  // swaps in new weights and keeps the health file.
  void run(const std::filesystem::path& health_file);

 private:
  // A perception frame whose served AVs wait for their intersections' SPaT of the same tick.
  struct PendingTick {
    std::uint64_t tick = 0;
    double time_s = 0.0;
    std::vector<sumo::LocalPerception> served;
    std::chrono::steady_clock::time_point deadline;  // answered then with the SPaT held
  };

  // Handlers, on the receive thread, under mutex_.
  void on_perception(const eco_msgs::v2x::PerceptionFrame& frame);
  void on_spat(const eco_msgs::v2x::Spat& message);
  bool spat_complete(const PendingTick& pending) const;
  // Decides the tick's commands (joining each AV's perception with its SPaT in place) and sends
  // them as one batch.
  void answer(PendingTick& pending);
  void answer_pending();  // answer(*pending_), which then waits no more
  // The SPaT to act on for an AV at `tick`: this tick's, else the newest held if young enough.
  // Logs when an intersection's SPaT goes missing or stale, and when it returns.
  const spat::SpatFrame* usable_spat(const std::string& intersection, std::uint64_t tick,
                                     bool& stale);
  void absorb_weights();

  PolicyConfig config_;
  VehicleFilter filter_;
  std::mutex mutex_;  // over everything below that a handler touches
  bool stopping_ = false;
  std::unique_ptr<control::Policy> policy_;  // replaced under mutex_, between ticks
  // Recent SPaT per intersection by tick, the last 16 frames of each (8 s at 0.5 s steps, more
  // than max_spat_age_s). Ticks restart with every episode: frames of later ticks than a new
  // episode's first perception frame are dropped then.
  spat::SpatHistory recent_spat_{16};
  std::string episode_id_;
  std::optional<PendingTick> pending_;                          // of episode_id_
  std::optional<eco_msgs::control::CommandBatch> last_answer_;  // of episode_id_
  long rejected_ = 0;
  long stale_spat_ = 0;
  long without_spat_ = 0;            // commands computed without SPaT (missing or too old)
  std::set<std::string> spat_lost_;  // intersections whose AVs drive without SPaT now
  std::set<std::string> spat_seen_;  // intersections whose SPaT has been usable once
  long commands_sent_ = 0;
  std::set<std::string> vehicles_served_;
  std::string instance_;  // this process among the policies: the key of its command batches
  // The peers the policy depends on, logged when they come and go.
  dds::PeerWatch simulators_{"eco-policy", "the simulator"};
  dds::PeerWatch spat_services_{"eco-policy", "the SPaT service"};

  dds::Participant participant_;
  dds::Writer<eco_msgs::control::CommandBatch, eco_msgs::control::CommandBatchPubSubType> commands_;
  std::optional<
      dds::Reader<eco_msgs::training::PolicyWeights, eco_msgs::training::PolicyWeightsPubSubType>>
      weights_;
  // Last: their handlers use every member above, and they go first when the node does.
  dds::Reader<eco_msgs::v2x::Spat, eco_msgs::v2x::SpatPubSubType> spat_;
  dds::Reader<eco_msgs::v2x::PerceptionFrame, eco_msgs::v2x::PerceptionFramePubSubType> perception_;
};

}  // namespace eco::policy_service
