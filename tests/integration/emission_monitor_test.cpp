// eco-emission-monitor as deployed: the real process on real Fast DDS over loopback, fed by a
// test publisher playing the simulator (a short synthetic episode with bad samples mixed in).
// Checked: the emission reports, the trip records and the SQLite rows against totals worked out
// here with the same NeuralMOVES library; a kill -9 and restart mid-episode; the simulator
// falling silent and a new episode starting; the dashboard's JSON endpoints, event stream and
// /metrics over real HTTP, with clients that stall or vanish.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "emissions/fleet_emissions.hpp"
#include "fleet_monitor/acked_writer.hpp"
#include "fleet_monitor/emission_store.hpp"
#include "idl/fleetPubSubTypes.h"
#include "idl/simPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"
// Last: it brings in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace eco {
namespace {

namespace fs = std::filesystem;
namespace fm = fleet_monitor;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const fs::path kSource = ECO_SOURCE_DIR;
const fs::path kMonitor = ECO_MONITOR_EXE;
constexpr double kDt = 0.5;
constexpr std::uint64_t kLastTick = 39;  // 20 s simulated
constexpr double kWindowS = 5.0;
constexpr std::uint64_t kRejected = 7;  // bad samples the episode carries, see synthetic_episode

// Each test case runs in its own process (gtest_discover_tests) and needs a domain no other
// test case running at the same time uses, or their monitors hear each other's episodes. Process
// ids modulo the range do collide, so a domain is claimed with a lock file, held until the
// process exits; the search starts at a pid-chosen domain so that claims rarely contend.
int test_domain() {
  if (const char* d = std::getenv("ECO_TEST_DOMAIN")) return std::atoi(d);
  constexpr int kFirst = 99, kCount = 41;  // its range (tests/CMakeLists.txt)
  const int start = static_cast<int>(::getpid() % kCount);
  for (int i = 0; i < kCount; ++i) {
    const int domain = kFirst + (start + i) % kCount;
    const fs::path lock = fs::temp_directory_path() /
                          ("eco_emission_monitor_test_domain_" + std::to_string(domain) + ".lock");
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;  // fd stays open: the claim holds
    ::close(fd);
  }
  throw std::runtime_error("every DDS domain of emission_monitor_test is claimed");
}

bool poll_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The monitor as a child process, its output in files for the failure messages.
class MonitorProcess {
 public:
  MonitorProcess(const std::vector<std::string>& args, const fs::path& log_stem)
      : out_(log_stem.string() + ".out"), err_(log_stem.string() + ".err") {
    std::vector<std::string> argv{kMonitor.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      const int out = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      const int err = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      ::dup2(out, STDOUT_FILENO);
      ::dup2(err, STDERR_FILENO);
      std::vector<char*> c;
      for (auto& a : argv) c.push_back(a.data());
      c.push_back(nullptr);
      ::execv(c[0], c.data());
      ::_exit(127);
    }
  }
  ~MonitorProcess() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool running() const { return pid_ > 0 && !status_; }
  void signal(int sig) { ::kill(pid_, sig); }
  // The exit code, 128 + signal when killed; nothing when still running at the timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    poll_until(
        [&] {
          int status = 0;
          if (::waitpid(pid_, &status, WNOHANG) == pid_) {
            status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
          }
          return status_.has_value();
        },
        timeout);
    return status_;
  }
  std::string output() const { return read_file(out_); }
  std::string errors() const { return read_file(err_); }
  std::string logs() const { return "stdout:\n" + output() + "\nstderr:\n" + errors(); }

 private:
  fs::path out_;
  fs::path err_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// ---------------------------------------------------------------------------------------------
// The synthetic episode: five vehicles over ticks 0..39 (t = 0..19.5 s), plus garbage.
struct Plan {
  std::string id;
  std::string type;
  bool av;
  std::uint64_t first;  // first tick with a state
  std::uint64_t last;   // last tick with a state
  std::function<std::pair<std::string, std::string>(std::uint64_t)> lane;  // lane, approach
  std::function<double(std::uint64_t)> speed;
};

std::vector<Plan> plans() {
  const auto fixed = [](std::string lane, std::string approach) {
    return [=](std::uint64_t) { return std::make_pair(lane, approach); };
  };
  return {
      // Decelerates to a stop at ticks 6-8, crosses the junction, leaves at tick 20.
      {"h1", "human", false, 1, 19,
       [](std::uint64_t k) {
         if (k <= 10) return std::make_pair(std::string("W_in_0"), std::string("W_in"));
         if (k <= 12) return std::make_pair(std::string(":C_2_0"), std::string(":C"));
         return std::make_pair(std::string("E_out_0"), std::string("E_out"));
       },
       [](std::uint64_t k) {
         if (k <= 5) return 12.0 - 2.0 * static_cast<double>(k - 1);
         if (k <= 8) return 0.0;
         return std::min(2.0 * static_cast<double>(k - 8), 12.0);
       }},
      // Its state of tick 15 carries a NaN speed: rejected, so its trip is partial.
      {"a1", "av", true, 3, 29,
       [](std::uint64_t k) {
         if (k <= 14) return std::make_pair(std::string("W_in_1"), std::string("W_in"));
         if (k <= 16) return std::make_pair(std::string(":C_5_0"), std::string(":C"));
         return std::make_pair(std::string("N_out_0"), std::string("N_out"));
       },
       [](std::uint64_t k) { return 8.0 + 0.1 * static_cast<double>(k); }},
      // A type the fleet file does not list: the default class.
      {"h2", "truck_x", false, 5, 24, fixed("E_in_0", "E_in"), [](std::uint64_t) { return 9.0; }},
      // Still driving when the episode ends: partial.
      {"a2", "av", true, 12, kLastTick, fixed("S_in_0", "S_in"), [](std::uint64_t) { return 5.0; }},
      {"h3", "human", false, 33, 37, fixed("N_in_0", "N_in"), [](std::uint64_t) { return 11.0; }},
  };
}

constexpr std::uint64_t kNanTick = 15;  // a1's rejected state

double accel_of(const Plan& p, std::uint64_t k) {
  return k == p.first ? 0.0 : (p.speed(k) - p.speed(k - 1)) / kDt;
}

double sumo_mg_per_s(double speed) { return 1500.0 + 100.0 * speed; }

eco_msgs::v2x::VehicleState state_of(const Plan& p, std::uint64_t k) {
  eco_msgs::v2x::VehicleState s;
  s.vehicle_id(p.id);
  s.tick(k);
  s.time_s(static_cast<double>(k) * kDt);
  s.vehicle_type(p.type);
  s.is_av(p.av);
  s.lane_id(p.lane(k).first);
  s.lane_position_m(5.0 * static_cast<double>(k - p.first));
  s.speed_m_s(p.speed(k));
  s.accel_m_s2(accel_of(p, k));
  s.x_m(100.0 + static_cast<double>(k));
  s.y_m(50.0);
  s.sumo_co2_mg_per_s(sumo_mg_per_s(p.speed(k)));
  return s;
}

struct TickData {
  std::vector<eco_msgs::v2x::VehicleState> states;
  eco_msgs::sim::Clock clock;
  std::optional<eco_msgs::sim::Clock> repeated_clock;  // published after the tick's own
};

eco_msgs::sim::Clock clock_msg(const std::string& episode, std::uint64_t k) {
  eco_msgs::sim::Clock c;
  c.simulation_id("test-simulator");
  c.episode_id(episode);
  c.tick(k);
  c.time_s(static_cast<double>(k) * kDt);
  c.step_s(kDt);
  return c;
}

// Seven bad samples: at tick 8 a NaN speed, an empty id, a negative speed and an absurd
// acceleration of vehicles that do not exist; at tick 10 a second state of h1; after tick 11
// the clock of tick 10 again; at tick 15 a1's NaN speed.
std::vector<TickData> synthetic_episode(const std::string& episode) {
  std::vector<TickData> ticks;
  const auto all = plans();
  for (std::uint64_t k = 0; k <= kLastTick; ++k) {
    TickData t;
    for (const auto& p : all) {
      if (k < p.first || k > p.last) continue;
      auto s = state_of(p, k);
      if (p.id == "a1" && k == kNanTick) s.speed_m_s(std::numeric_limits<double>::quiet_NaN());
      t.states.push_back(s);
      if (p.id == "h1" && k == 10) {
        s.speed_m_s(30.0);
        t.states.push_back(s);  // duplicate: the first state of the tick is the one counted
      }
    }
    if (k == 8) {
      auto garbage = state_of(all[0], 8);
      garbage.vehicle_id("ghost");
      garbage.speed_m_s(std::numeric_limits<double>::quiet_NaN());
      t.states.push_back(garbage);
      garbage.vehicle_id("");
      garbage.speed_m_s(3.0);
      t.states.push_back(garbage);
      garbage.vehicle_id("neg");
      garbage.speed_m_s(-1.0);
      t.states.push_back(garbage);
      garbage.vehicle_id("wild");
      garbage.speed_m_s(3.0);
      garbage.accel_m_s2(500.0);
      t.states.push_back(garbage);
    }
    t.clock = clock_msg(episode, k);
    if (k == 11) t.repeated_clock = clock_msg(episode, 10);
    ticks.push_back(std::move(t));
  }
  return ticks;
}

// ---------------------------------------------------------------------------------------------
// What the monitor must find, worked out from the plans with the same NeuralMOVES library.
struct Expected {
  std::map<std::string, fm::Trip> trips;
  std::map<std::string, double> co2_by_class;  // "av", "human", "all"
  std::map<std::string, double> co2_by_approach;
  double last_window_co2 = 0.0;  // [15, 20)
};

fs::path write_fleet(const fs::path& dir) {
  // AVs in another class than the humans, so the class mapping shows in the numbers.
  const fs::path file = dir / "fleet.yaml";
  std::ofstream(file) << "default: passenger_car:gasoline:2015\n"
                         "vehicle_types:\n"
                         "  human: passenger_car:gasoline:2015\n"
                         "  av: passenger_truck:gasoline:2015\n"
                         "model_dir: "
                      << ECO_NEURALMOVES_DIR << "\n";
  return file;
}

Expected work_out(const fs::path& fleet_file, const std::string& episode) {
  const auto fleet = emissions::FleetEmissions::from_config(fleet_file);
  auto batch = fleet.make_batch();
  const auto rate = [&](const Plan& p, std::uint64_t k) {
    batch.clear();
    batch.add(fleet.group_of(p.type), 0, p.speed(k), accel_of(p, k), 0.0);
    batch.evaluate();
    return batch.results().at(0).co2_g_per_s;
  };
  Expected e;
  for (const auto& p : plans()) {
    fm::Trip t;
    t.episode_id = episode;
    t.vehicle_id = p.id;
    t.vehicle_type = p.type;
    t.kind = p.av ? fm::VehicleKind::av : fm::VehicleKind::human;
    t.first_edge = p.lane(p.first).second;
    t.depart_s = static_cast<double>(p.first) * kDt;
    t.arrival_s = static_cast<double>(p.last + 1) * kDt;
    bool stopped = false;
    for (std::uint64_t k = p.first; k <= p.last; ++k) {
      if (p.id == "a1" && k == kNanTick) continue;  // rejected: no step
      const double v = p.speed(k);
      const double co2 = rate(p, k) * kDt;
      t.distance_m += v * kDt;
      t.co2_g += co2;
      t.sumo_co2_g += sumo_mg_per_s(v) * 1e-3 * kDt;
      if (v < 0.1) {
        t.stopped_s += kDt;
        if (!stopped) ++t.stops;
      }
      stopped = v < 0.1;
      e.co2_by_class[p.av ? "av" : "human"] += co2;
      e.co2_by_class["all"] += co2;
      e.co2_by_approach[p.lane(k).second] += co2;
      if (static_cast<double>(k) * kDt >= 15.0) e.last_window_co2 += co2;
    }
    t.partial = p.id == "a1" || p.last == kLastTick;
    t.end = p.last == kLastTick ? fm::TripEnd::episode_end : fm::TripEnd::left_network;
    e.trips[p.id] = t;
  }
  return e;
}

void expect_trip(const fm::Trip& got, const fm::Trip& want) {
  SCOPED_TRACE("trip of " + want.vehicle_id);
  EXPECT_EQ(got.episode_id, want.episode_id);
  EXPECT_EQ(got.vehicle_type, want.vehicle_type);
  EXPECT_EQ(got.kind, want.kind);
  EXPECT_EQ(got.first_edge, want.first_edge);
  EXPECT_DOUBLE_EQ(got.depart_s, want.depart_s);
  EXPECT_DOUBLE_EQ(got.arrival_s, want.arrival_s);
  EXPECT_NEAR(got.distance_m, want.distance_m, 1e-9);
  // Float NeuralMOVES evaluated in batches of other sizes: equal to float precision.
  EXPECT_NEAR(got.co2_g, want.co2_g, 1e-5 * want.co2_g);
  EXPECT_NEAR(got.sumo_co2_g, want.sumo_co2_g, 1e-9);
  EXPECT_DOUBLE_EQ(got.stopped_s, want.stopped_s);
  EXPECT_EQ(got.stops, want.stops);
  EXPECT_EQ(got.partial, want.partial);
  EXPECT_EQ(got.end, want.end);
}

// ---------------------------------------------------------------------------------------------
// The test's side of the deployment: the simulator's writers, the monitor's outputs as readers.
class Deployment {
 public:
  explicit Deployment(int domain)
      : participant_({kSource / "configs/dds/loopback.xml", domain, "test-simulator"}),
        states_(participant_, dds::topics::kVehicleState),
        clocks_(participant_, dds::topics::kClock),
        episodes_(participant_, dds::topics::kEpisode),
        reports_(participant_, dds::topics::kEmissionReport),
        trips_(participant_, dds::topics::kTrip) {}

  void episode_event(const std::string& episode, eco_msgs::sim::EpisodeEventKind kind,
                     std::uint64_t tick) {
    eco_msgs::sim::EpisodeEvent e;
    e.episode_id(episode);
    e.kind(kind);
    e.scenario_id("scn-1");
    e.seed(4);
    e.tick(tick);
    e.time_s(static_cast<double>(tick) * kDt);
    episodes_.write(e);
  }
  // Published as the simulator does: states, then the clock; paced (8 ms a tick) so that the
  // monitor's KEEP_LAST readers are never overrun whatever depth the profiles give them.
  void publish(const std::vector<TickData>& ticks, std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t k = from; k <= to && k < ticks.size(); ++k) {
      for (const auto& s : ticks[k].states) states_.write(s);
      clocks_.write(ticks[k].clock);
      if (ticks[k].repeated_clock) clocks_.write(*ticks[k].repeated_clock);
      std::this_thread::sleep_for(8ms);
    }
  }

  // Reports received so far, newest last.
  const std::vector<eco_msgs::fleet::EmissionReport>& reports() {
    for (auto& r : reports_.take()) reports_seen_.push_back(std::move(r));
    return reports_seen_;
  }
  void forget_reports() {
    reports();
    reports_seen_.clear();
  }
  std::optional<eco_msgs::fleet::EmissionReport> wait_report(
      const std::function<bool(const eco_msgs::fleet::EmissionReport&)>& want,
      std::chrono::milliseconds timeout) {
    std::optional<eco_msgs::fleet::EmissionReport> found;
    poll_until(
        [&] {
          for (const auto& r : reports()) {
            if (want(r)) found = r;
          }
          return found.has_value();
        },
        timeout);
    return found;
  }
  // A new monitor is up and counting ticks: its report says its readers matched our writers,
  // and our writers matched a reader they did not know (the reliable writers send only to the
  // readers they know of; a killed monitor's readers stay matched until their lease expires,
  // so the current count cannot tell).
  struct Matches {
    std::size_t states, clocks, episodes;
  };
  Matches matches() const {
    return {states_.ever_matched(), clocks_.ever_matched(), episodes_.ever_matched()};
  }
  bool wait_monitor_ready(const Matches& before, std::chrono::milliseconds timeout) {
    forget_reports();
    const bool reported =
        wait_report([](const auto& r) { return r.simulator_matched(); }, timeout).has_value();
    return reported && poll_until(
                           [&] {
                             const Matches now = matches();
                             return now.states > before.states && now.clocks > before.clocks &&
                                    now.episodes > before.episodes;
                           },
                           timeout);
  }
  bool wait_monitor_ready(std::chrono::milliseconds timeout) {
    return wait_monitor_ready({0, 0, 0}, timeout);
  }
  std::vector<eco_msgs::fleet::TripRecord> trips() {
    for (auto& t : trips_.take()) trips_seen_.push_back(std::move(t));
    return trips_seen_;
  }

 private:
  dds::Participant participant_;
  fm::AckedWriter<eco_msgs::v2x::VehicleState, eco_msgs::v2x::VehicleStatePubSubType> states_;
  fm::AckedWriter<eco_msgs::sim::Clock, eco_msgs::sim::ClockPubSubType> clocks_;
  fm::AckedWriter<eco_msgs::sim::EpisodeEvent, eco_msgs::sim::EpisodeEventPubSubType> episodes_;
  eco::dds::Reader<eco_msgs::fleet::EmissionReport, eco_msgs::fleet::EmissionReportPubSubType>
      reports_;
  eco::dds::Reader<eco_msgs::fleet::TripRecord, eco_msgs::fleet::TripRecordPubSubType> trips_;
  std::vector<eco_msgs::fleet::EmissionReport> reports_seen_;
  std::vector<eco_msgs::fleet::TripRecord> trips_seen_;
};

struct TestSetup {
  fs::path dir;
  fs::path fleet;
  fs::path config;
  fs::path db;
  int domain;
};

TestSetup set_up(const std::string& name, double silence_s = 10.0) {
  TestSetup s;
  s.domain = test_domain();
  s.dir = fs::temp_directory_path() /
          ("eco_emission_monitor_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(s.dir);
  fs::create_directories(s.dir);
  s.fleet = write_fleet(s.dir);
  s.config = s.dir / "monitor.yaml";
  s.db = s.dir / "db" / "monitor.sqlite";
  std::ofstream(s.config) << "dds:\n  profiles: " << (kSource / "configs/dds/loopback.xml").string()
                          << "\n  domain: " << s.domain
                          << "\nmonitor_id: test-monitor\nfleet_config: fleet.yaml\n"
                          << "window_s: " << kWindowS << "\nreport_period_s: 0.2\n"
                          << "silence_timeout_s: " << silence_s << "\n";
  return s;
}

std::vector<std::string> monitor_args(const TestSetup& s, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"--config", s.config.string(), "--db", s.db.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

std::map<std::string, fm::Trip> stored_trips(const fs::path& db, const std::string& episode) {
  std::map<std::string, fm::Trip> out;
  if (!fs::exists(db)) return out;
  fm::EmissionStore store(db, {fm::Synchronous::normal, true});
  for (auto& t : store.trips(episode)) out[t.vehicle_id] = t;
  return out;
}

std::optional<fm::EpisodeRecord> stored_episode(const fs::path& db, const std::string& episode) {
  if (!fs::exists(db)) return std::nullopt;
  fm::EmissionStore store(db, {fm::Synchronous::normal, true});
  return store.episode(episode);
}

// ---------------------------------------------------------------------------------------------
TEST(EmissionMonitor, ReportsTripsAndDatabaseOfAnEpisode) {
  const TestSetup s = set_up("episode");
  const std::string episode = "ep-" + std::to_string(::getpid());
  const Expected want = work_out(s.fleet, episode);
  const fs::path health = s.dir / "run" / "monitor.health";
  Deployment dds(s.domain);
  MonitorProcess monitor(monitor_args(s, {"--health-file", health.string()}), s.dir / "monitor");
  ASSERT_TRUE(dds.wait_monitor_ready(15s)) << monitor.logs();
  EXPECT_TRUE(poll_until([&] { return fs::exists(health); }, 3s));

  const auto ticks = synthetic_episode(episode);
  dds.episode_event(episode, eco_msgs::sim::EPISODE_STARTED, 0);
  dds.publish(ticks, 0, kLastTick);
  dds.episode_event(episode, eco_msgs::sim::EPISODE_FINISHED, kLastTick);
  const auto final_report = dds.wait_report(
      [&](const auto& r) { return r.final_report() && r.episode_id() == episode; }, 10s);
  ASSERT_TRUE(final_report) << monitor.logs();

  // The report.
  const auto& r = *final_report;
  EXPECT_EQ(r.monitor_id(), "test-monitor");
  EXPECT_EQ(r.scenario_id(), "scn-1");
  EXPECT_FALSE(r.episode_open());
  EXPECT_EQ(r.tick(), kLastTick);
  EXPECT_DOUBLE_EQ(r.time_s(), 19.5);
  const double tol = 1e-5;
  EXPECT_NEAR(r.all().co2_g(), want.co2_by_class.at("all"), tol * want.co2_by_class.at("all"));
  EXPECT_NEAR(r.av().co2_g(), want.co2_by_class.at("av"), tol * want.co2_by_class.at("av"));
  EXPECT_NEAR(r.human().co2_g(), want.co2_by_class.at("human"),
              tol * want.co2_by_class.at("human"));
  EXPECT_EQ(r.all().vehicles_finished(), 4u);  // all but a2
  EXPECT_EQ(r.av().vehicles_finished(), 1u);
  EXPECT_EQ(r.human().vehicles_finished(), 3u);
  EXPECT_EQ(r.all().vehicles_in_network(), 1u);  // a2, at the last tick
  EXPECT_DOUBLE_EQ(r.all().mean_speed_m_s(), 5.0);
  EXPECT_EQ(r.trips_recorded(), 5u);
  EXPECT_EQ(r.partial_trips(), 2u);
  EXPECT_EQ(r.samples_rejected(), kRejected);
  std::map<std::string, double> approaches;
  for (const auto& a : r.approaches()) approaches[a.approach()] = a.totals().co2_g();
  ASSERT_EQ(approaches.size(), want.co2_by_approach.size());
  for (const auto& [name, co2] : want.co2_by_approach) {
    EXPECT_NEAR(approaches[name], co2, tol * co2) << name;
  }
  ASSERT_TRUE(r.has_window());
  EXPECT_EQ(r.last_window().index(), 3u);
  EXPECT_DOUBLE_EQ(r.last_window().start_s(), 15.0);
  EXPECT_DOUBLE_EQ(r.last_window().end_s(), 20.0);
  EXPECT_FALSE(r.last_window().partial());
  EXPECT_NEAR(r.last_window().all().co2_g(), want.last_window_co2, tol * want.last_window_co2);
  // The reports before it grew with the episode.
  bool saw_running = false;
  for (const auto& earlier : dds.reports()) {
    saw_running = saw_running || (earlier.episode_id() == episode && earlier.episode_open());
  }
  EXPECT_TRUE(saw_running);

  // Whole trips on DDS: h1, h2, h3 (a1 lost a step, a2 did not finish).
  ASSERT_TRUE(poll_until([&] { return dds.trips().size() >= 3; }, 5s)) << monitor.logs();
  std::map<std::string, eco_msgs::fleet::TripRecord> published;
  for (const auto& t : dds.trips()) published[t.vehicle_id()] = t;
  ASSERT_EQ(published.size(), 3u);
  for (const char* id : {"h1", "h2", "h3"}) {
    ASSERT_TRUE(published.contains(id)) << id;
    const auto& t = published[id];
    const auto& w = want.trips.at(id);
    EXPECT_EQ(t.scenario_id(), "scn-1");
    EXPECT_EQ(t.approach_edge(), w.first_edge);
    EXPECT_EQ(t.kind(), eco_msgs::fleet::HUMAN);
    EXPECT_NEAR(t.co2_g(), w.co2_g, tol * w.co2_g);
    EXPECT_DOUBLE_EQ(t.arrival_s(), w.arrival_s);
    EXPECT_EQ(t.stops(), w.stops);
  }

  // A clean stop: exit 0, the health file gone.
  monitor.signal(SIGTERM);
  EXPECT_EQ(monitor.wait(10s), 0) << monitor.logs();
  EXPECT_FALSE(fs::exists(health));
  const std::string out = monitor.output();
  EXPECT_NE(out.find(episode + " t="), std::string::npos) << out;
  EXPECT_NE(out.find("trips 5 (partial 2)"), std::string::npos) << out;
  EXPECT_NE(monitor.errors().find("rejected vehicle state with a non-finite speed"),
            std::string::npos);

  // The database: every trip as worked out, the windows, the episode, the run.
  const auto stored = stored_trips(s.db, episode);
  ASSERT_EQ(stored.size(), 5u);
  for (const auto& [id, trip] : want.trips) {
    ASSERT_TRUE(stored.contains(id)) << id;
    expect_trip(stored.at(id), trip);
  }
  fm::EmissionStore store(s.db, {fm::Synchronous::normal, true});
  const auto row = store.episode(episode);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->status, fm::EpisodeStatus::finished);
  EXPECT_TRUE(row->observed_from_start);
  EXPECT_EQ(row->resumptions, 0u);
  EXPECT_EQ(row->scenario_id, "scn-1");
  EXPECT_EQ(row->last_tick, kLastTick);
  double window_sum = 0.0;
  std::size_t fleet_windows = 0;
  for (const auto& w : store.windows(episode)) {
    if (w.group != fm::fleet_group()) continue;
    ++fleet_windows;
    window_sum += w.totals.co2_g;
    EXPECT_FALSE(w.partial);
  }
  EXPECT_EQ(fleet_windows, 4u);
  EXPECT_NEAR(window_sum, want.co2_by_class.at("all"), tol * want.co2_by_class.at("all"));
  EXPECT_NEAR(store.totals(episode).at(fm::fleet_group()).co2_g, want.co2_by_class.at("all"),
              tol * want.co2_by_class.at("all"));
  EXPECT_EQ(store.pragma("journal_mode"), "wal");
  fs::remove_all(s.dir);
}

TEST(EmissionMonitor, KilledAndRestartedMidEpisodeLosesAndDuplicatesNothing) {
  const TestSetup s = set_up("restart");
  const std::string episode = "ep-" + std::to_string(::getpid());
  const Expected want = work_out(s.fleet, episode);
  auto ticks = synthetic_episode(episode);
  constexpr std::uint64_t kKillAfter = 22;  // h1 left at tick 20; h2, a1, a2 are driving
  // After the restart the clocks say how many states their tick has, as the simulator's do: the
  // first samples to a newly matched reader may come by repair, after the next tick's, and a
  // clock without a count would close its tick without them.
  for (std::uint64_t k = kKillAfter + 1; k < ticks.size(); ++k) {
    ticks[k].clock.vehicle_states(static_cast<std::uint32_t>(ticks[k].states.size()));
  }
  Deployment dds(s.domain);

  std::map<std::string, fm::Trip> before;
  {
    MonitorProcess first(monitor_args(s, {"--quiet"}), s.dir / "first");
    ASSERT_TRUE(dds.wait_monitor_ready(15s)) << first.logs();
    dds.episode_event(episode, eco_msgs::sim::EPISODE_STARTED, 0);
    dds.publish(ticks, 0, kKillAfter);
    // Killed once everything up to the tick is committed: trips and the saved totals.
    ASSERT_TRUE(poll_until(
        [&] {
          const auto row = stored_episode(s.db, episode);
          return row && row->last_tick == kKillAfter && stored_trips(s.db, episode).contains("h1");
        },
        5s))
        << first.logs();
    before = stored_trips(s.db, episode);
    first.signal(SIGKILL);
    ASSERT_EQ(first.wait(5s), 128 + SIGKILL);
  }
  ASSERT_EQ(before.size(), 1u);
  expect_trip(before.at("h1"), want.trips.at("h1"));

  const auto matched_before = dds.matches();
  MonitorProcess second(monitor_args(s, {"--quiet"}), s.dir / "second");
  ASSERT_TRUE(dds.wait_monitor_ready(matched_before, 15s)) << second.logs();
  dds.publish(ticks, kKillAfter + 1, kLastTick);
  dds.episode_event(episode, eco_msgs::sim::EPISODE_FINISHED, kLastTick);
  const auto final_report = dds.wait_report(
      [&](const auto& r) { return r.final_report() && r.episode_id() == episode; }, 10s);
  ASSERT_TRUE(final_report) << second.logs();
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait(10s), 0) << second.logs();

  // Nothing recorded before the kill is lost or changed, nothing is twice.
  const auto after = stored_trips(s.db, episode);
  ASSERT_EQ(after.size(), 5u) << second.logs();
  for (const auto& [id, trip] : before) {
    ASSERT_TRUE(after.contains(id));
    EXPECT_EQ(after.at(id), trip) << id;
  }
  // Driving at the restart: partial (they were seen only in part by each run).
  for (const char* id : {"a1", "h2", "a2"}) {
    EXPECT_TRUE(after.at(id).partial) << id;
  }
  // Departed after the restart: whole, and exact.
  expect_trip(after.at("h3"), want.trips.at("h3"));
  // The totals went on from what was saved at the kill: no tick was missed.
  const auto& r = *final_report;
  EXPECT_NEAR(r.all().co2_g(), want.co2_by_class.at("all"), 1e-5 * want.co2_by_class.at("all"));
  EXPECT_EQ(r.all().vehicles_finished(), 4u);
  EXPECT_EQ(r.trips_recorded(), 5u);
  EXPECT_EQ(r.partial_trips(), 3u);

  fm::EmissionStore store(s.db, {fm::Synchronous::normal, true});
  const auto row = store.episode(episode);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->status, fm::EpisodeStatus::finished);
  EXPECT_EQ(row->resumptions, 1u);
  EXPECT_TRUE(row->observed_from_start);  // the first run saw its start
  // The window the restart fell into ([10, 15)) is partial; the others are not.
  for (const auto& w : store.windows(episode)) {
    if (w.group != fm::fleet_group()) continue;
    EXPECT_EQ(w.partial, w.index == 2) << w.index;
  }
  fs::remove_all(s.dir);
}

TEST(EmissionMonitor, SurvivesTheSimulatorFallingSilentAndPicksUpTheNextEpisode) {
  const TestSetup s = set_up("silence", 1.0);
  const std::string first_episode = "ep-a-" + std::to_string(::getpid());
  const std::string next_episode = "ep-b-" + std::to_string(::getpid());
  Deployment dds(s.domain);
  MonitorProcess monitor(monitor_args(s, {"--quiet"}), s.dir / "monitor");
  ASSERT_TRUE(dds.wait_monitor_ready(15s)) << monitor.logs();

  // The simulator dies at tick 15: no end event.
  dds.episode_event(first_episode, eco_msgs::sim::EPISODE_STARTED, 0);
  dds.publish(synthetic_episode(first_episode), 0, 15);
  const auto lost = dds.wait_report(
      [&](const auto& r) { return r.final_report() && r.episode_id() == first_episode; }, 5s);
  ASSERT_TRUE(lost) << monitor.logs();
  EXPECT_FALSE(lost->episode_open());

  // A restarted simulator runs the next episode.
  dds.episode_event(next_episode, eco_msgs::sim::EPISODE_STARTED, 0);
  dds.publish(synthetic_episode(next_episode), 0, kLastTick);
  dds.episode_event(next_episode, eco_msgs::sim::EPISODE_FINISHED, kLastTick);
  const auto done = dds.wait_report(
      [&](const auto& r) { return r.final_report() && r.episode_id() == next_episode; }, 10s);
  ASSERT_TRUE(done) << monitor.logs();
  EXPECT_EQ(done->trips_recorded(), 5u);
  EXPECT_TRUE(monitor.running());
  monitor.signal(SIGINT);
  EXPECT_EQ(monitor.wait(10s), 0) << monitor.logs();

  fm::EmissionStore store(s.db, {fm::Synchronous::normal, true});
  EXPECT_EQ(store.episode(first_episode)->status, fm::EpisodeStatus::lost);
  const auto cut = store.trips(first_episode);
  ASSERT_EQ(cut.size(), 4u);  // h1, a1, h2, a2 were driving at tick 15
  // Cut by the silence, or, on a loaded machine where the next episode's first samples overtake
  // the silence timer, by that episode: either way partial and kept.
  for (const auto& t : cut) {
    EXPECT_TRUE(t.partial) << t.vehicle_id;
    EXPECT_TRUE(t.end == fm::TripEnd::silence || t.end == fm::TripEnd::superseded)
        << t.vehicle_id << " ended as " << static_cast<int>(t.end);
  }
  EXPECT_EQ(store.episode(next_episode)->status, fm::EpisodeStatus::finished);
  const Expected want = work_out(s.fleet, next_episode);
  const auto next = store.trips(next_episode);
  ASSERT_EQ(next.size(), 5u);
  for (const auto& t : next) expect_trip(t, want.trips.at(t.vehicle_id));
  fs::remove_all(s.dir);
}

// ---------------------------------------------------------------------------------------------
// The dashboard's HTTP side, fed by the same real DDS samples.

// The port the monitor printed ("dashboard at http://127.0.0.1:PORT/"), once it did.
int dashboard_port(const MonitorProcess& monitor) {
  int port = 0;
  poll_until(
      [&] {
        const std::string err = monitor.errors();
        const auto at = err.find("dashboard at http://127.0.0.1:");
        if (at == std::string::npos) return false;
        port = std::atoi(err.c_str() + at + std::strlen("dashboard at http://127.0.0.1:"));
        return port > 0;
      },
      5s);
  return port;
}

nlohmann::json get_json(httplib::Client& http, const std::string& path, int want_status = 200) {
  const auto res = http.Get(path.c_str());
  if (!res) {
    ADD_FAILURE() << "GET " << path << ": no answer";
    return nullptr;
  }
  EXPECT_EQ(res->status, want_status) << path << ": " << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << path;
  return nlohmann::json::parse(res->body);
}

// A client that asks for the live stream and then never reads: a stalled browser tab.
class StalledClient {
 public:
  explicit StalledClient(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) ADD_FAILURE() << "connect";
    const std::string req = "GET /api/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
    if (::send(fd_, req.data(), req.size(), 0) != static_cast<ssize_t>(req.size())) {
      ADD_FAILURE() << "send";
    }
  }
  ~StalledClient() { ::close(fd_); }
  StalledClient(const StalledClient&) = delete;
  StalledClient& operator=(const StalledClient&) = delete;

 private:
  int fd_;
};

double metric(const std::string& text, const std::string& series) {
  const auto at = text.find("\n" + series + " ");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no " << series << " in\n" << text;
    return std::nan("");
  }
  return std::strtod(text.c_str() + at + series.size() + 2, nullptr);
}

TEST(EmissionMonitor, ServesTheDashboardJsonAndMetricsOfAnEpisode) {
  const TestSetup s = set_up("dashboard");
  const std::string episode = "ep-" + std::to_string(::getpid());
  const Expected want = work_out(s.fleet, episode);
  // Two seeds of scn-1 under IDM (averaged) and a row of another method (ignored).
  const fs::path baseline = s.dir / "idm.csv";
  std::ofstream(baseline)
      << "scenario_id,method,seed,co2_g_per_veh,mean_speed_m_s,throughput_veh_h\n"
         "scn-1,idm,0,100,8,1000\nscn-1,idm,1,110,9,1100\n"
         "scn-1,nominal,0,1,1,1\n";
  Deployment dds(s.domain);
  MonitorProcess monitor(
      monitor_args(s, {"--quiet", "--http-port", "0", "--idm-baseline", baseline.string()}),
      s.dir / "monitor");
  ASSERT_TRUE(dds.wait_monitor_ready(15s)) << monitor.logs();
  const int port = dashboard_port(monitor);
  ASSERT_GT(port, 0) << monitor.logs();
  httplib::Client http("127.0.0.1", port);
  http.set_read_timeout(5, 0);

  // Every stream taken by clients that never read: more are refused, the rest still served,
  // and the DDS side keeps its pace (the episode below is reported in time).
  std::vector<std::unique_ptr<StalledClient>> stalled;
  for (int i = 0; i < 8; ++i) stalled.push_back(std::make_unique<StalledClient>(port));
  // The status only: a stream that was granted would never end by itself.
  const auto stream_status = [&] {
    int status = 0;
    http.Get(
        "/api/events",
        [&](const httplib::Response& r) {
          status = r.status;
          return false;
        },
        [](const char*, std::size_t) { return false; });
    return status;
  };
  ASSERT_TRUE(poll_until([&] { return stream_status() == 503; }, 5s));

  // The lockstep counts as the simulator's clock carries them: 3 AV-ticks a tick, one missed
  // every tenth tick, stale SPaT every twentieth.
  auto ticks = synthetic_episode(episode);
  for (std::uint64_t k = 0; k < ticks.size(); ++k) {
    ticks[k].clock.commands_applied(3 * k - k / 10);
    ticks[k].clock.commands_missed(k / 10);
    ticks[k].clock.commands_stale_spat(k / 20);
  }
  dds.episode_event(episode, eco_msgs::sim::EPISODE_STARTED, 0);
  dds.publish(ticks, 0, kLastTick);
  dds.episode_event(episode, eco_msgs::sim::EPISODE_FINISHED, kLastTick);
  ASSERT_TRUE(dds.wait_report(
      [&](const auto& r) { return r.final_report() && r.episode_id() == episode; }, 10s))
      << monitor.logs();
  stalled.clear();  // they vanish: their streams end, the monitor carries on

  // /api/live: the last frame is the episode's end.
  nlohmann::json live;
  ASSERT_TRUE(poll_until(
      [&] {
        live = get_json(http, "/api/live");
        return !live["episode"].is_null() && live["episode"]["episode_id"] == episode &&
               live["episode"]["open"] == false;
      },
      5s))
      << live.dump(2);
  const double tol = 1e-5;
  for (const char* c : {"av", "human", "all"}) {
    EXPECT_NEAR(live["totals"][c]["co2_g"].get<double>(), want.co2_by_class.at(c),
                tol * want.co2_by_class.at(c))
        << c;
  }
  EXPECT_EQ(live["episode"]["tick"], kLastTick);
  EXPECT_EQ(live["episode"]["scenario_id"], "scn-1");
  EXPECT_EQ(live["totals"]["all"]["vehicles_finished"], 4);
  double whole_human_co2 = 0.0;
  for (const char* id : {"h1", "h2", "h3"}) whole_human_co2 += want.trips.at(id).co2_g;
  EXPECT_EQ(live["point"]["classes"]["human"]["whole_trips"], 3);
  EXPECT_EQ(live["point"]["classes"]["av"]["whole_trips"], 0);  // a1 lost a step, a2 drove on
  EXPECT_NEAR(live["point"]["classes"]["human"]["whole_trip_co2_g"].get<double>(), whole_human_co2,
              tol * whole_human_co2);
  EXPECT_EQ(live["lockstep"]["commands_missed"], kLastTick / 10);
  EXPECT_EQ(live["lockstep"]["commands_stale_spat"], kLastTick / 20);
  EXPECT_EQ(live["lockstep"]["tick"], kLastTick);
  EXPECT_TRUE(live["lockstep"]["policy"].is_null());  // no policy in this deployment
  EXPECT_NEAR(live["idm_baseline"]["co2_g_per_veh"].get<double>(), 105.0, 1e-12);
  EXPECT_EQ(live["idm_baseline"]["seeds"], 2);
  std::map<std::string, nlohmann::json> services;
  for (const auto& svc : live["services"]) services[svc["name"]] = svc;
  EXPECT_EQ(services["test-monitor"]["up"], true);
  EXPECT_EQ(services["simulator"]["up"], true);  // this test's clock writer is matched
  EXPECT_GE(services["simulator"]["samples"].get<int>(), static_cast<int>(kLastTick));
  EXPECT_EQ(services["policy"]["up"], false);
  EXPECT_TRUE(services["policy"]["last_seen_s"].is_null());
  std::map<std::string, double> approaches;
  for (const auto& a : live["approaches"]) approaches[a["name"]] = a["co2_g"];
  ASSERT_EQ(approaches.size(), want.co2_by_approach.size()) << live["approaches"].dump();
  for (const auto& [name, co2] : want.co2_by_approach) {
    EXPECT_NEAR(approaches[name], co2, tol * co2) << name;
  }

  // The stored episode, its series and the list of runs.
  const auto listed = get_json(http, "/api/episodes");
  ASSERT_EQ(listed["episodes"].size(), 1u) << listed.dump();
  EXPECT_EQ(listed["episodes"][0]["episode_id"], episode);
  EXPECT_EQ(listed["episodes"][0]["status"], "finished");
  const auto stored = get_json(http, "/api/episodes/" + episode);
  EXPECT_EQ(stored["status"], "finished");
  EXPECT_EQ(stored["last_tick"], kLastTick);
  EXPECT_NEAR(stored["totals"]["all"]["co2_g"].get<double>(), want.co2_by_class.at("all"),
              tol * want.co2_by_class.at("all"));
  EXPECT_EQ(stored["approaches"].size(), want.co2_by_approach.size());
  EXPECT_EQ(stored["idm_baseline"]["scenario_id"], "scn-1");
  const auto series = get_json(http, "/api/episodes/" + episode + "/series");
  const auto& points = series["points"];
  ASSERT_FALSE(points.empty());
  for (std::size_t i = 1; i < points.size(); ++i) {
    EXPECT_GT(points[i]["tick"].get<int>(), points[i - 1]["tick"].get<int>());
    EXPECT_GE(points[i]["classes"]["all"]["co2_g"].get<double>(),
              points[i - 1]["classes"]["all"]["co2_g"].get<double>());
  }
  const auto& last = points.back();
  EXPECT_EQ(last["tick"], kLastTick);
  EXPECT_NEAR(last["classes"]["av"]["co2_g"].get<double>(), want.co2_by_class.at("av"),
              tol * want.co2_by_class.at("av"));
  EXPECT_EQ(last["commands_missed"], kLastTick / 10);
  const auto later = get_json(
      http, "/api/episodes/" + episode + "/series?after_tick=" + std::to_string(kLastTick));
  EXPECT_TRUE(later["points"].empty());

  // /metrics in Prometheus' text format.
  const auto res = http.Get("/metrics");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
  const std::string m = res->body;
  EXPECT_NE(m.find("# TYPE eco_fleet_co2_grams gauge\n"), std::string::npos) << m;
  EXPECT_NEAR(metric(m, "eco_fleet_co2_grams{class=\"human\"}"), want.co2_by_class.at("human"),
              tol * want.co2_by_class.at("human"));
  EXPECT_NEAR(metric(m, "eco_fleet_co2_grams{class=\"all\"}"), want.co2_by_class.at("all"),
              tol * want.co2_by_class.at("all"));
  EXPECT_EQ(metric(m, "eco_fleet_vehicles_finished{class=\"all\"}"), 4.0);
  EXPECT_EQ(metric(m, "eco_fleet_mean_speed_meters_per_second{class=\"all\"}"), 5.0);
  EXPECT_EQ(metric(m, "eco_lockstep_commands_missed"), static_cast<double>(kLastTick / 10));
  EXPECT_EQ(metric(m, "eco_service_up{service=\"simulator\"}"), 1.0);
  EXPECT_EQ(metric(m, "eco_service_up{service=\"policy\"}"), 0.0);
  EXPECT_EQ(metric(m, "eco_episode_open"), 0.0);
  EXPECT_EQ(metric(m, "eco_monitor_samples_rejected_total"), static_cast<double>(kRejected));

  // The live stream, now that the stalled clients are gone: frames as server-sent events.
  std::string stream;
  ASSERT_TRUE(poll_until(
      [&] {
        stream.clear();
        http.Get("/api/events", [&](const char* data, std::size_t n) {
          stream.append(data, n);
          return stream.find("\n\n", stream.find("event: frame")) == std::string::npos;
        });
        return stream.find("event: frame") != std::string::npos;
      },
      5s))
      << stream;
  const auto data = stream.find("data: ");
  ASSERT_NE(data, std::string::npos) << stream;
  const auto frame =
      nlohmann::json::parse(stream.substr(data + 6, stream.find('\n', data) - data - 6));
  EXPECT_EQ(frame["episode"]["episode_id"], episode);
  EXPECT_GT(frame["sequence"].get<int>(), 0);

  // Bad paths, ids, parameters and methods: 4xx with a message.
  for (const auto& [path, status] : std::vector<std::pair<std::string, int>>{
           {"/api/episodes/no-such-episode", 404},
           {"/api/episodes/no-such-episode/series", 404},
           {"/api/episodes/bad%20id", 400},
           {"/api/episodes?limit=0", 400},
           {"/api/episodes?limit=ten", 400},
           {"/api/episodes?colour=red", 400},
           {"/api/episodes/" + episode + "/series?after_tick=-1", 400},
           {"/api/live?x=1", 400},
           {"/api/nothing", 404},
           {"/no-such-file.js", 404}}) {
    const auto error = get_json(http, path, status);
    EXPECT_TRUE(error.contains("error") && !error["error"].get<std::string>().empty()) << path;
  }
  const auto post = http.Post("/api/live", "x", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  const auto page = http.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("uPlot.iife.min.js"), std::string::npos);
  EXPECT_EQ(page->get_header_value("Content-Security-Policy").rfind("default-src 'self'", 0), 0u);

  monitor.signal(SIGTERM);
  EXPECT_EQ(monitor.wait(10s), 0) << monitor.logs();
  fs::remove_all(s.dir);
}

}  // namespace
}  // namespace eco
