#pragma once
// A compose file (the compose specification's subset that a native runner can honour) read and
// validated into plain structs. Both Docker Compose and eco-launch read deploy/compose.yaml;
// what only the native runner needs sits in compose extension keys, which Docker ignores:
//   x-native (top level): project_dir (relative to the file), path (folders, globs allowed,
//     put in front of PATH), environment (for every service), dirs (created before starting)
//   services.NAME.x-native: command, environment, healthcheck (keys merged over the service's),
//     working_dir - replacing the container values that make no sense on the host
// Container-only keys (image, build, volumes, network_mode, ...) are ignored with one note; keys
// the compose specification does not know are errors, as they are for Docker Compose.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "launch/duration.hpp"
#include "launch/interpolation.hpp"

namespace eco::launch {

enum class Condition { started, healthy, completed_successfully };

struct Dependency {
  std::string service;
  Condition condition = Condition::started;
  bool required = true;  // false: start anyway when the dependency cannot be satisfied
};

struct HealthCheck {
  bool enabled = false;
  bool shell = false;             // CMD-SHELL: test holds one shell command line
  std::vector<std::string> test;  // CMD: the argv
  Duration interval = std::chrono::seconds(30);
  Duration timeout = std::chrono::seconds(30);
  Duration start_period = Duration::zero();
  Duration start_interval = std::chrono::seconds(30);  // defaults to interval
  int retries = 3;
};

enum class RestartMode { no, on_failure, always, unless_stopped };

struct RestartPolicy {
  RestartMode mode = RestartMode::no;
  int max_retries = 0;  // on-failure:N; 0 is no limit
};

struct Command {
  std::vector<std::string> argv;  // with shell: one element, the command line for /bin/sh -c
  bool shell = false;
};

struct EnvVar {
  std::string name;
  std::optional<std::string> value;  // none: "NAME" alone, the runner's own value passes through
};

struct Service {
  std::string name;
  int line = 0;  // where the service is defined
  Command command;
  std::vector<EnvVar> environment;         // the container's
  std::vector<EnvVar> native_environment;  // x-native.environment: wins on the host
  std::string working_dir;                 // empty: the project folder; relative: below it
  std::vector<Dependency> depends_on;
  HealthCheck healthcheck;
  RestartPolicy restart;
  std::optional<Duration> stop_grace_period;
};

struct ComposeProject {
  std::string file;  // as given, for messages
  std::string name;
  std::filesystem::path project_dir;  // absolute
  std::vector<EnvVar> environment;    // x-native.environment, over the services' own
  std::vector<std::string> path;      // x-native.path, relative to project_dir
  std::vector<std::string> dirs;      // x-native.dirs, relative to project_dir
  std::vector<Service> services;      // in file order
  // For the user, one line each: the ignored keys (one note), unset variables.
  std::vector<std::string> notes;
};

struct LoadOptions {
  VariableLookup lookup = environment_lookup();
};

// Throws config::ConfigError naming file:line:column, the key path (which names the service)
// and what is allowed.
ComposeProject load_compose_file(const std::filesystem::path& file,
                                 const LoadOptions& options = {});
// The same for text; `base_dir` stands for the folder of the file.
ComposeProject load_compose_text(const std::string& text, const std::string& name,
                                 const std::filesystem::path& base_dir,
                                 const LoadOptions& options = {});

const char* condition_name(Condition c);

}  // namespace eco::launch
