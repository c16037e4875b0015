// eco-launch: runs the services of a compose file (deploy/compose.yaml) as native processes, the
// way `docker compose up` runs them as containers. The work is in libs/launch.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "launch/compose_file.hpp"
#include "launch/plan.hpp"
#include "launch/restart_policy.hpp"
#include "launch/supervisor.hpp"

namespace {

struct Options {
  std::string file = "deploy/compose.yaml";
  std::string project_dir;
  std::vector<std::string> only;
  std::vector<std::string> sets;
  std::string log_dir;
  std::string grace;
  std::string exit_with;
  bool no_color = false;
};

// --grace takes a compose duration (10s, 1m30s, 500ms) or plain seconds.
eco::launch::Duration grace_value(const std::string& text) {
  if (const auto d = eco::launch::parse_duration(text)) return *d;
  std::size_t used = 0;
  double seconds = -1;
  try {
    seconds = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || used == 0 || seconds < 0) {
    throw std::invalid_argument("--grace " + text +
                                ": expected seconds or a duration like 10s, 500ms");
  }
  return std::chrono::duration_cast<eco::launch::Duration>(std::chrono::duration<double>(seconds));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "eco-launch: runs the services of a compose file natively, as `docker compose up` runs them\n"
      "in containers: in dependency order (waiting for healthy dependencies), with prefixed logs\n"
      "(also in LOG_DIR/<service>.log), health checks, restart policies, and a clean shutdown on\n"
      "Ctrl-C / SIGTERM (reverse order, SIGTERM then SIGKILL after the grace period).\n"
      "Relative paths on the command line are relative to the current folder."};
  Options o;
  app.add_option("-f,--file", o.file, "The compose file")->capture_default_str();
  app.add_option("--project-dir", o.project_dir,
                 "Folder the services run in (default: x-native.project_dir of the file, relative "
                 "to the file, else the file's folder)");
  app.add_option("--only", o.only,
                 "Run only these services (and what they depend on); repeat or use commas")
      ->delimiter(',');
  app.add_option("--set", o.sets,
                 "SERVICE.OPTION=VALUE appends `--OPTION VALUE` (SERVICE.OPTION: `--OPTION`) to "
                 "the service's command; repeatable");
  app.add_option("--log-dir", o.log_dir, "Log folder (default: PROJECT_DIR/out/logs)");
  app.add_option("--grace", o.grace,
                 "Seconds (or a duration: 500ms, 1m) between SIGTERM and SIGKILL when stopping; "
                 "replaces every stop_grace_period (default: stop_grace_period, else 10s)");
  app.add_option("--exit-with", o.exit_with,
                 "When this service has ended (and its restart policy does not restart it), stop "
                 "everything and exit with its exit code");
  app.add_flag("--no-color", o.no_color, "No colours even on a terminal (also: NO_COLOR set)");
  auto* up = app.add_subcommand("up", "Start the services and supervise them until the end");
  auto* config = app.add_subcommand("config", "Print the resolved plan (order, commands, checks)");
  for (auto* sub : {up, config}) {
    sub->fallthrough();  // eco-launch's options may follow the subcommand too
    sub->footer(
        "The options of eco-launch (--file, --only, --exit-with, ...) may follow the "
        "subcommand; see eco-launch --help.");
  }
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);

  eco::launch::Plan plan;
  eco::launch::SupervisorOptions supervisor;
  try {
    auto project = eco::launch::load_compose_file(o.file);
    for (const auto& note : project.notes) std::cerr << "eco-launch: " << note << "\n";
    eco::launch::PlanOptions plan_options;
    plan_options.only = o.only;
    plan_options.sets = o.sets;
    if (!o.project_dir.empty()) plan_options.project_dir = o.project_dir;
    plan = eco::launch::make_plan(std::move(project), plan_options);
    if (!o.exit_with.empty()) {
      bool known = false;
      for (const auto& s : plan.project.services) known = known || s.name == o.exit_with;
      if (!known)
        throw std::invalid_argument("--exit-with " + o.exit_with + ": not a service of the plan");
      supervisor.exit_with = o.exit_with;
      for (const auto& s : plan.project.services) {
        const auto mode = s.restart.mode;
        if (s.name == o.exit_with && (mode == eco::launch::RestartMode::always ||
                                      mode == eco::launch::RestartMode::unless_stopped)) {
          std::cerr << "eco-launch: note: --exit-with " << s.name << ": its restart policy ("
                    << eco::launch::restart_policy_name(s.restart)
                    << ") restarts it after every exit, so only a signal ends the run\n";
        }
      }
    }
    if (!o.grace.empty()) supervisor.grace = grace_value(o.grace);
    supervisor.log_dir = o.log_dir.empty() ? plan.project.project_dir / "out" / "logs"
                                           : std::filesystem::absolute(o.log_dir);
    supervisor.color = !o.no_color && std::getenv("NO_COLOR") == nullptr && ::isatty(1) == 1;
  } catch (const std::exception& e) {
    std::cerr << "eco-launch: " << e.what() << "\n";
    return 2;
  }

  if (config->parsed()) {
    std::cout << eco::launch::describe_plan(plan);
    return 0;
  }
  try {
    return eco::launch::supervise(plan, supervisor);
  } catch (const std::exception& e) {
    std::cerr << "eco-launch: " << e.what() << "\n";
    return 2;
  }
}
