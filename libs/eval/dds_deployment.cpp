#include "eval/dds_deployment.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>

#include "common/csv.hpp"
#include "common/process.hpp"
#include "eval/result_row.hpp"

extern char** environ;

namespace eco::eval {
namespace {

// An evaluation waits as long as it takes for every command and SPaT: it measures the policy,
// not the machine's load. (A live deployment keeps its short deadlines and falls back instead.)
constexpr int kPatienceMs = 30000;

int spawn(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

DdsDeployment::DdsDeployment(DdsDeploymentOptions options) : options_(std::move(options)) {
  std::string pattern = (std::filesystem::temp_directory_path() / "eco-eval-dds-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error("cannot create a temporary folder");
  scratch_ = pattern;
  const std::string domain = std::to_string(options_.domain);
  const auto services = options_.configs_dir / "services";
  services_.push_back(spawn({executable("eco-spat").string(), "--config",
                             (services / "spat.yaml").string(), "--domain", domain},
                            scratch_ / "spat.log"));
  std::vector<std::string> policy = {executable("eco-policy").string(), "--config",
                                     (services / "policy.yaml").string(), "--evaluation",
                                     options_.eval_config.string(), "--method", options_.method,
                                     "--domain", domain,
                                     // An evaluation waits for every tick's SPaT however loaded
                                     // the host: a policy acting on the previous tick's SPaT
                                     // would not give the in-process result.
                                     "--spat-wait-ms", "600000"};
  if (!options_.policy_file.empty()) {
    policy.insert(policy.end(), {"--policy", std::filesystem::absolute(options_.policy_file)});
  }
  services_.push_back(spawn(policy, scratch_ / "policy.log"));
}

DdsDeployment::~DdsDeployment() {
  for (int pid : services_) ::kill(pid, SIGTERM);
  for (int pid : services_) ::waitpid(pid, nullptr, 0);
  std::error_code ignored;
  std::filesystem::remove_all(scratch_, ignored);
}

std::filesystem::path DdsDeployment::executable(const std::string& name) const {
  // An installation keeps the programs together; the build tree keeps services/<name without
  // eco->/<name>.
  const auto side_by_side = options_.services_dir / name;
  if (std::filesystem::exists(side_by_side)) return side_by_side;
  const auto in_build = options_.services_dir.parent_path() / name.substr(4) / name;
  if (std::filesystem::exists(in_build)) return in_build;
  throw std::runtime_error("cannot find " + name + " in " + options_.services_dir.string() +
                           " or " + in_build.parent_path().string());
}

std::string DdsDeployment::run(const scenario::ScenarioEntry& entry, int seed) {
  const auto out = scratch_ / "row.csv";
  std::filesystem::remove(out);
  const ProcessResult r =
      run_process({executable("eco-simulator").string(), "--config",
                   (options_.configs_dir / "services" / "simulator.yaml").string(), "--evaluation",
                   options_.eval_config.string(), "--catalog", options_.catalog.string(),
                   "--scenario", entry.scenario_id, "--seed", std::to_string(seed), "--domain",
                   std::to_string(options_.domain), "--method-label", options_.method,
                   "--deadline-ms", std::to_string(kPatienceMs), "--out", out.string()});
  if (r.exit_code != 0 || !std::filesystem::exists(out)) {
    throw std::runtime_error(entry.scenario_id + ": eco-simulator failed (exit " +
                             std::to_string(r.exit_code) + "): " + r.output);
  }
  const csv::Table t = csv::read_file(out);
  if (t.cell(0, "commands_missed") != "0" || t.cell(0, "commands_stale_spat") != "0") {
    throw std::runtime_error(entry.scenario_id + ": " + t.cell(0, "commands_missed") +
                             " commands missed their deadline and " +
                             t.cell(0, "commands_stale_spat") +
                             " were decided on stale SPaT: not the evaluated policy's run");
  }
  std::vector<std::string> fields;
  for (const auto& column : result_columns()) fields.push_back(t.cell(0, column));
  return csv::join_row(fields);
}

}  // namespace eco::eval
