#include "launch/compose_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "launch/yaml_view.hpp"

namespace eco::launch {
namespace {

using Entries = std::vector<YamlView::Entry>;

// Top-level keys of the compose specification other than services; eco-launch has no use for
// them (they configure containers) but they are valid.
const std::set<std::string> kTopLevelIgnored = {"include", "models",  "networks",
                                                "volumes", "secrets", "configs"};

// Every service key of the compose specification (schema/compose-spec.json). The few eco-launch
// reads are handled first; the rest configure containers and are ignored with one note.
const std::set<std::string>& compose_service_keys() {
  static const std::set<std::string> keys = [] {
    std::istringstream words(
        "develop deploy annotations attach build blkio_config cap_add cap_drop cgroup "
        "cgroup_parent command configs container_name cpu_count cpu_percent cpu_shares "
        "cpu_quota cpu_period cpu_rt_period cpu_rt_runtime cpus cpuset credential_spec "
        "depends_on device_cgroup_rules devices dns dns_opt dns_search domainname entrypoint "
        "env_file label_file environment expose extends provider external_links extra_hosts "
        "gpus group_add healthcheck hostname image init ipc isolation labels links logging "
        "mac_address mem_limit mem_reservation mem_swappiness memswap_limit network_mode "
        "models networks oom_kill_disable oom_score_adj pid pids_limit platform ports "
        "post_start pre_stop privileged profiles pull_policy pull_refresh_after read_only "
        "restart runtime scale security_opt shm_size secrets sysctls stdin_open "
        "stop_grace_period stop_signal storage_opt tmpfs tty ulimits use_api_socket user uts "
        "userns_mode volumes volumes_from working_dir");
    return std::set<std::string>(std::istream_iterator<std::string>(words), {});
  }();
  return keys;
}

bool is_extension(const std::string& key) { return key.rfind("x-", 0) == 0; }

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : sep) + i;
  return out;
}

Duration duration_value(const YamlView& v) {
  const std::string text = v.text();
  const auto d = parse_duration(text);
  if (!d) {
    throw v.error("'" + text +
                  "' is not a duration; expected a number with a unit (us, ms, s, m, h)" +
                  ", e.g. 1s, 500ms, 1m30s");
  }
  return *d;
}

bool bool_value(const YamlView& v) {
  const std::string text = v.text();
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  throw v.error("expected true or false, got '" + text + "'");
}

long integer_value(const YamlView& v, long min, long max) {
  const std::string text = v.text();
  std::size_t used = 0;
  long x = 0;
  try {
    x = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || x < min || x > max) {
    throw v.error("expected a whole number in [" + std::to_string(min) + ", " +
                  std::to_string(max) + "], got '" + text + "'");
  }
  return x;
}

std::vector<std::string> string_list(const YamlView& v) {
  std::vector<std::string> out;
  for (const auto& item : v.items()) {
    if (!item.is_scalar()) throw item.error("every item must be a string");
    out.push_back(item.text());
  }
  return out;
}

Command command_value(const YamlView& v) {
  Command c;
  if (v.is_scalar()) {
    c.shell = true;
    c.argv = {v.text()};
    if (c.argv.front().empty()) throw v.error("the command is empty");
  } else if (v.is_list()) {
    c.argv = string_list(v);
    if (c.argv.empty() || c.argv.front().empty()) {
      throw v.error("the command list is empty; expected [program, arg, ...]");
    }
  } else {
    throw v.error("expected a command: a list [program, arg, ...] or a string (run by /bin/sh -c)");
  }
  return c;
}

void check_variable_name(const YamlView& where, const std::string& name) {
  if (name.empty() || name.find('=') != std::string::npos) {
    throw where.error("'" + name + "' is not a variable name");
  }
}

// Appends `v` (a mapping NAME: value or a list of "NAME=value" / "NAME") to `out`, a later
// definition of the same name replacing the earlier one.
void environment_value(const YamlView& v, std::vector<EnvVar>& out) {
  auto put = [&](EnvVar var) {
    const auto same = [&](const EnvVar& e) { return e.name == var.name; };
    out.erase(std::remove_if(out.begin(), out.end(), same), out.end());
    out.push_back(std::move(var));
  };
  if (v.is_map()) {
    for (const auto& e : v.entries()) {
      check_variable_name(e.value, e.key);
      if (e.value.is_null()) {
        put({e.key, std::nullopt});
      } else if (e.value.is_scalar()) {
        put({e.key, e.value.text()});
      } else {
        throw e.value.error("expected a string, number or boolean value");
      }
    }
  } else if (v.is_list()) {
    for (const auto& item : v.items()) {
      if (!item.is_scalar()) throw item.error("expected \"NAME=value\" or \"NAME\"");
      const std::string text = item.text();
      const auto eq = text.find('=');
      const std::string name = text.substr(0, eq);
      check_variable_name(item, name);
      put({name, eq == std::string::npos ? std::nullopt
                                         : std::optional<std::string>(text.substr(eq + 1))});
    }
  } else {
    throw v.error("expected a mapping NAME: value or a list of \"NAME=value\"");
  }
}

RestartPolicy restart_value(const YamlView& v) {
  if (!v.is_scalar()) throw v.error("expected one of no|on-failure[:N]|always|unless-stopped");
  const std::string text = v.text();
  RestartPolicy p;
  if (text == "no") {
    p.mode = RestartMode::no;
  } else if (text == "always") {
    p.mode = RestartMode::always;
  } else if (text == "unless-stopped") {
    p.mode = RestartMode::unless_stopped;
  } else if (text == "on-failure") {
    p.mode = RestartMode::on_failure;
  } else if (text.rfind("on-failure:", 0) == 0) {
    p.mode = RestartMode::on_failure;
    const std::string n = text.substr(11);
    const bool digits = !n.empty() && n.size() <= 6 && std::all_of(n.begin(), n.end(), [](char c) {
      return c >= '0' && c <= '9';
    });
    if (!digits) {
      throw v.error("'" + text + "': the retry limit after on-failure: must be a whole number");
    }
    p.max_retries = std::stoi(n);
  } else {
    throw v.error("'" + text + "' is not allowed; expected one of no|on-failure[:N]|always|" +
                  "unless-stopped");
  }
  return p;
}

// The healthcheck from its keys; `entries` may combine the service's and x-native's.
HealthCheck healthcheck_value(const Entries& entries, const YamlView& where) {
  HealthCheck h;
  bool has_test = false;
  bool disabled = false;
  std::optional<Duration> start_interval;
  for (const auto& [key, v] : entries) {
    if (key == "test") {
      has_test = true;
      if (v.is_scalar()) {
        h.shell = true;
        h.test = {v.text()};
      } else if (v.is_list()) {
        auto items = string_list(v);
        if (items.empty()) throw v.error("expected [CMD, ...], [CMD-SHELL, command] or [NONE]");
        const std::string kind = items.front();
        items.erase(items.begin());
        if (kind == "NONE") {
          disabled = true;
        } else if (kind == "CMD") {
          if (items.empty()) throw v.error("CMD needs a program to run: [CMD, program, arg, ...]");
          h.test = items;
        } else if (kind == "CMD-SHELL") {
          if (items.size() != 1) {
            throw v.error("CMD-SHELL takes exactly one shell command line: [CMD-SHELL, \"...\"]");
          }
          h.shell = true;
          h.test = items;
        } else {
          throw v.error("the first item '" + kind +
                        "' is not allowed; expected CMD, CMD-SHELL or NONE");
        }
      } else {
        throw v.error("expected a list [CMD, ...], [CMD-SHELL, command], [NONE] or a string");
      }
    } else if (key == "disable") {
      disabled = bool_value(v);
    } else if (key == "interval" || key == "timeout") {
      const Duration d = duration_value(v);
      if (d < std::chrono::milliseconds(1)) throw v.error("must be at least 1ms");
      (key == "interval" ? h.interval : h.timeout) = d;
    } else if (key == "start_period") {
      h.start_period = duration_value(v);
    } else if (key == "start_interval") {
      start_interval = duration_value(v);
      if (*start_interval < std::chrono::milliseconds(1)) throw v.error("must be at least 1ms");
    } else if (key == "retries") {
      const long r = integer_value(v, 0, 1'000'000);
      h.retries = r == 0 ? 3 : static_cast<int>(r);  // 0 is Docker's "default"
    } else if (!is_extension(key)) {
      throw v.error(
          "unknown healthcheck key; allowed: test, interval, timeout, retries, "
          "start_period, start_interval, disable (or x-...)");
    }
  }
  h.start_interval = start_interval.value_or(h.interval);
  h.enabled = !disabled;
  if (h.enabled && !has_test) {
    throw where.error(
        "a healthcheck needs a test (eco-launch has no image to take it from); "
        "use [NONE] or disable: true to turn it off");
  }
  if (!h.enabled) h.test.clear();
  return h;
}

struct PendingDependency {
  std::size_t service;
  YamlView where;
};

std::vector<Dependency> depends_on_value(const YamlView& v, std::size_t service,
                                         std::vector<PendingDependency>& pending) {
  std::vector<Dependency> out;
  if (v.is_list()) {
    for (const auto& item : v.items()) {
      if (!item.is_scalar()) throw item.error("expected a service name");
      out.push_back({item.text(), Condition::started, true});
      pending.push_back({service, item});
    }
  } else if (v.is_map()) {
    for (const auto& [name, spec] : v.entries()) {
      if (!spec.is_map()) {
        throw spec.error(
            "expected a mapping with condition: service_started|service_healthy|"
            "service_completed_successfully");
      }
      Dependency d{name, Condition::started, true};
      bool has_condition = false;
      for (const auto& [key, value] : spec.entries()) {
        if (key == "condition") {
          has_condition = true;
          const std::string c = value.text();
          if (c == "service_started") {
            d.condition = Condition::started;
          } else if (c == "service_healthy") {
            d.condition = Condition::healthy;
          } else if (c == "service_completed_successfully") {
            d.condition = Condition::completed_successfully;
          } else {
            throw value.error("'" + c + "' is not allowed; expected one of service_started|" +
                              "service_healthy|service_completed_successfully");
          }
        } else if (key == "required") {
          d.required = bool_value(value);
        } else if (key == "restart") {
          bool_value(value);  // restarting dependents with their dependency: not done natively
        } else if (!is_extension(key)) {
          throw value.error("unknown key; allowed: condition, required, restart (or x-...)");
        }
      }
      if (!has_condition) {
        throw spec.error(
            "missing condition; expected service_started|service_healthy|"
            "service_completed_successfully");
      }
      out.push_back(d);
      pending.push_back({service, spec});
    }
  } else {
    throw v.error("expected a list of service names or a mapping NAME: {condition: ...}");
  }
  return out;
}

Service service_value(const std::string& name, const YamlView& node, std::size_t index,
                      std::set<std::string>& ignored, std::vector<PendingDependency>& pending) {
  const bool valid = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '_' || c == '-';
  });
  if (!valid) {
    throw node.error("'" + name + "' is not a valid service name (letters, digits, . _ -)");
  }
  if (!node.is_map()) throw node.error("a service must be a mapping of keys");
  Service s;
  s.name = name;
  s.line = node.line();
  std::optional<YamlView> command;
  Entries health;
  std::optional<YamlView> health_where;
  std::optional<YamlView> native;
  for (const auto& [key, v] : node.entries()) {
    if (key == "command") {
      command = v;
    } else if (key == "depends_on") {
      s.depends_on = depends_on_value(v, index, pending);
    } else if (key == "healthcheck") {
      health = v.entries();
      health_where = v;
    } else if (key == "restart") {
      s.restart = restart_value(v);
    } else if (key == "environment") {
      environment_value(v, s.environment);
    } else if (key == "working_dir") {
      s.working_dir = v.text();
    } else if (key == "stop_grace_period") {
      s.stop_grace_period = duration_value(v);
    } else if (key == "x-native") {
      native = v;
    } else if (is_extension(key)) {
      // Other extensions belong to other tools.
    } else if (compose_service_keys().contains(key)) {
      ignored.insert(key);
    } else {
      throw v.error(
          "unknown service key (not in the compose specification); eco-launch reads "
          "command, depends_on, healthcheck, restart, environment, working_dir, "
          "stop_grace_period and x-native");
    }
  }
  if (native) {
    if (!native->is_map()) throw native->error("expected a mapping of keys");
    for (const auto& [key, v] : native->entries()) {
      if (key == "command") {
        command = v;
      } else if (key == "environment") {
        environment_value(v, s.native_environment);
      } else if (key == "working_dir") {
        s.working_dir = v.text();
      } else if (key == "healthcheck") {
        // Key by key over the service's healthcheck: only what differs on the host is repeated.
        for (auto& e : v.entries()) {
          const auto same = [&](const YamlView::Entry& h) { return h.key == e.key; };
          health.erase(std::remove_if(health.begin(), health.end(), same), health.end());
          health.push_back(e);
        }
        if (!health_where) health_where = v;
      } else {
        throw v.error(
            "unknown x-native key; allowed: command, environment, healthcheck, "
            "working_dir");
      }
    }
  }
  if (!command || command->is_null()) {
    throw node.error(
        "no command to run: give command (a list, or a string for /bin/sh -c) or "
        "x-native.command");
  }
  s.command = command_value(*command);
  if (health_where) s.healthcheck = healthcheck_value(health, *health_where);
  return s;
}

void native_settings(const YamlView& v, const std::filesystem::path& base_dir,
                     ComposeProject& project) {
  for (const auto& [key, value] : v.entries()) {
    if (key == "project_dir") {
      project.project_dir = base_dir / value.text();
    } else if (key == "path") {
      project.path = string_list(value);
    } else if (key == "environment") {
      environment_value(value, project.environment);
    } else if (key == "dirs") {
      project.dirs = string_list(value);
    } else {
      throw value.error("unknown x-native key; allowed: project_dir, path, environment, dirs");
    }
  }
}

void check_dependencies(const ComposeProject& project,
                        const std::vector<PendingDependency>& pending) {
  std::map<std::string, const Service*> by_name;
  for (const auto& s : project.services) by_name[s.name] = &s;
  std::vector<std::size_t> seen(project.services.size(), 0);
  for (const auto& p : pending) {
    const Service& s = project.services[p.service];
    const Dependency& d = s.depends_on[seen[p.service]++];
    const auto it = by_name.find(d.service);
    if (it == by_name.end()) {
      std::vector<std::string> names;
      for (const auto& o : project.services) names.push_back(o.name);
      throw p.where.error("'" + d.service +
                          "' is not a service of this file; services: " + join(names, ", "));
    }
    if (d.service == s.name) throw p.where.error("a service cannot depend on itself");
    for (std::size_t i = 0; i + 1 < seen[p.service]; ++i) {
      if (s.depends_on[i].service == d.service) {
        throw p.where.error("'" + d.service + "' is listed twice");
      }
    }
    if (d.condition == Condition::healthy && !it->second->healthcheck.enabled) {
      throw p.where.error("condition service_healthy, but service '" + d.service +
                          "' has no healthcheck");
    }
  }
}

ComposeProject load(const std::string& text, const std::string& name,
                    const std::filesystem::path& base_dir, const LoadOptions& options) {
  auto context = std::make_shared<YamlContext>();
  context->file = name;
  context->lookup = options.lookup;
  const YamlView root = parse_yaml(text, context);
  if (!root.is_map()) throw ConfigError(name + ": the top level must be a mapping of keys");
  check_interpolation(root);

  ComposeProject project;
  project.file = name;
  project.project_dir = base_dir;
  std::set<std::string> ignored_service_keys;
  std::set<std::string> ignored_top_keys;
  std::vector<PendingDependency> pending;
  std::optional<YamlView> services;
  for (const auto& [key, v] : root.entries()) {
    if (key == "services") {
      services = v;
    } else if (key == "name") {
      project.name = v.text();
    } else if (key == "version") {
      // Obsolete in the compose specification; Docker Compose ignores it too.
    } else if (key == "x-native") {
      native_settings(v, base_dir, project);
    } else if (is_extension(key)) {
      // Anchors (x-service: &service) and other tools' settings.
    } else if (kTopLevelIgnored.contains(key)) {
      ignored_top_keys.insert(key);
    } else {
      throw v.error(
          "unknown top-level key; allowed: services, name, version, include, networks, "
          "volumes, secrets, configs, models, or an extension key x-...");
    }
  }
  if (!services) throw root.error("missing key 'services': nothing to run");
  const auto entries = services->entries();
  if (entries.empty()) throw services->error("no services defined");
  for (const auto& [service_name, v] : entries) {
    project.services.push_back(
        service_value(service_name, v, project.services.size(), ignored_service_keys, pending));
  }
  check_dependencies(project, pending);

  if (!ignored_service_keys.empty() || !ignored_top_keys.empty()) {
    std::string note = "note: " + name + ": container-only keys, ignored by eco-launch:";
    if (!ignored_service_keys.empty()) {
      note += " services.*." + join(std::vector<std::string>(ignored_service_keys.begin(),
                                                             ignored_service_keys.end()),
                                    ", services.*.");
    }
    if (!ignored_top_keys.empty()) {
      note +=
          (ignored_service_keys.empty() ? " " : "; top level: ") +
          join(std::vector<std::string>(ignored_top_keys.begin(), ignored_top_keys.end()), ", ");
    }
    project.notes.push_back(note);
  }
  for (const auto& variable : context->unset) {
    project.notes.push_back("note: " + name + ": variable " + variable +
                            " is not set; it reads as an empty string");
  }
  project.project_dir =
      std::filesystem::weakly_canonical(std::filesystem::absolute(project.project_dir));
  return project;
}

}  // namespace

ComposeProject load_compose_file(const std::filesystem::path& file, const LoadOptions& options) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return load(text.str(), file.string(), std::filesystem::absolute(file).parent_path(), options);
}

ComposeProject load_compose_text(const std::string& text, const std::string& name,
                                 const std::filesystem::path& base_dir,
                                 const LoadOptions& options) {
  return load(text, name, base_dir, options);
}

const char* condition_name(Condition c) {
  switch (c) {
    case Condition::started:
      return "service_started";
    case Condition::healthy:
      return "service_healthy";
    case Condition::completed_successfully:
      return "service_completed_successfully";
  }
  return "?";
}

}  // namespace eco::launch
