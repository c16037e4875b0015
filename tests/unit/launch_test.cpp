// eco-launch without processes: compose durations and interpolation, the compose file's
// parsing and every kind of validation error, the start order and cycles, --only and --set,
// restart decisions, the health state machine, and line splitting of service output.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "config/yaml_section.hpp"
#include "launch/compose_file.hpp"
#include "launch/duration.hpp"
#include "launch/environment.hpp"
#include "launch/health.hpp"
#include "launch/interpolation.hpp"
#include "launch/log_mux.hpp"
#include "launch/plan.hpp"
#include "launch/restart_policy.hpp"

namespace eco::launch {
namespace {

using namespace std::chrono_literals;

VariableLookup lookup_of(std::map<std::string, std::string> vars) {
  return [vars](const std::string& name) -> std::optional<std::string> {
    const auto it = vars.find(name);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

ComposeProject load(const std::string& text, std::map<std::string, std::string> vars = {}) {
  LoadOptions options;
  options.lookup = lookup_of(std::move(vars));
  return load_compose_text(text, "compose.yaml", "/project", options);
}

// The message of the ConfigError that loading `text` throws, or "" when it loads.
std::string load_error(const std::string& text) {
  try {
    load(text);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

const Service& service(const ComposeProject& p, const std::string& name) {
  for (const auto& s : p.services) {
    if (s.name == name) return s;
  }
  throw std::runtime_error("no service " + name);
}

// ---------------------------------------------------------------------------------------------
TEST(LaunchDuration, ReadsComposeSyntax) {
  EXPECT_EQ(parse_duration("1s"), Duration(1s));
  EXPECT_EQ(parse_duration("500ms"), Duration(500ms));
  EXPECT_EQ(parse_duration("1m30s"), Duration(90s));
  EXPECT_EQ(parse_duration("1.5s"), Duration(1500ms));
  EXPECT_EQ(parse_duration(".5s"), Duration(500ms));
  EXPECT_EQ(parse_duration("2h"), Duration(2h));
  EXPECT_EQ(parse_duration("10us"), Duration(10us));
  EXPECT_EQ(parse_duration("10\xC2\xB5s"), Duration(10us));
  EXPECT_EQ(parse_duration("7ns"), Duration(7ns));
  EXPECT_EQ(parse_duration("1h2m3s4ms"), Duration(1h + 2min + 3s + 4ms));
  EXPECT_EQ(parse_duration("0"), Duration(0));
  EXPECT_EQ(parse_duration("0s"), Duration(0));
}

TEST(LaunchDuration, RefusesWhatComposeRefuses) {
  for (const char* bad :
       {"", "5", "1x", "s", "1m30", "-1s", "+1s", "1 s", ".s", "1s ", "1.2.3s", "99999999999h"}) {
    EXPECT_FALSE(parse_duration(bad).has_value()) << bad;
  }
}

TEST(LaunchDuration, FormatsRoundTrip) {
  EXPECT_EQ(format_duration(90s), "1m30s");
  EXPECT_EQ(format_duration(500ms), "500ms");
  EXPECT_EQ(format_duration(1500ms), "1s500ms");
  EXPECT_EQ(format_duration(Duration(0)), "0s");
  for (Duration d : {Duration(1h + 1ms), Duration(3us), Duration(10s)}) {
    EXPECT_EQ(parse_duration(format_duration(d)), d);
  }
}

// ---------------------------------------------------------------------------------------------
TEST(LaunchInterpolation, SubstitutesLikeCompose) {
  const auto env = lookup_of({{"A", "x"}, {"EMPTY", ""}, {"B", "y"}});
  const auto run = [&](const std::string& s) { return interpolate(s, env).text; };
  EXPECT_EQ(run("plain"), "plain");
  EXPECT_EQ(run("$A/${A}"), "x/x");
  EXPECT_EQ(run("$$A $$(ls) $${A}"), "$A $(ls) ${A}");
  EXPECT_EQ(run("${NONE:-d}|${EMPTY:-d}|${A:-d}"), "d|d|x");
  EXPECT_EQ(run("${NONE-d}|${EMPTY-d}"), "d|");
  EXPECT_EQ(run("${A:+r}|${EMPTY:+r}|${EMPTY+r}|${NONE+r}"), "r||r|");
  EXPECT_EQ(run("${NONE:-${B}}"), "y");
  EXPECT_EQ(run("${NONE:-${ALSO:-deep}}/x"), "deep/x");
  EXPECT_EQ(run("${A:?needed}"), "x");
  EXPECT_EQ(run("$A_B"), "");  // the name is A_B, as in the shell
}

TEST(LaunchInterpolation, ReportsUnsetVariables) {
  const auto r = interpolate("$X ${Y} ${Z:-ok}", lookup_of({}));
  EXPECT_EQ(r.text, "  ok");
  EXPECT_EQ(r.unset, (std::vector<std::string>{"X", "Y"}));
}

TEST(LaunchInterpolation, RefusesBadSyntax) {
  const auto env = lookup_of({});
  for (const char* bad : {"$(ls)", "end$", "${", "${A", "${}", "${1A}", "${A!x}", "$ x"}) {
    EXPECT_THROW(interpolate(bad, env), InterpolationError) << bad;
  }
  try {
    interpolate("${NEED:?set NEED first}", env);
    FAIL();
  } catch (const InterpolationError& e) {
    EXPECT_NE(std::string(e.what()).find("NEED is not set: set NEED first"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
constexpr const char* kGood = R"(name: demo
x-native:
  project_dir: ..
  path: ["${BUILD:-build/release}/services/*"]
  environment: {PROFILE: native.xml}
  dirs: [out/run]
x-defaults: &defaults
  image: eco:latest
  network_mode: host
  restart: unless-stopped
x-health: &health
  interval: 500ms
  timeout: 2s
  retries: 4
  start_period: 1m30s
services:
  db:
    <<: *defaults
    command: [db-server, --port, "5432"]
    environment:
      - MODE=fast
      - KEEP
    healthcheck:
      <<: *health
      test: ["CMD", "db-ping", "-q"]
  api:
    <<: *defaults
    command: api --verbose
    environment: {PROFILE: container.xml, LEVEL: 3, ON: true}
    working_dir: srv
    stop_grace_period: 3s
    depends_on:
      db: {condition: service_healthy}
      init: {condition: service_completed_successfully, required: false}
    healthcheck:
      test: curl -f localhost
      start_interval: 100ms
    restart: on-failure:4
    x-native:
      command: ["./api", "--port", "$${PORT}"]
      environment: {LEVEL: 9}
      healthcheck:
        test: ["CMD-SHELL", "test -f ok"]
        retries: 2
  init:
    command: ["true"]
    restart: "no"
  web:
    command: ["web"]
    depends_on: [api, db]
    healthcheck:
      test: ["NONE"]
volumes:
  data:
)";

TEST(LaunchComposeFile, ReadsServicesInFileOrder) {
  const auto p = load(kGood);
  EXPECT_EQ(p.name, "demo");
  EXPECT_EQ(p.project_dir, std::filesystem::path("/"));  // "/project/.."
  EXPECT_EQ(p.path, (std::vector<std::string>{"build/release/services/*"}));
  EXPECT_EQ(p.dirs, (std::vector<std::string>{"out/run"}));
  ASSERT_EQ(p.services.size(), 4u);
  EXPECT_EQ(p.services[0].name, "db");
  EXPECT_EQ(p.services[3].name, "web");
  EXPECT_EQ(p.services[0].line, 18);
}

TEST(LaunchComposeFile, ReadsCommandsAndMergeKeys) {
  const auto p = load(kGood);
  const auto& db = service(p, "db");
  EXPECT_FALSE(db.command.shell);
  EXPECT_EQ(db.command.argv, (std::vector<std::string>{"db-server", "--port", "5432"}));
  EXPECT_EQ(db.restart.mode, RestartMode::unless_stopped);  // from the anchor
  const auto& api = service(p, "api");
  // x-native.command replaces the container's; $$ is a literal $.
  EXPECT_EQ(api.command.argv, (std::vector<std::string>{"./api", "--port", "${PORT}"}));
  EXPECT_EQ(api.restart.mode, RestartMode::on_failure);  // its own wins over the anchor
  EXPECT_EQ(api.restart.max_retries, 4);
  EXPECT_EQ(api.working_dir, "srv");
  EXPECT_EQ(api.stop_grace_period, Duration(3s));
  // Unquoted, YAML 1.1 would read "no" as false; Compose files write it either way.
  EXPECT_EQ(load("services:\n  s:\n    command: [x]\n    restart: no\n").services[0].restart.mode,
            RestartMode::no);
  const auto shell = load("services:\n  s:\n    command: echo hi | cat\n");
  EXPECT_TRUE(shell.services[0].command.shell);
  EXPECT_EQ(shell.services[0].command.argv, (std::vector<std::string>{"echo hi | cat"}));
}

TEST(LaunchComposeFile, ReadsHealthChecks) {
  const auto p = load(kGood);
  const auto& db = service(p, "db").healthcheck;
  EXPECT_TRUE(db.enabled);
  EXPECT_FALSE(db.shell);
  EXPECT_EQ(db.test, (std::vector<std::string>{"db-ping", "-q"}));
  EXPECT_EQ(db.interval, Duration(500ms));
  EXPECT_EQ(db.timeout, Duration(2s));
  EXPECT_EQ(db.retries, 4);
  EXPECT_EQ(db.start_period, Duration(90s));
  EXPECT_EQ(db.start_interval, Duration(500ms));  // defaults to the interval
  const auto& api = service(p, "api").healthcheck;
  EXPECT_TRUE(api.shell);
  EXPECT_EQ(api.test, (std::vector<std::string>{"test -f ok"}));  // x-native's test
  EXPECT_EQ(api.retries, 2);                                      // x-native's retries
  EXPECT_EQ(api.interval, Duration(30s));                         // Docker's defaults
  EXPECT_EQ(api.timeout, Duration(30s));
  EXPECT_EQ(api.start_interval, Duration(100ms));
  EXPECT_FALSE(service(p, "web").healthcheck.enabled);  // NONE
  EXPECT_FALSE(service(p, "init").healthcheck.enabled);
  const auto string_test =
      load("services:\n  s:\n    command: [x]\n    healthcheck:\n      test: a && b\n");
  EXPECT_TRUE(string_test.services[0].healthcheck.shell);
  EXPECT_EQ(string_test.services[0].healthcheck.test, (std::vector<std::string>{"a && b"}));
  const auto disabled = load(
      "services:\n  s:\n    command: [x]\n    healthcheck:\n      test: [CMD, x]\n      disable: "
      "true\n");
  EXPECT_FALSE(disabled.services[0].healthcheck.enabled);
}

TEST(LaunchComposeFile, ReadsDependencies) {
  const auto p = load(kGood);
  const auto& api = service(p, "api").depends_on;
  ASSERT_EQ(api.size(), 2u);
  EXPECT_EQ(api[0].service, "db");
  EXPECT_EQ(api[0].condition, Condition::healthy);
  EXPECT_TRUE(api[0].required);
  EXPECT_EQ(api[1].condition, Condition::completed_successfully);
  EXPECT_FALSE(api[1].required);
  const auto& web = service(p, "web").depends_on;
  ASSERT_EQ(web.size(), 2u);
  EXPECT_EQ(web[0].condition, Condition::started);  // the list form
}

TEST(LaunchComposeFile, ReadsEnvironmentInBothForms) {
  const auto p = load(kGood);
  const auto& db = service(p, "db").environment;
  ASSERT_EQ(db.size(), 2u);
  EXPECT_EQ(db[0].name, "MODE");
  EXPECT_EQ(db[0].value, "fast");
  EXPECT_EQ(db[1].name, "KEEP");
  EXPECT_FALSE(db[1].value.has_value());
  // Host values win: service < x-native (top) < service x-native.
  const auto declared = declared_environment(p, service(p, "api"));
  std::map<std::string, std::string> values;
  for (const auto& e : declared) values[e.name] = e.value.value_or("");
  EXPECT_EQ(values["PROFILE"], "native.xml");
  EXPECT_EQ(values["LEVEL"], "9");
  EXPECT_EQ(values["ON"], "true");
  const auto env = service_environment(p, service(p, "api"), {"PATH=/bin", "HOME=/h", "LEVEL=0"});
  EXPECT_NE(std::find(env.begin(), env.end(), "HOME=/h"), env.end());  // inherited
  EXPECT_NE(std::find(env.begin(), env.end(), "LEVEL=9"), env.end());  // replaced
  EXPECT_EQ(std::find(env.begin(), env.end(), "LEVEL=0"), env.end());
}

TEST(LaunchComposeFile, InterpolatesFromTheEnvironment) {
  const auto p = load("services:\n  s:\n    command: [\"${BIN:-/bin/x}\", \"$ARG\", \"$UNSET\"]\n",
                      {{"ARG", "a1"}});
  EXPECT_EQ(p.services[0].command.argv, (std::vector<std::string>{"/bin/x", "a1", ""}));
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_NE(p.notes[0].find("variable UNSET is not set"), std::string::npos);
}

TEST(LaunchComposeFile, NotesIgnoredKeysOnce) {
  const auto p = load(kGood);
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_NE(p.notes[0].find("services.*.image, services.*.network_mode"), std::string::npos)
      << p.notes[0];
  EXPECT_NE(p.notes[0].find("top level: volumes"), std::string::npos) << p.notes[0];
}

TEST(LaunchComposeFile, ReadsTheRepositoryDeployment) {
  const auto p = load_compose_file(std::filesystem::path(ECO_SOURCE_DIR) / "deploy/compose.yaml");
  EXPECT_EQ(p.project_dir, std::filesystem::weakly_canonical(ECO_SOURCE_DIR));
  const auto plan = make_plan(p, {});
  std::vector<std::string> order;
  for (const auto& s : plan.project.services) order.push_back(s.name);
  EXPECT_EQ(order, (std::vector<std::string>{"emission-monitor", "spat", "policy", "simulator"}));
  for (const auto& s : p.services) {
    SCOPED_TRACE(s.name);
    EXPECT_TRUE(s.healthcheck.enabled);
    EXPECT_TRUE(s.healthcheck.shell);
    EXPECT_EQ(s.healthcheck.interval, Duration(1s));
    EXPECT_EQ(s.healthcheck.timeout, Duration(1s));
    EXPECT_EQ(s.healthcheck.retries, 5);
    EXPECT_EQ(s.healthcheck.start_period, Duration(5s));
    EXPECT_EQ(s.healthcheck.test.front(), "test -n \"$(find out/run/" + s.name +
                                              ".health -newermt '-3 seconds' 2>/dev/null)\"");
    EXPECT_EQ(s.command.argv.front(), "eco-" + s.name);
    EXPECT_EQ(s.restart.mode,
              s.name == "simulator" ? RestartMode::on_failure : RestartMode::unless_stopped);
  }
  const auto& sim = service(p, "simulator");
  ASSERT_EQ(sim.depends_on.size(), 3u);
  for (const auto& d : sim.depends_on) EXPECT_EQ(d.condition, Condition::healthy);
}

// Every kind of error names the file, the line and column, the key (with its service) and what
// is allowed.
struct BadFile {
  const char* what;
  const char* text;
  const char* expected;  // part of the message
};

void PrintTo(const BadFile& b, std::ostream* os) { *os << b.what; }

class LaunchComposeErrors : public ::testing::TestWithParam<BadFile> {};

TEST_P(LaunchComposeErrors, NamesFileLineKeyAndWhatIsAllowed) {
  const std::string message = load_error(GetParam().text);
  EXPECT_NE(message.find(GetParam().expected), std::string::npos)
      << "message: " << message << "\nexpected: " << GetParam().expected;
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, LaunchComposeErrors,
    ::testing::Values(
        BadFile{"malformed", "services: [a\n", "compose.yaml:2:1: malformed YAML"},
        BadFile{"not a map", "- a\n", "compose.yaml: the top level must be a mapping"},
        BadFile{"no services", "name: x\n", "missing key 'services'"},
        BadFile{"empty services", "services: {}\n", "key 'services': no services defined"},
        BadFile{"top-level key", "services:\n  a: {command: [x]}\nservice: {}\n",
                "compose.yaml:3:10: key 'service': unknown top-level key; allowed: services, name"},
        BadFile{"service name", "services:\n  'a b': {command: [x]}\n",
                "key 'services.a b': 'a b' is not a valid service name"},
        BadFile{"service not a map", "services:\n  a: [x]\n",
                "compose.yaml:2:6: key 'services.a': a service must be a mapping"},
        BadFile{"unknown service key", "services:\n  a:\n    command: [x]\n    helthcheck: {}\n",
                "compose.yaml:4:17: key 'services.a.helthcheck': unknown service key"},
        BadFile{"duplicate key", "services:\n  a:\n    command: [x]\n    command: [y]\n",
                "compose.yaml:4:5: key 'services.a.command': defined twice (first on line 3)"},
        BadFile{"no command", "services:\n  a:\n    restart: always\n",
                "compose.yaml:3:5: key 'services.a': no command to run"},
        BadFile{"empty command", "services:\n  a:\n    command: []\n",
                "key 'services.a.command': the command list is empty"},
        BadFile{"command type", "services:\n  a:\n    command: {x: 1}\n",
                "key 'services.a.command': expected a command: a list"},
        BadFile{"command item", "services:\n  a:\n    command: [x, [y]]\n",
                "compose.yaml:3:18: key 'services.a.command[1]': every item must be a string"},
        BadFile{"unknown dependency", "services:\n  a:\n    command: [x]\n    depends_on: [b]\n",
                "compose.yaml:4:18: key 'services.a.depends_on[0]': 'b' is not a service of this "
                "file; services: a"},
        BadFile{"self dependency", "services:\n  a:\n    command: [x]\n    depends_on: [a]\n",
                "a service cannot depend on itself"},
        BadFile{"twice listed",
                "services:\n  a: {command: [x], depends_on: [b, b]}\n  b: {command: [x]}\n",
                "'b' is listed twice"},
        BadFile{
            "bad condition",
            "services:\n  a:\n    command: [x]\n    depends_on:\n      b: {condition: healthy}\n"
            "  b: {command: [x]}\n",
            "compose.yaml:5:22: key 'services.a.depends_on.b.condition': 'healthy' is not "
            "allowed; expected one of service_started|service_healthy|"
            "service_completed_successfully"},
        BadFile{"missing condition",
                "services:\n  a:\n    command: [x]\n    depends_on:\n      b: {required: true}\n"
                "  b: {command: [x]}\n",
                "key 'services.a.depends_on.b': missing condition"},
        BadFile{"dependency key",
                "services:\n  a:\n    command: [x]\n    depends_on:\n      b: {condition: "
                "service_started, when: now}\n  b: {command: [x]}\n",
                "key 'services.a.depends_on.b.when': unknown key; allowed: condition"},
        BadFile{"healthy without check",
                "services:\n  a:\n    command: [x]\n    depends_on:\n      b: {condition: "
                "service_healthy}\n  b: {command: [x]}\n",
                "condition service_healthy, but service 'b' has no healthcheck"},
        BadFile{"test kind",
                "services:\n  a:\n    command: [x]\n    healthcheck:\n      test: [RUN, x]\n",
                "key 'services.a.healthcheck.test': the first item 'RUN' is not allowed; expected "
                "CMD, CMD-SHELL or NONE"},
        BadFile{
            "CMD-SHELL args",
            "services:\n  a:\n    command: [x]\n    healthcheck:\n      test: [CMD-SHELL, a, b]\n",
            "CMD-SHELL takes exactly one shell command line"},
        BadFile{"CMD without program",
                "services:\n  a:\n    command: [x]\n    healthcheck:\n      test: [CMD]\n",
                "CMD needs a program"},
        BadFile{"no test",
                "services:\n  a:\n    command: [x]\n    healthcheck:\n      interval: 1s\n",
                "key 'services.a.healthcheck': a healthcheck needs a test"},
        BadFile{"bad duration",
                "services:\n  a:\n    command: [x]\n    healthcheck:\n      test: [CMD, x]\n"
                "      interval: 5\n",
                "compose.yaml:6:17: key 'services.a.healthcheck.interval': '5' is not a duration; "
                "expected a number with a unit (us, ms, s, m, h), e.g. 1s, 500ms, 1m30s"},
        BadFile{"zero timeout",
                "services:\n  a:\n    command: [x]\n    healthcheck:\n      test: [CMD, x]\n"
                "      timeout: 0s\n",
                "key 'services.a.healthcheck.timeout': must be at least 1ms"},
        BadFile{"bad retries",
                "services:\n  a:\n    command: [x]\n    healthcheck:\n      test: [CMD, x]\n"
                "      retries: 2.5\n",
                "key 'services.a.healthcheck.retries': expected a whole number in [0, 1000000]"},
        BadFile{"healthcheck key",
                "services:\n  a:\n    command: [x]\n    healthcheck:\n      test: [CMD, x]\n"
                "      every: 1s\n",
                "key 'services.a.healthcheck.every': unknown healthcheck key; allowed: test"},
        BadFile{"restart", "services:\n  a:\n    command: [x]\n    restart: sometimes\n",
                "compose.yaml:4:14: key 'services.a.restart': 'sometimes' is not allowed; expected "
                "one of no|on-failure[:N]|always|unless-stopped"},
        BadFile{"restart limit", "services:\n  a:\n    command: [x]\n    restart: on-failure:x\n",
                "the retry limit after on-failure: must be a whole number"},
        BadFile{"grace", "services:\n  a:\n    command: [x]\n    stop_grace_period: soon\n",
                "key 'services.a.stop_grace_period': 'soon' is not a duration"},
        BadFile{"environment item", "services:\n  a:\n    command: [x]\n    environment: [=v]\n",
                "key 'services.a.environment[0]': '' is not a variable name"},
        BadFile{"environment value",
                "services:\n  a:\n    command: [x]\n    environment: {A: [1]}\n",
                "key 'services.a.environment.A': expected a string, number or boolean value"},
        BadFile{"working_dir", "services:\n  a:\n    command: [x]\n    working_dir: [a]\n",
                "key 'services.a.working_dir': expected a string"},
        BadFile{"x-native key", "services:\n  a:\n    command: [x]\n    x-native: {cmd: [y]}\n",
                "key 'services.a.x-native.cmd': unknown x-native key; allowed: command"},
        BadFile{"top x-native key", "x-native: {root: ..}\nservices:\n  a:\n    command: [x]\n",
                "key 'x-native.root': unknown x-native key; allowed: project_dir, path"},
        BadFile{"interpolation", "services:\n  a:\n    command: [sh, -c, \"echo $(date)\"]\n",
                "compose.yaml:3:23: key 'services.a.command[2]': invalid interpolation: '$(' is "
                "not a variable; write $$ for a literal $"},
        BadFile{"interpolation in an ignored key",
                "services:\n  a:\n    command: [x]\n    image: \"${TAG\"\n",
                "key 'services.a.image': invalid interpolation: '${' without a closing '}'"},
        BadFile{"required variable", "services:\n  a:\n    command: [\"${BIN:?where is it}\"]\n",
                "key 'services.a.command[0]': invalid interpolation: required variable BIN is not "
                "set: where is it"},
        BadFile{"merge of a scalar", "services:\n  a:\n    <<: 3\n    command: [x]\n",
                "key 'services.a.<<': '<<' merges a mapping"}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.what;
      for (auto& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

// ---------------------------------------------------------------------------------------------
std::vector<std::string> order_of(const std::string& text) {
  const auto p = load(text);
  return start_order(p.services, p.file);
}

TEST(LaunchPlan, DependenciesFirstThenFileOrder) {
  EXPECT_EQ(order_of("services:\n  c: {command: [x]}\n  b: {command: [x]}\n  a: {command: [x]}\n"),
            (std::vector<std::string>{"c", "b", "a"}));
  EXPECT_EQ(order_of("services:\n  top: {command: [x], depends_on: [mid]}\n"
                     "  mid: {command: [x], depends_on: [low]}\n  low: {command: [x]}\n"),
            (std::vector<std::string>{"low", "mid", "top"}));
  // A diamond: d needs b and c, both need a; b before c as in the file.
  EXPECT_EQ(order_of("services:\n  d: {command: [x], depends_on: [c, b]}\n"
                     "  b: {command: [x], depends_on: [a]}\n  c: {command: [x], depends_on: [a]}\n"
                     "  a: {command: [x]}\n  e: {command: [x]}\n"),
            (std::vector<std::string>{"a", "b", "c", "d", "e"}));
}

TEST(LaunchPlan, CycleIsAnErrorNamingIt) {
  const std::string text =
      "services:\n  free: {command: [x]}\n  a: {command: [x], depends_on: [b]}\n"
      "  b: {command: [x], depends_on: [c]}\n  c: {command: [x], depends_on: [a]}\n"
      "  d: {command: [x], depends_on: [a]}\n";
  try {
    order_of(text);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "compose.yaml:3: services depend on each other in a cycle: a -> b -> c -> a");
  }
  try {
    order_of(
        "services:\n  a: {command: [x], depends_on: [b]}\n  b: {command: [x], depends_on: [a]}\n");
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "compose.yaml:2: services depend on each other in a cycle: a -> b -> a");
  }
}

TEST(LaunchPlan, OnlyTakesDependenciesAlong) {
  const auto p = load(kGood);
  PlanOptions o;
  o.only = {"api"};
  const auto plan = make_plan(p, o);
  std::vector<std::string> names;
  for (const auto& s : plan.project.services) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"db", "init", "api"}));
  o.only = {"nope"};
  EXPECT_THROW(make_plan(p, o), std::invalid_argument);
}

TEST(LaunchPlan, SetAppendsOptions) {
  auto p = load("services:\n  sim.v2: {command: [sim, -q]}\n  sim: {command: run it}\n");
  apply_set(p.services, "sim.v2.scenario=a 1");
  apply_set(p.services, "sim.v2.dry-run");
  apply_set(p.services, "sim.seed=7");
  EXPECT_EQ(p.services[0].command.argv,
            (std::vector<std::string>{"sim", "-q", "--scenario", "a 1", "--dry-run"}));
  EXPECT_EQ(p.services[1].command.argv.front(), "run it --seed 7");
  EXPECT_THROW(apply_set(p.services, "other.x=1"), std::invalid_argument);
  EXPECT_THROW(apply_set(p.services, "sim"), std::invalid_argument);
}

TEST(LaunchPlan, DescribesThePlan) {
  auto p = load(kGood);
  const auto text = describe_plan(make_plan(p, {}));
  EXPECT_NE(text.find("start order: db, init, api, web"), std::string::npos) << text;
  EXPECT_NE(text.find("  command:     ./api --port '${PORT}'"), std::string::npos) << text;
  EXPECT_NE(text.find("  depends on:  db (service_healthy), init (service_completed_successfully, "
                      "not required)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  healthcheck: CMD db-ping -q; every 500ms, timeout 2s, 4 retries, start "
                      "period 1m30s"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  restart:     on-failure:4"), std::string::npos) << text;
  EXPECT_NE(text.find("  stop grace:  3s"), std::string::npos) << text;
}

TEST(LaunchPlan, QuotesForTheShell) {
  EXPECT_EQ(shell_quote("plain/path-1.yaml"), "plain/path-1.yaml");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
}

// ---------------------------------------------------------------------------------------------
ExitStatus code(int c) { return ExitStatus{false, c, 0}; }
ExitStatus killed(int s) { return ExitStatus{true, 0, s}; }

TEST(LaunchRestart, PolicyDecisions) {
  const RestartPolicy no{RestartMode::no, 0};
  const RestartPolicy on_failure{RestartMode::on_failure, 0};
  const RestartPolicy on_failure_2{RestartMode::on_failure, 2};
  const RestartPolicy always{RestartMode::always, 0};
  const RestartPolicy unless_stopped{RestartMode::unless_stopped, 0};
  for (const auto& e : {code(0), code(1), killed(9)}) {
    EXPECT_FALSE(restart_after_exit(no, e, 0));
    EXPECT_TRUE(restart_after_exit(always, e, 100));
    EXPECT_TRUE(restart_after_exit(unless_stopped, e, 100));
  }
  EXPECT_FALSE(restart_after_exit(on_failure, code(0), 0));
  EXPECT_TRUE(restart_after_exit(on_failure, code(3), 1000));
  EXPECT_TRUE(restart_after_exit(on_failure, killed(11), 0));
  EXPECT_TRUE(restart_after_exit(on_failure_2, code(1), 0));
  EXPECT_TRUE(restart_after_exit(on_failure_2, code(1), 1));
  EXPECT_FALSE(restart_after_exit(on_failure_2, code(1), 2));
  EXPECT_FALSE(restart_after_exit(on_failure_2, code(0), 0));

  EXPECT_FALSE(restart_when_unhealthy(no, 0));
  EXPECT_TRUE(restart_when_unhealthy(on_failure, 50));
  EXPECT_TRUE(restart_when_unhealthy(on_failure_2, 1));
  EXPECT_FALSE(restart_when_unhealthy(on_failure_2, 2));
  EXPECT_TRUE(restart_when_unhealthy(unless_stopped, 50));
}

TEST(LaunchRestart, BackoffDoublesToACap) {
  EXPECT_EQ(restart_backoff(0), Duration(250ms));
  EXPECT_EQ(restart_backoff(1), Duration(500ms));
  EXPECT_EQ(restart_backoff(2), Duration(1s));
  EXPECT_EQ(restart_backoff(5), Duration(8s));
  EXPECT_EQ(restart_backoff(50), Duration(8s));
}

TEST(LaunchRestart, ExitStatusText) {
  EXPECT_EQ(code(3).describe(), "exited with code 3");
  EXPECT_EQ(killed(15).describe(), "killed by SIGTERM");
  EXPECT_EQ(killed(9).shell_code(), 137);
  EXPECT_EQ(code(4).shell_code(), 4);
  EXPECT_EQ(restart_policy_name({RestartMode::on_failure, 3}), "on-failure:3");
}

// ---------------------------------------------------------------------------------------------
HealthCheck check(int retries, Duration interval, Duration start_period, Duration start_interval) {
  HealthCheck h;
  h.enabled = true;
  h.test = {"true"};
  h.retries = retries;
  h.interval = interval;
  h.start_period = start_period;
  h.start_interval = start_interval;
  return h;
}

TEST(LaunchHealth, RetriesConsecutiveFailuresMakeUnhealthy) {
  const TimePoint t0{};
  HealthTracker h(check(3, 1s, 0s, 1s), t0);
  EXPECT_EQ(h.status(), Health::starting);
  EXPECT_EQ(h.next_check(), t0 + 1s);
  EXPECT_FALSE(h.record(false, t0 + 1s));
  EXPECT_FALSE(h.record(false, t0 + 2s));
  EXPECT_EQ(h.failing_streak(), 2);
  EXPECT_TRUE(h.record(false, t0 + 3s));
  EXPECT_EQ(h.status(), Health::unhealthy);
  EXPECT_TRUE(h.record(true, t0 + 4s));  // one success heals
  EXPECT_EQ(h.status(), Health::healthy);
  EXPECT_EQ(h.failing_streak(), 0);
  EXPECT_FALSE(h.record(false, t0 + 5s));  // a streak starts over
  EXPECT_FALSE(h.record(false, t0 + 6s));
  EXPECT_TRUE(h.record(false, t0 + 7s));
}

TEST(LaunchHealth, StartPeriodFailuresDoNotCount) {
  const TimePoint t0{};
  HealthTracker h(check(2, 1s, 10s, 200ms), t0);
  EXPECT_EQ(h.next_check(), t0 + 200ms);  // start_interval during the start period
  for (int i = 1; i <= 20; ++i) EXPECT_FALSE(h.record(false, t0 + i * 200ms));
  EXPECT_EQ(h.status(), Health::starting);
  EXPECT_EQ(h.failing_streak(), 0);
  EXPECT_TRUE(h.record(false, t0 + 10s) || h.record(false, t0 + 11s));
  EXPECT_EQ(h.status(), Health::unhealthy);
  EXPECT_EQ(h.next_check(), t0 + 12s);  // the interval after the start period
}

TEST(LaunchHealth, FirstSuccessEndsTheStartPeriod) {
  const TimePoint t0{};
  HealthTracker h(check(1, 1s, 60s, 100ms), t0);
  EXPECT_TRUE(h.record(true, t0 + 100ms));
  EXPECT_EQ(h.status(), Health::healthy);
  EXPECT_EQ(h.next_check(), t0 + 1100ms);
  EXPECT_TRUE(h.record(false, t0 + 1100ms));  // counts now, though still in the 60 s
  EXPECT_EQ(h.status(), Health::unhealthy);
}

// ---------------------------------------------------------------------------------------------
TEST(LaunchLogs, SplitsLines) {
  LineSplitter s;
  std::vector<std::string> lines;
  const auto add = [&](std::string_view l) { lines.emplace_back(l); };
  s.feed("one\ntw", add);
  s.feed("o\r\n\nthr", add);
  EXPECT_EQ(lines, (std::vector<std::string>{"one", "two", ""}));
  s.finish(add);
  EXPECT_EQ(lines.back(), "thr");
  s.finish(add);
  EXPECT_EQ(lines.size(), 4u);
  s.feed(std::string(LineSplitter::kMaxLine + 10, 'x'), add);  // too long: cut
  EXPECT_EQ(lines.back().size(), LineSplitter::kMaxLine + 10);
}

TEST(LaunchLogs, PadsPrefixes) {
  EXPECT_EQ(LogMux::prefix("spat", 16), "spat             | ");
  EXPECT_EQ(LogMux::prefix("emission-monitor", 16), "emission-monitor | ");
}

}  // namespace
}  // namespace eco::launch
