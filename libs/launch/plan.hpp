#pragma once
// The start plan: which services run (--only, with what they depend on), in which order
// (dependencies first; a cycle is an error naming it), with extra options (--set) appended to
// their commands, and its description for `eco-launch config`.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "launch/compose_file.hpp"

namespace eco::launch {

struct PlanOptions {
  std::vector<std::string> only;  // empty: every service
  // "SERVICE.OPTION=VALUE" appends --OPTION VALUE, "SERVICE.OPTION" appends --OPTION.
  std::vector<std::string> sets;
  std::optional<std::filesystem::path> project_dir;  // overrides the file's
};

struct Plan {
  ComposeProject project;  // its services in start order
};

// Dependencies before dependents; among services free to go, the one first in the file first.
// Throws config::ConfigError naming the cycle ("a -> b -> a") with the file and line.
std::vector<std::string> start_order(const std::vector<Service>& services, const std::string& file);

// The services of `names` and, transitively, what they depend on. Throws std::invalid_argument
// for an unknown name.
std::vector<Service> select_services(const std::vector<Service>& services,
                                     const std::vector<std::string>& names);

// Appends the option of one --set to its service's command; throws std::invalid_argument.
void apply_set(std::vector<Service>& services, const std::string& spec);

Plan make_plan(ComposeProject project, const PlanOptions& options);

// What `eco-launch config` prints: order, commands, environment, health checks, restarts.
std::string describe_plan(const Plan& plan);

// A word for the shell: unchanged when safe, else in single quotes.
std::string shell_quote(const std::string& word);
std::string command_line(const Command& command);

}  // namespace eco::launch
