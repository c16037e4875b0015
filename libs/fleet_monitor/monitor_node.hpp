#pragma once
// The running monitor: DDS readers feed the pure FleetMonitor, its output goes to SQLite first
// and then to the DDS writers (a trip a subscriber sees is in the database already), with the
// 1 Hz report, summary line and health file around it.
#include <chrono>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <string>

#include "dds/participant.hpp"
#include "emissions/fleet_emissions.hpp"
#include "fleet_monitor/acked_writer.hpp"
#include "fleet_monitor/emission_rates.hpp"
#include "fleet_monitor/emission_store.hpp"
#include "fleet_monitor/fleet_monitor.hpp"
#include "fleet_monitor/live_board.hpp"
#include "fleet_monitor/monitor_config.hpp"
#include "fleet_monitor/rejection_log.hpp"
#include "idl/controlPubSubTypes.h"
#include "idl/fleetPubSubTypes.h"
#include "idl/simPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"
#include "service/runtime.hpp"

namespace eco::fleet_monitor {

struct NodeOptions {
  MonitorConfig config;               // with the command line's overrides applied
  std::filesystem::path health_file;  // empty: none
  bool quiet = false;                 // no summary line
  // Where the dashboard's frames go, one per report period; null: no dashboard, and then the
  // SPaT and command topics (the other services' heartbeats) are not read either.
  LiveBoard* board = nullptr;
};

class MonitorNode {
 public:
  // Loads the emission model, opens the database, creates the DDS entities; throws on failure.
  explicit MonitorNode(NodeOptions options);
  ~MonitorNode();
  MonitorNode(const MonitorNode&) = delete;
  MonitorNode& operator=(const MonitorNode&) = delete;

  // Runs until `stop` returns true (a signal arrived), then flushes, publishes a last report and
  // closes the run in the database.
  void run(const std::function<bool()>& stop);

 private:
  void poll(WallTime now);
  void persist(MonitorOutput output, WallTime now);
  void publish_report(const MonitorSnapshot& snapshot, bool final_report);
  void print_summary(const MonitorSnapshot& snapshot);
  // The series point of `snapshot` into the database and, with a board, the frame to it.
  void record_point(const MonitorSnapshot& snapshot, WallTime now);
  void watch_peers(WallTime now);
  void shutdown();

  NodeOptions options_;
  service::HealthFile health_;
  RejectionLog log_;
  emissions::FleetEmissions fleet_;
  NeuralMovesRates rates_;
  EmissionStore store_;
  std::int64_t run_id_;
  FleetMonitor monitor_;
  // DDS entities, deleted in reverse order of creation by the member order.
  dds::Participant participant_;
  dds::Reader<eco_msgs::sim::EpisodeEvent, eco_msgs::sim::EpisodeEventPubSubType> episodes_;
  dds::Reader<eco_msgs::sim::Clock, eco_msgs::sim::ClockPubSubType> clocks_;
  dds::Reader<eco_msgs::v2x::VehicleState, eco_msgs::v2x::VehicleStatePubSubType> states_;
  AckedWriter<eco_msgs::fleet::EmissionReport, eco_msgs::fleet::EmissionReportPubSubType> reports_;
  AckedWriter<eco_msgs::fleet::TripRecord, eco_msgs::fleet::TripRecordPubSubType> trips_;
  // Heartbeats of the SPaT broadcaster and the policies, with a dashboard only.
  std::optional<dds::Reader<eco_msgs::v2x::Spat, eco_msgs::v2x::SpatPubSubType>> spat_;
  std::optional<
      dds::Reader<eco_msgs::control::CommandBatch, eco_msgs::control::CommandBatchPubSubType>>
      commands_;
  HealthWatch watch_;

  // Ticks count only once both tick readers matched a writer: before, a clock may arrive
  // without the states written just before it, and its vehicles would seem to depart later.
  bool matched_ = false;
  // Outputs the database refused (disk full, locked): retried, in order, before newer ones.
  std::deque<MonitorOutput> unsaved_;
  bool database_ok_ = true;
  std::map<std::string, std::string> scenario_of_;  // episode → scenario, for trip records
  bool terminal_ = false;
  bool shut_down_ = false;
};

}  // namespace eco::fleet_monitor
