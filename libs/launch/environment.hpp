#pragma once
// The environment and working folder of a service's processes on the host. Unlike a container,
// a native child inherits the runner's environment (PATH, HOME, locale). On top come the
// service's environment, then the top-level x-native.environment, then the service's
// x-native.environment (what is written for the host wins over what is written for containers);
// x-native.path goes in front of PATH.
#include <filesystem>
#include <string>
#include <vector>

#include "launch/compose_file.hpp"

namespace eco::launch {

// The runner's own environment as NAME=value strings.
std::vector<std::string> current_environment();

// x-native.path expanded: relative entries below the project folder, globs matched, folders only,
// in the order given (matches of one glob sorted).
std::vector<std::filesystem::path> search_path(const ComposeProject& project);

// The variables the compose file sets for the service, in the order of precedence above, later
// names replacing earlier ones.
std::vector<EnvVar> declared_environment(const ComposeProject& project, const Service& service);

std::vector<std::string> service_environment(const ComposeProject& project, const Service& service,
                                             const std::vector<std::string>& base);

std::filesystem::path working_dir(const ComposeProject& project, const Service& service);

// The value of NAME in a NAME=value list, or empty.
std::string lookup_variable(const std::vector<std::string>& env, const std::string& name);

}  // namespace eco::launch
