#include "launch/plan.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "config/yaml_section.hpp"
#include "launch/environment.hpp"
#include "launch/restart_policy.hpp"

namespace eco::launch {
namespace {

const Service* find(const std::vector<Service>& services, const std::string& name) {
  for (const auto& s : services) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string names_of(const std::vector<Service>& services) {
  std::string out;
  for (const auto& s : services) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

// A path through the unplaced services that comes back to where it started.
std::vector<std::string> find_cycle(const std::vector<Service>& services,
                                    const std::set<std::string>& unplaced) {
  for (const auto& start : services) {
    if (!unplaced.contains(start.name)) continue;
    std::vector<std::string> path{start.name};
    std::set<std::string> on_path{start.name};
    // Every unplaced service has an unplaced dependency, so this walk must revisit a service.
    for (;;) {
      const Service* current = find(services, path.back());
      const Dependency* next = nullptr;
      for (const auto& d : current->depends_on) {
        if (unplaced.contains(d.service)) {
          next = &d;
          break;
        }
      }
      if (next == nullptr) break;
      if (on_path.contains(next->service)) {
        const auto from = std::find(path.begin(), path.end(), next->service);
        std::vector<std::string> cycle(from, path.end());
        cycle.push_back(next->service);
        return cycle;
      }
      path.push_back(next->service);
      on_path.insert(next->service);
    }
  }
  return {};
}

std::string health_text(const HealthCheck& h) {
  if (!h.enabled) return "none";
  std::string test = h.shell ? "CMD-SHELL " + shell_quote(h.test.front())
                             : "CMD " + command_line(Command{h.test, false});
  std::string out = test + "; every " + format_duration(h.interval) + ", timeout " +
                    format_duration(h.timeout) + ", " + std::to_string(h.retries) + " retries";
  if (h.start_period > Duration::zero()) {
    out += ", start period " + format_duration(h.start_period);
    if (h.start_interval != h.interval)
      out += " (checks every " + format_duration(h.start_interval) + ")";
  }
  return out;
}

}  // namespace

std::string shell_quote(const std::string& word) {
  const bool safe = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
           std::string("-_./=:,+@%").find(c) != std::string::npos;
  });
  if (safe) return word;
  std::string out = "'";
  for (char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string command_line(const Command& command) {
  if (command.shell) return "/bin/sh -c " + shell_quote(command.argv.front());
  std::string out;
  for (const auto& a : command.argv) out += (out.empty() ? "" : " ") + shell_quote(a);
  return out;
}

std::vector<std::string> start_order(const std::vector<Service>& services,
                                     const std::string& file) {
  std::vector<std::string> order;
  std::set<std::string> placed;
  std::set<std::string> unplaced;
  for (const auto& s : services) unplaced.insert(s.name);
  while (order.size() < services.size()) {
    const Service* next = nullptr;
    for (const auto& s : services) {
      if (placed.contains(s.name)) continue;
      const bool ready =
          std::all_of(s.depends_on.begin(), s.depends_on.end(), [&](const Dependency& d) {
            return placed.contains(d.service) || !unplaced.contains(d.service);  // outside the set
          });
      if (ready) {
        next = &s;
        break;
      }
    }
    if (next == nullptr) {
      const auto cycle = find_cycle(services, unplaced);
      std::string text;
      for (const auto& n : cycle) text += (text.empty() ? "" : " -> ") + n;
      const Service* first = cycle.empty() ? nullptr : find(services, cycle.front());
      throw config::ConfigError(file + (first ? ":" + std::to_string(first->line) : "") +
                                ": services depend on each other in a cycle: " + text);
    }
    order.push_back(next->name);
    placed.insert(next->name);
    unplaced.erase(next->name);
  }
  return order;
}

std::vector<Service> select_services(const std::vector<Service>& services,
                                     const std::vector<std::string>& names) {
  std::set<std::string> wanted;
  std::vector<std::string> todo = names;
  while (!todo.empty()) {
    const std::string name = todo.back();
    todo.pop_back();
    if (wanted.contains(name)) continue;
    const Service* s = find(services, name);
    if (s == nullptr) {
      throw std::invalid_argument("--only " + name +
                                  ": no such service; services: " + names_of(services));
    }
    wanted.insert(name);
    for (const auto& d : s->depends_on) todo.push_back(d.service);
  }
  std::vector<Service> out;
  for (const auto& s : services) {
    if (wanted.contains(s.name)) out.push_back(s);
  }
  return out;
}

void apply_set(std::vector<Service>& services, const std::string& spec) {
  const auto eq = spec.find('=');
  const std::string target = spec.substr(0, eq);
  // Service names may contain dots: the longest name that prefixes the target wins.
  Service* service = nullptr;
  for (auto& s : services) {
    if (target.size() > s.name.size() + 1 && target.compare(0, s.name.size(), s.name) == 0 &&
        target[s.name.size()] == '.' &&
        (service == nullptr || s.name.size() > service->name.size())) {
      service = &s;
    }
  }
  if (service == nullptr) {
    throw std::invalid_argument("--set " + spec +
                                ": expected SERVICE.OPTION[=VALUE] with SERVICE one of " +
                                names_of(services));
  }
  std::string option = target.substr(service->name.size() + 1);
  if (option.find_first_of(" \t") != std::string::npos) {
    throw std::invalid_argument("--set " + spec + ": the option name has a space");
  }
  if (option.front() != '-') option = "--" + option;
  std::vector<std::string> words{option};
  if (eq != std::string::npos) words.push_back(spec.substr(eq + 1));
  if (service->command.shell) {
    for (const auto& w : words) service->command.argv.front() += " " + shell_quote(w);
  } else {
    service->command.argv.insert(service->command.argv.end(), words.begin(), words.end());
  }
}

Plan make_plan(ComposeProject project, const PlanOptions& options) {
  if (options.project_dir) {
    project.project_dir =
        std::filesystem::weakly_canonical(std::filesystem::absolute(*options.project_dir));
  }
  std::vector<Service> services =
      options.only.empty() ? project.services : select_services(project.services, options.only);
  for (const auto& spec : options.sets) apply_set(services, spec);
  const auto order = start_order(services, project.file);
  std::vector<Service> ordered;
  for (const auto& name : order) ordered.push_back(*find(services, name));
  project.services = std::move(ordered);
  return Plan{std::move(project)};
}

std::string describe_plan(const Plan& plan) {
  const auto& p = plan.project;
  std::ostringstream out;
  out << "file:        " << p.file << "\n";
  if (!p.name.empty()) out << "project:     " << p.name << "\n";
  out << "project dir: " << p.project_dir.string() << "\n";
  if (!p.path.empty()) {
    std::string path;
    for (const auto& d : p.path) path += (path.empty() ? "" : ":") + d;
    out << "PATH before: " << path << "\n";
  }
  if (!p.dirs.empty()) {
    std::string dirs;
    for (const auto& d : p.dirs) dirs += (dirs.empty() ? "" : ", ") + d;
    out << "creates:     " << dirs << "\n";
  }
  std::string order;
  for (const auto& s : p.services) order += (order.empty() ? "" : ", ") + s.name;
  out << "start order: " << order << "\n";
  for (const auto& s : p.services) {
    out << "\n" << s.name << "\n";
    out << "  command:     " << command_line(s.command) << "\n";
    out << "  working dir: " << (s.working_dir.empty() ? "." : s.working_dir) << "\n";
    for (const auto& e : declared_environment(p, s)) {
      out << "  environment: " << e.name << (e.value ? "=" + *e.value : " (passed through)")
          << "\n";
    }
    std::string deps;
    for (const auto& d : s.depends_on) {
      deps += (deps.empty() ? "" : ", ") + d.service + " (" + condition_name(d.condition) +
              (d.required ? "" : ", not required") + ")";
    }
    out << "  depends on:  " << (deps.empty() ? "-" : deps) << "\n";
    out << "  healthcheck: " << health_text(s.healthcheck) << "\n";
    out << "  restart:     " << restart_policy_name(s.restart) << "\n";
    out << "  stop grace:  "
        << (s.stop_grace_period ? format_duration(*s.stop_grace_period) : "10s (default)") << "\n";
  }
  return out.str();
}

}  // namespace eco::launch
