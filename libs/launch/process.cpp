#include "launch/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

namespace eco::launch {
namespace {

// Frees the posix_spawn objects on every path out.
struct SpawnObjects {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  SpawnObjects() {
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attr);
  }
  ~SpawnObjects() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
  SpawnObjects(const SpawnObjects&) = delete;
  SpawnObjects& operator=(const SpawnObjects&) = delete;
};

bool executable(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::filesystem::path find_executable(const std::string& program, const std::string& path_variable,
                                      const std::filesystem::path& cwd) {
  if (program.find('/') != std::string::npos) {
    const std::filesystem::path given(program);
    const std::filesystem::path p = given.is_absolute() ? given : cwd / given;
    if (!executable(p)) {
      throw SpawnError(program + ": no executable file at " + p.lexically_normal().string());
    }
    return p.lexically_normal();
  }
  std::stringstream dirs(path_variable.empty() ? "/usr/local/bin:/usr/bin:/bin" : path_variable);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::filesystem::path base = dir.empty() ? cwd : std::filesystem::path(dir);
    const std::filesystem::path p = (base.is_absolute() ? base : cwd / base) / program;
    if (executable(p)) return p.lexically_normal();
  }
  throw SpawnError(program + ": not found on PATH (" + path_variable + ")");
}

Child spawn_child(const SpawnSpec& spec) {
  if (spec.argv.empty()) throw SpawnError("empty command");
  std::string path_variable;
  for (const auto& e : spec.env) {
    if (e.rfind("PATH=", 0) == 0) path_variable = e.substr(5);
  }
  const std::filesystem::path program = find_executable(spec.argv.front(), path_variable, spec.cwd);
  std::error_code ec;
  if (!std::filesystem::is_directory(spec.cwd, ec)) {
    throw SpawnError("working folder " + spec.cwd.string() + " does not exist");
  }

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw SpawnError(std::string("pipe: ") + std::strerror(errno));

  SpawnObjects o;
  posix_spawn_file_actions_addopen(&o.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&o.actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&o.actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addchdir_np(&o.actions, spec.cwd.c_str());
  // The runner blocks the signals it waits for and ignores SIGPIPE; the child starts clean.
  sigset_t empty;
  sigemptyset(&empty);
  sigset_t defaults;
  sigemptyset(&defaults);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGCHLD, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&o.attr, &empty);
  posix_spawnattr_setsigdefault(&o.attr, &defaults);
  posix_spawnattr_setpgroup(&o.attr, 0);
  posix_spawnattr_setflags(&o.attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  std::vector<char*> argv;
  for (const auto& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (const auto& e : spec.env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);

  pid_t pid = -1;
  const int rc =
      ::posix_spawn(&pid, program.c_str(), &o.actions, &o.attr, argv.data(), envp.data());
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    throw SpawnError(spec.argv.front() + ": cannot be started: " + std::strerror(rc));
  }
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  return Child{pid, fds[0]};
}

void signal_group(pid_t group, int signal) {
  if (group > 0) ::kill(-group, signal);
}

void become_subreaper() { ::prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0); }

}  // namespace eco::launch
