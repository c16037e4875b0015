#include "launch/environment.hpp"

#include <glob.h>

#include <algorithm>

extern char** environ;

namespace eco::launch {
namespace {

void set_variable(std::vector<std::string>& env, const std::string& name,
                  const std::string& value) {
  const std::string prefix = name + "=";
  const auto same = [&](const std::string& e) { return e.compare(0, prefix.size(), prefix) == 0; };
  env.erase(std::remove_if(env.begin(), env.end(), same), env.end());
  env.push_back(prefix + value);
}

void set_all(std::vector<std::string>& env, const std::vector<EnvVar>& vars) {
  // A name without value keeps the runner's own (there is nothing else to pass through).
  for (const auto& v : vars) {
    if (v.value) set_variable(env, v.name, *v.value);
  }
}

}  // namespace

std::vector<std::string> current_environment() {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) env.emplace_back(*e);
  return env;
}

std::string lookup_variable(const std::vector<std::string>& env, const std::string& name) {
  const std::string prefix = name + "=";
  for (const auto& e : env) {
    if (e.compare(0, prefix.size(), prefix) == 0) return e.substr(prefix.size());
  }
  return "";
}

std::vector<std::filesystem::path> search_path(const ComposeProject& project) {
  std::vector<std::filesystem::path> out;
  for (const auto& entry : project.path) {
    const std::filesystem::path pattern = project.project_dir / entry;
    glob_t matches{};
    if (::glob(pattern.c_str(), GLOB_ONLYDIR, nullptr, &matches) == 0) {
      for (std::size_t i = 0; i < matches.gl_pathc; ++i) {
        std::error_code ec;
        const std::filesystem::path p = matches.gl_pathv[i];
        if (std::filesystem::is_directory(p, ec)) out.push_back(p.lexically_normal());
      }
    }
    ::globfree(&matches);
  }
  return out;
}

std::vector<EnvVar> declared_environment(const ComposeProject& project, const Service& service) {
  std::vector<EnvVar> out;
  for (const auto* layer :
       {&service.environment, &project.environment, &service.native_environment}) {
    for (const auto& v : *layer) {
      std::erase_if(out, [&](const EnvVar& e) { return e.name == v.name; });
      out.push_back(v);
    }
  }
  return out;
}

std::vector<std::string> service_environment(const ComposeProject& project, const Service& service,
                                             const std::vector<std::string>& base) {
  std::vector<std::string> env = base;
  set_all(env, declared_environment(project, service));
  const auto dirs = search_path(project);
  if (!dirs.empty()) {
    std::string path;
    for (const auto& d : dirs) path += d.string() + ":";
    const std::string old = lookup_variable(env, "PATH");
    set_variable(env, "PATH", path + (old.empty() ? "/usr/local/bin:/usr/bin:/bin" : old));
  }
  return env;
}

std::filesystem::path working_dir(const ComposeProject& project, const Service& service) {
  if (service.working_dir.empty()) return project.project_dir;
  return (project.project_dir / service.working_dir).lexically_normal();
}

}  // namespace eco::launch
