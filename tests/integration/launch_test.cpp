// The real eco-launch on compose files written here, with small shell services: dependency order
// and health gating, prefixed logs, restarts, unhealthy services, --exit-with, Ctrl-C and SIGTERM
// shutdowns (reverse order, no process left), SIGKILL after the grace period, `config`, and bad
// input. Every wait polls with a deadline; nothing sleeps longer than it must.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return condition();
}

// Running, not a zombie: an orphan reaped late is no longer running.
bool running(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const auto close = stat.rfind(')');
  if (close == std::string::npos || close + 2 >= stat.size()) return false;
  const char state = stat[close + 2];
  return state != 'Z' && state != 'X';
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A folder of its own per test, removed unless the test failed (then kept for a look).
class LaunchIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "eco-launch-test-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    if (HasFailure()) {
      std::cerr << "kept " << dir_ << "\n";
    } else {
      fs::remove_all(dir_);
    }
  }

  fs::path path(const std::string& name) const { return dir_ / name; }
  void compose(const std::string& text) const { write_file(path("compose.yaml"), text); }
  bool exists(const std::string& name) const { return fs::exists(path(name)); }
  bool wait_for_file(const std::string& name, std::chrono::milliseconds timeout = 10s) const {
    return wait_until([&] { return !read_file(path(name)).empty(); }, timeout);
  }
  pid_t pid_in(const std::string& name) const {
    EXPECT_TRUE(wait_for_file(name)) << name;
    return static_cast<pid_t>(std::atol(read_file(path(name)).c_str()));
  }
  std::size_t line_count(const std::string& name) const {
    return lines_of(read_file(path(name))).size();
  }

  fs::path dir_;
};

// eco-launch in the test folder, its stdout and stderr in files there.
class Launch {
 public:
  Launch(const fs::path& dir, std::vector<std::string> args) : dir_(dir) {
    args.insert(args.begin(), ECO_LAUNCH);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string out = (dir / "stdout.txt").string();
    const std::string err = (dir / "stderr.txt").string();
    pid_ = ::fork();
    if (pid_ == 0) {
      if (::chdir(dir.c_str()) != 0) ::_exit(126);
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::execv(ECO_LAUNCH, argv.data());
      ::_exit(127);
    }
  }
  ~Launch() {
    if (exited_) return;
    // A failed test must not leave eco-launch (or its services) behind.
    ::kill(pid_, SIGTERM);
    if (!wait_exit(15s)) {
      ::kill(pid_, SIGKILL);
      wait_exit(5s);
    }
  }
  Launch(const Launch&) = delete;
  Launch& operator=(const Launch&) = delete;

  void signal(int s) const { ::kill(pid_, s); }

  // The exit code, or nullopt when it is still running after `timeout`.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout) {
    if (exited_) return code_;
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return code_;
      }
      if (Clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(10ms);
    }
  }

  std::string out() const { return read_file(dir_ / "stdout.txt"); }
  std::string err() const { return read_file(dir_ / "stderr.txt"); }

 private:
  fs::path dir_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
};

std::vector<std::string> up(std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"-f", "compose.yaml", "--log-dir", "logs"};
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back("up");
  return args;
}

long long timestamp_in(const fs::path& p) { return std::atoll(read_file(p).c_str()); }

// ---------------------------------------------------------------------------------------------
TEST_F(LaunchIntegration, DependentStartsOnlyOnceItsDependenciesAreReady) {
  compose(R"(services:
  web:
    command: ["sh", "-c", "date +%s%N > web.started; exec sleep 60"]
    depends_on:
      db: {condition: service_healthy}
      migrate: {condition: service_completed_successfully}
      cache: {condition: service_started}
  db:
    command: ["sh", "-c", "sleep 1; date +%s%N > db.ready; exec sleep 60"]
    healthcheck:
      test: ["CMD", "test", "-f", "db.ready"]
      interval: 100ms
      timeout: 1s
      retries: 3
      start_period: 5s
  migrate:
    command: ["sh", "-c", "sleep 0.3; date +%s%N > migrate.done"]
  cache:
    command: ["sh", "-c", "date +%s%N > cache.started; exec sleep 60"]
  unrelated:
    command: ["sh", "-c", "touch unrelated.ran; exec sleep 60"]
)");
  Launch launch(dir_, up({"--only", "web"}));
  ASSERT_TRUE(wait_for_file("web.started")) << launch.err();
  EXPECT_GE(timestamp_in(path("web.started")), timestamp_in(path("db.ready")));
  EXPECT_GE(timestamp_in(path("web.started")), timestamp_in(path("migrate.done")));
  EXPECT_GE(timestamp_in(path("web.started")), timestamp_in(path("cache.started")));
  const std::string err = launch.err();
  EXPECT_LT(err.find("db: healthy"), err.find("web: started")) << err;
  EXPECT_LT(err.find("migrate: exited with code 0"), err.find("web: started")) << err;
  EXPECT_FALSE(exists("unrelated.ran"));  // --only web: web and what it depends on
  EXPECT_FALSE(contains(err, "unrelated"));
  launch.signal(SIGINT);
  EXPECT_EQ(launch.wait_exit(5s), 0) << launch.err();
}

TEST_F(LaunchIntegration, PrefixesLinesOnStdoutAndWritesLogFiles) {
  compose(R"(services:
  short:
    command: ["sh", "-c", "echo hello from short; echo to stderr >&2; printf 'no newline'"]
  a-longer-name:
    command: "echo line one; echo line two"
)");
  Launch launch(dir_, up());
  ASSERT_EQ(launch.wait_exit(10s), 0) << launch.err();  // every service ended with 0
  const std::string out = launch.out();
  EXPECT_TRUE(contains(out, "short         | hello from short\n")) << out;
  EXPECT_TRUE(contains(out, "short         | to stderr\n")) << out;
  EXPECT_TRUE(contains(out, "short         | no newline\n")) << out;
  // Each service's lines keep their order; the two services run at once, so theirs interleave.
  const auto one = out.find("a-longer-name | line one\n");
  const auto two = out.find("a-longer-name | line two\n");
  EXPECT_TRUE(one != std::string::npos && two != std::string::npos && one < two) << out;
  EXPECT_FALSE(contains(out, "\033[")) << "colour on a pipe";
  for (const auto& line : lines_of(out)) {
    EXPECT_TRUE(line.rfind("short         | ", 0) == 0 || line.rfind("a-longer-name | ", 0) == 0)
        << line;
  }
  const std::string short_log = read_file(path("logs/short.log"));
  EXPECT_TRUE(contains(short_log, "hello from short\n")) << short_log;
  EXPECT_TRUE(contains(short_log, "to stderr\n"));
  EXPECT_TRUE(contains(short_log, "no newline\n"));
  EXPECT_TRUE(contains(short_log, "] exited with code 0\n"));  // the runner's events, marked
  const std::string long_log = read_file(path("logs/a-longer-name.log"));
  EXPECT_TRUE(contains(long_log, "line one\nline two\n")) << long_log;
  EXPECT_FALSE(contains(long_log, "hello"));
  EXPECT_TRUE(contains(launch.err(), "every service has ended"));

  Launch again(dir_, up());  // log files are appended to
  ASSERT_EQ(again.wait_exit(10s), 0);
  const std::string twice = read_file(path("logs/a-longer-name.log"));
  EXPECT_EQ(twice.find("line one"), long_log.find("line one"));
  EXPECT_NE(twice.rfind("line one"), twice.find("line one"));
}

TEST_F(LaunchIntegration, RestartsFailingServicesAsTheirPolicySays) {
  compose(R"(services:
  flaky:
    command: |
      n=$$(cat count 2>/dev/null || echo 0); n=$$((n+1)); echo $$n > count
      if [ $$n -le 2 ]; then echo "attempt $$n fails"; exit 1; fi
      echo "attempt $$n stays up"; touch up; exec sleep 60
    restart: on-failure
  limited:
    command: ["sh", "-c", "echo x >> tries; exit 2"]
    restart: on-failure:2
  once:
    command: ["sh", "-c", "echo x >> runs; exit 1"]
    restart: "no"
  done-ok:
    command: ["sh", "-c", "echo x >> ok-runs; exit 0"]
    restart: on-failure
)");
  Launch launch(dir_, up());
  ASSERT_TRUE(wait_until([&] { return exists("up"); }, 10s)) << launch.err();
  EXPECT_EQ(read_file(path("count")), "3\n");
  ASSERT_TRUE(wait_until(
      [&] { return contains(launch.err(), "limited: exited with code 2; not restarted"); }, 10s))
      << launch.err();
  EXPECT_EQ(line_count("tries"), 3u);  // the first run and 2 restarts
  EXPECT_EQ(line_count("runs"), 1u);
  EXPECT_EQ(line_count("ok-runs"), 1u);  // on-failure: exit 0 is not a failure
  const std::string err = launch.err();
  EXPECT_TRUE(contains(err, "flaky: exited with code 1; restart 1 in 250ms")) << err;
  EXPECT_TRUE(contains(err, "flaky: exited with code 1; restart 2 in 500ms")) << err;
  EXPECT_TRUE(contains(err, "limited: exited with code 2; restart 2 of 2 in 500ms")) << err;
  EXPECT_TRUE(contains(err, "limited: exited with code 2; not restarted (restart: on-failure:2)"))
      << err;
  EXPECT_TRUE(contains(launch.out(), "flaky   | attempt 1 fails\n")) << launch.out();
  EXPECT_TRUE(contains(launch.out(), "flaky   | attempt 3 stays up\n")) << launch.out();
  launch.signal(SIGINT);
  EXPECT_EQ(launch.wait_exit(5s), 0) << launch.err();
  EXPECT_EQ(read_file(path("count")), "3\n");  // not restarted by the shutdown
}

TEST_F(LaunchIntegration, ReportsUnhealthyServicesAndRestartsThemByPolicy) {
  compose(R"(services:
  sick:
    command: ["sh", "-c", "echo run >> runs; exec sleep 60"]
    healthcheck:
      test: ["CMD-SHELL", "echo not ready; exit 1"]
      interval: 100ms
      retries: 2
    restart: unless-stopped
  hung:
    command: ["sh", "-c", "echo run >> hung-runs; exec sleep 60"]
    healthcheck:
      test: ["CMD", "sleep", "5"]
      interval: 100ms
      timeout: 200ms
      retries: 1
    restart: "no"
)");
  Launch launch(dir_, up());
  ASSERT_TRUE(wait_until([&] { return line_count("runs") >= 2; }, 10s)) << launch.err();
  ASSERT_TRUE(wait_until([&] { return contains(launch.err(), "hung: unhealthy"); }, 5s))
      << launch.err();
  const std::string err = launch.err();
  EXPECT_TRUE(contains(err, "sick: unhealthy: 2 failed checks in a row; last: not ready")) << err;
  EXPECT_TRUE(contains(err, "sick: stopping to restart it (restart: unless-stopped)")) << err;
  EXPECT_TRUE(contains(err, "sick: restarted")) << err;
  EXPECT_TRUE(
      contains(err, "hung: unhealthy: 1 failed checks in a row; last: timed out after 200ms"))
      << err;
  EXPECT_FALSE(contains(err, "hung: stopping"));  // restart: no only reports
  EXPECT_EQ(line_count("hung-runs"), 1u);
  launch.signal(SIGINT);
  EXPECT_EQ(launch.wait_exit(5s), 0) << launch.err();
}

TEST_F(LaunchIntegration, ExitWithStopsEverythingAndPassesTheExitCodeOn) {
  compose(R"(services:
  server:
    command: ["sh", "-c", "echo $$$$ > server.pid; touch server.ok; exec sleep 60"]
    healthcheck: {test: [CMD, test, -f, server.ok], interval: 100ms}
    restart: unless-stopped
  job:
    command: ["sh", "-c", "echo x >> job-runs; echo working; sleep 0.2; exit 7"]
    depends_on: {server: {condition: service_healthy}}
    restart: on-failure:1
)");
  Launch launch(dir_, up({"--exit-with", "job"}));
  const auto code = launch.wait_exit(10s);
  ASSERT_TRUE(code.has_value()) << launch.err();
  EXPECT_EQ(*code, 7) << launch.err();
  EXPECT_EQ(line_count("job-runs"), 2u);  // its policy restarted it once first
  EXPECT_TRUE(contains(launch.err(), "stopping every service: job has ended")) << launch.err();
  EXPECT_TRUE(wait_until([&] { return !running(pid_in("server.pid")); }, 2s));
  EXPECT_TRUE(contains(launch.out(), "job    | working\n")) << launch.out();

  compose("services:\n  ghost:\n    command: [no-such-program-here]\n");
  Launch missing(dir_, up({"--exit-with", "ghost"}));
  EXPECT_EQ(missing.wait_exit(5s), 127);
  EXPECT_TRUE(
      contains(missing.err(), "ghost: cannot start: no-such-program-here: not found on PATH"))
      << missing.err();
}

TEST_F(LaunchIntegration, InterruptStopsServicesInReverseOrderAndLeavesNothing) {
  compose(R"(services:
  base:
    command: ["sh", "-c", "echo $$$$ > base.pid; trap 'echo base >> stopped; exit 0' TERM; while :; do sleep 0.1; done"]
    healthcheck: {test: [CMD, "true"], interval: 100ms}
    restart: unless-stopped
  middle:
    command: ["sh", "-c", "echo $$$$ > middle.pid; trap 'echo middle >> stopped; exit 0' TERM; while :; do sleep 0.1; done"]
    depends_on: {base: {condition: service_healthy}}
    healthcheck: {test: [CMD, "true"], interval: 100ms}
    restart: unless-stopped
  top:
    command: ["sh", "-c", "sleep 300 & echo $$! > top-child.pid; echo $$$$ > top.pid; trap 'echo top >> stopped; sleep 0.3; exit 0' TERM; while :; do sleep 0.1; done"]
    depends_on: {middle: {condition: service_healthy}}
    restart: always
)");
  Launch launch(dir_, up());
  std::vector<pid_t> pids;
  for (const char* f : {"base.pid", "middle.pid", "top.pid", "top-child.pid"})
    pids.push_back(pid_in(f));
  for (pid_t p : pids) EXPECT_TRUE(running(p)) << p;
  launch.signal(SIGINT);
  const auto code = launch.wait_exit(10s);
  ASSERT_TRUE(code.has_value()) << launch.err();
  EXPECT_EQ(*code, 0) << launch.err();
  EXPECT_EQ(read_file(path("stopped")), "top\nmiddle\nbase\n");
  EXPECT_TRUE(wait_until([&] { return std::none_of(pids.begin(), pids.end(), running); }, 2s));
  for (pid_t p : pids) EXPECT_FALSE(running(p)) << p;
  const std::string err = launch.err();
  EXPECT_TRUE(contains(err, "stopping every service: got SIGINT")) << err;
  EXPECT_FALSE(contains(err, "restarted")) << err;        // no policy restarts during a shutdown
  EXPECT_FALSE(contains(err, "sending SIGKILL")) << err;  // each stopped on SIGTERM
}

TEST_F(LaunchIntegration, KillsAServiceThatIgnoresSigtermAfterTheGracePeriod) {
  compose(R"(services:
  stubborn:
    command: ["sh", "-c", "trap '' TERM; echo $$$$ > stubborn.pid; while :; do sleep 0.1; done"]
    stop_grace_period: 1s
  polite:
    command: ["sh", "-c", "echo $$$$ > polite.pid; exec sleep 60"]
)");
  {
    Launch launch(dir_, up());
    const pid_t stubborn = pid_in("stubborn.pid");
    const pid_t polite = pid_in("polite.pid");
    const auto t0 = Clock::now();
    launch.signal(SIGTERM);
    const auto code = launch.wait_exit(8s);
    const auto took = Clock::now() - t0;
    ASSERT_TRUE(code.has_value()) << launch.err();
    EXPECT_EQ(*code, 0) << launch.err();
    EXPECT_GE(took, 900ms);
    EXPECT_LT(took, 4s);
    const std::string err = launch.err();
    EXPECT_TRUE(contains(err, "stubborn: still running 1s after SIGTERM: sending SIGKILL")) << err;
    EXPECT_TRUE(contains(err, "stubborn: stopped: killed by SIGKILL")) << err;
    EXPECT_TRUE(contains(err, "polite: stopped: killed by SIGTERM")) << err;
    EXPECT_TRUE(wait_until([&] { return !running(stubborn) && !running(polite); }, 2s));
  }
  fs::remove(path("stubborn.pid"));
  {
    Launch launch(dir_, up({"--grace", "300ms"}));  // replaces stop_grace_period
    const pid_t stubborn = pid_in("stubborn.pid");
    const auto t0 = Clock::now();
    launch.signal(SIGINT);
    ASSERT_EQ(launch.wait_exit(8s), 0) << launch.err();
    EXPECT_LT(Clock::now() - t0, 3s);  // the message below tells 300ms from the file's 1s
    EXPECT_TRUE(contains(launch.err(), "stubborn: still running 300ms after SIGTERM"))
        << launch.err();
    EXPECT_TRUE(wait_until([&] { return !running(stubborn); }, 2s));
  }
  fs::remove(path("stubborn.pid"));
  {
    Launch launch(dir_, up({"--grace", "30s"}));  // a second Ctrl-C does not wait for it
    const pid_t stubborn = pid_in("stubborn.pid");
    launch.signal(SIGINT);
    ASSERT_TRUE(wait_until([&] { return contains(launch.err(), "stubborn: stopping"); }, 2s));
    const auto t0 = Clock::now();
    launch.signal(SIGINT);
    ASSERT_EQ(launch.wait_exit(5s), 0) << launch.err();
    EXPECT_LT(Clock::now() - t0, 2s);
    EXPECT_TRUE(contains(launch.err(), "got SIGINT again: killing every service now"))
        << launch.err();
    EXPECT_TRUE(wait_until([&] { return !running(stubborn); }, 2s));
  }
}

TEST_F(LaunchIntegration, SetAppendsOptionsAndEnvironmentReachesTheService) {
  compose(R"(x-native:
  environment: {WHO: native}
services:
  echo:
    command: ["sh", "-c", "echo \"args: $$* who: $$WHO greeting: $$GREETING\"", "sh"]
    environment:
      WHO: container
      GREETING: "${ECO_TEST_GREETING:-hi}"
)");
  Launch launch(dir_, up({"--set", "echo.name=a b", "--set", "echo.flag", "--exit-with", "echo"}));
  ASSERT_EQ(launch.wait_exit(5s), 0) << launch.err();
  EXPECT_TRUE(contains(launch.out(), "echo | args: --name a b --flag who: native greeting: hi\n"))
      << launch.out();
}

TEST_F(LaunchIntegration, ConfigPrintsThePlanAndBadInputIsRefused) {
  {
    Launch launch(dir_, {"-f", std::string(ECO_SOURCE_DIR) + "/deploy/compose.yaml", "config"});
    ASSERT_EQ(launch.wait_exit(5s), 0) << launch.err();
    const std::string out = launch.out();
    EXPECT_TRUE(contains(out, "start order: emission-monitor, spat, policy, simulator\n")) << out;
    EXPECT_TRUE(contains(out,
                         "depends on:  emission-monitor (service_healthy), spat (service_healthy), "
                         "policy (service_healthy)"))
        << out;
    EXPECT_TRUE(contains(out, "restart:     on-failure\n")) << out;
    EXPECT_TRUE(contains(launch.err(), "container-only keys, ignored by eco-launch"))
        << launch.err();
  }
  compose("services:\n  a:\n    command: [x]\n    restart: sometimes\n");
  {
    Launch launch(dir_, up());
    EXPECT_EQ(launch.wait_exit(5s), 2);
    EXPECT_TRUE(contains(launch.err(),
                         "compose.yaml:4:14: key 'services.a.restart': 'sometimes' is not allowed"))
        << launch.err();
  }
  compose(
      "services:\n  a: {command: [x], depends_on: [b]}\n  b: {command: [x], depends_on: [a]}\n");
  {
    Launch launch(dir_, up());
    EXPECT_EQ(launch.wait_exit(5s), 2);
    EXPECT_TRUE(contains(launch.err(),
                         "compose.yaml:2: services depend on each other in a cycle: a -> b -> a"))
        << launch.err();
  }
  compose("services:\n  a: {command: [\"true\"]}\n");
  {
    Launch launch(dir_, up({"--exit-with", "b"}));
    EXPECT_EQ(launch.wait_exit(5s), 2);
    EXPECT_TRUE(contains(launch.err(), "--exit-with b: not a service of the plan")) << launch.err();
  }
}

}  // namespace
