#include "dashboard/dashboard_server.hpp"

#include <httplib.h>

#include <atomic>
#include <cctype>
#include <charconv>
#include <limits>
#include <mutex>
#include <optional>
#include <set>

#include "dashboard/json_view.hpp"
#include "dashboard/prometheus.hpp"
#include "dashboard/web_assets.hpp"

namespace eco::dashboard {
namespace fm = fleet_monitor;
using nlohmann::json;
namespace {

// How long a stream waits for a frame before it checks its client and the server again.
constexpr std::chrono::milliseconds kStreamPoll{500};
constexpr std::size_t kMaxEpisodeIdLength = 200;
constexpr long kMaxListed = 1000;

void send_json(httplib::Response& res, const json& body, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, {{"error", message}}, status);
}

// Parameters outside `allowed` are refused, so a typo does not silently change nothing.
std::optional<std::string> unknown_parameter(const httplib::Request& req,
                                             const std::set<std::string>& allowed) {
  for (const auto& [name, value] : req.params) {
    if (!allowed.contains(name)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      return "unknown parameter '" + name + "'" +
             (list.empty() ? " (this endpoint takes none)" : " (allowed: " + list + ")");
    }
  }
  return std::nullopt;
}

// A whole decimal number in [min, max]; the message names the parameter otherwise.
std::optional<long> integer_parameter(const httplib::Request& req, const std::string& name,
                                      long min, long max, std::string& error) {
  if (!req.has_param(name.c_str())) return std::nullopt;
  const std::string text = req.get_param_value(name.c_str());
  long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < min || value > max) {
    error = "parameter '" + name + "' must be a whole number from " + std::to_string(min) + " to " +
            std::to_string(max) + ", got '" + text + "'";
  }
  return value;
}

// Episode ids are the simulator's (scenario, seed, start time): letters, digits and . _ - : @ +
std::optional<std::string> bad_episode_id(const std::string& id) {
  if (id.empty() || id.size() > kMaxEpisodeIdLength) {
    return "an episode id has 1 to " + std::to_string(kMaxEpisodeIdLength) + " characters";
  }
  for (const unsigned char c : id) {
    if (std::isalnum(c) == 0 &&
        std::string_view("._-:@+").find(static_cast<char>(c)) == std::string_view::npos) {
      return "an episode id has letters, digits and . _ - : @ + only";
    }
  }
  return std::nullopt;
}

}  // namespace

// The handlers, with what they share: the board, the baselines and the database reader.
class DashboardServer::Routes {
 public:
  Routes(fm::LiveBoard& board, std::filesystem::path database, IdmBaselines baselines)
      : board_(board), database_(std::move(database)), baselines_(std::move(baselines)) {}

  void install(httplib::Server& s) {
    s.Get("/", [this](const auto& req, auto& res) { asset(req, res, "/index.html"); });
    s.Get("/api/live", [this](const auto& req, auto& res) { live(req, res); });
    s.Get("/api/events", [this](const auto& req, auto& res) { events(req, res); });
    s.Get("/api/episodes", [this](const auto& req, auto& res) { episodes(req, res); });
    s.Get(R"(/api/episodes/([^/]+))", [this](const auto& req, auto& res) { episode(req, res); });
    s.Get(R"(/api/episodes/([^/]+)/series)",
          [this](const auto& req, auto& res) { series(req, res); });
    s.Get("/metrics", [this](const auto& req, auto& res) { metrics(req, res); });
    s.Get(R"(/api/.*)", [](const auto& req, auto& res) {
      send_error(res, 404, "no endpoint " + req.path + " (see /api/live, /api/episodes)");
    });
    s.Get(R"(/.*)", [this](const auto& req, auto& res) { asset(req, res, req.path); });
    const auto not_allowed = [](const httplib::Request& req, httplib::Response& res) {
      send_error(res, 405, req.method + " is not served here: the dashboard is read-only (GET)");
    };
    s.Post(R"(/.*)", not_allowed);
    s.Put(R"(/.*)", not_allowed);
    s.Patch(R"(/.*)", not_allowed);
    s.Delete(R"(/.*)", not_allowed);
  }

  void stop() { stopping_ = true; }

 private:
  void asset(const httplib::Request& req, httplib::Response& res, const std::string& path) {
    if (const auto bad = unknown_parameter(req, {})) return send_error(res, 400, *bad);
    const WebAsset* a = find_web_asset(path);
    if (a == nullptr) return send_error(res, 404, "no file " + path + " (the page is at /)");
    // Only this server's own files, scripts and connections: the page asks no other host.
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:");
    res.set_content(std::string(a->body), std::string(content_type_of(path)).c_str());
  }

  void live(const httplib::Request& req, httplib::Response& res) {
    if (const auto bad = unknown_parameter(req, {})) return send_error(res, 400, *bad);
    send_json(res, frame_json(board_.latest(), baselines_));
  }

  void events(const httplib::Request& req, httplib::Response& res) {
    if (const auto bad = unknown_parameter(req, {})) return send_error(res, 400, *bad);
    auto stream = board_.open_stream();
    if (!stream) return send_error(res, 503, "all live streams are taken; try again later");
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, stream](std::size_t, httplib::DataSink& sink) {
          if (stopping_ || !sink.is_writable()) return false;
          const fm::FramePtr frame = stream->next(kStreamPoll);
          if (!frame) {
            // Dropped (its client fell behind), closed (shutdown), or just quiet: a comment
            // keeps the connection open and finds a vanished client.
            if (stream->dropped() || stream->closed() || stopping_) return false;
            static constexpr std::string_view kKeepAlive = ": keep-alive\n\n";
            return sink.write(kKeepAlive.data(), kKeepAlive.size());
          }
          const std::string event = "event: frame\nid: " + std::to_string(frame->sequence) +
                                    "\ndata: " + frame_json(frame, baselines_).dump() + "\n\n";
          return sink.write(event.data(), event.size());
        },
        [this, stream](bool) { board_.close_stream(stream); });
  }

  void episodes(const httplib::Request& req, httplib::Response& res) {
    if (const auto bad = unknown_parameter(req, {"limit"})) return send_error(res, 400, *bad);
    std::string error;
    const long limit = integer_parameter(req, "limit", 1, kMaxListed, error).value_or(100);
    if (!error.empty()) return send_error(res, 400, error);
    with_store(res, [&](fm::EmissionStore& store) {
      send_json(res, episodes_json(store.episodes(static_cast<std::size_t>(limit))));
    });
  }

  void episode(const httplib::Request& req, httplib::Response& res) {
    if (const auto bad = unknown_parameter(req, {})) return send_error(res, 400, *bad);
    const std::string id = req.matches[1];
    if (const auto bad = bad_episode_id(id)) return send_error(res, 400, *bad);
    with_store(res, [&](fm::EmissionStore& store) {
      const auto record = store.episode(id);
      if (!record) return send_error(res, 404, "no episode '" + id + "' in the database");
      send_json(res, episode_json(*record, store.totals(id), baselines_));
    });
  }

  void series(const httplib::Request& req, httplib::Response& res) {
    if (const auto bad = unknown_parameter(req, {"after_tick"})) {
      return send_error(res, 400, *bad);
    }
    const std::string id = req.matches[1];
    if (const auto bad = bad_episode_id(id)) return send_error(res, 400, *bad);
    std::string error;
    const auto after =
        integer_parameter(req, "after_tick", 0, std::numeric_limits<long>::max(), error);
    if (!error.empty()) return send_error(res, 400, error);
    with_store(res, [&](fm::EmissionStore& store) {
      if (!store.episode(id))
        return send_error(res, 404, "no episode '" + id + "' in the database");
      std::optional<std::uint64_t> from;
      if (after) from = static_cast<std::uint64_t>(*after);
      send_json(res, series_json(id, store.series(id, from)));
    });
  }

  void metrics(const httplib::Request& req, httplib::Response& res) {
    if (const auto bad = unknown_parameter(req, {})) return send_error(res, 400, *bad);
    res.set_content(metrics_text(board_.latest(), {board_.streams(), board_.streams_dropped()}),
                    "text/plain; version=0.0.4; charset=utf-8");
  }

  // The database through one read-only connection, opened on first use (the monitor created
  // the file before the server started) and again after an error.
  template <typename F>
  void with_store(httplib::Response& res, F&& use) {
    std::lock_guard lock(store_mutex_);
    try {
      if (!store_) store_.emplace(database_, fm::StoreOptions{fm::Synchronous::normal, true});
      use(*store_);
    } catch (const fm::StoreError& e) {
      store_.reset();
      send_error(res, 503, std::string("cannot read the database: ") + e.what());
    }
  }

  fm::LiveBoard& board_;
  std::filesystem::path database_;
  IdmBaselines baselines_;
  std::mutex store_mutex_;
  std::optional<fm::EmissionStore> store_;
  std::atomic<bool> stopping_{false};
};

DashboardServer::DashboardServer(const fm::DashboardConfig& config, fm::LiveBoard& board,
                                 std::filesystem::path database, IdmBaselines baselines)
    : config_(config),
      routes_(std::make_unique<Routes>(board, std::move(database), std::move(baselines))),
      server_(std::make_unique<httplib::Server>()) {
  httplib::Server& s = *server_;
  // One thread per open stream, and a few for everything else.
  const std::size_t threads = config.max_streams + 4;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  // A client that stops reading holds its thread for at most this long.
  s.set_write_timeout(2, 0);
  s.set_read_timeout(5, 0);
  // An idle keep-alive connection holds its thread this long, and delays shutdown as much.
  s.set_keep_alive_timeout(2);
  s.set_payload_max_length(64 * 1024);
  routes_->install(s);
  s.set_exception_handler([](const auto&, auto& res, std::exception_ptr ep) {
    std::string what = "unknown";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    send_error(res, 500, "internal error: " + what);
  });
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    // httplib's own refusals (a malformed request, a POST without a length) carry no body.
    if (res.body.empty()) {
      send_error(res, res.status,
                 "cannot serve " + req.method + " " + req.path + " (HTTP " +
                     std::to_string(res.status) + ")");
    }
  });
  if (config.port == 0) {
    port_ = s.bind_to_any_port(config.bind);
  } else {
    port_ = s.bind_to_port(config.bind, config.port) ? config.port : -1;
  }
  if (port_ <= 0) {
    throw DashboardError("cannot listen on " + config.bind + ":" + std::to_string(config.port) +
                         " (in use, or not an address of this host)");
  }
  thread_ = std::thread([&s] { s.listen_after_bind(); });
}

DashboardServer::~DashboardServer() {
  routes_->stop();
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string DashboardServer::url() const {
  const bool v6 = config_.bind.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + config_.bind + "]" : config_.bind) + ":" + std::to_string(port_) +
         "/";
}

}  // namespace eco::dashboard
