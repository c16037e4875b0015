#pragma once
// Child processes of the runner: started with posix_spawn (no shell unless asked for), each the
// leader of its own process group so that a signal reaches everything it started (a shell and
// its children) and the terminal's Ctrl-C reaches only the runner, which then stops the services
// in order. Standard output and error share one pipe, read without blocking; stdin is /dev/null.
#include <sys/types.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace eco::launch {

class SpawnError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SpawnSpec {
  std::vector<std::string> argv;
  std::vector<std::string> env;  // NAME=value
  std::filesystem::path cwd;
};

struct Child {
  pid_t pid = -1;      // also its process group id
  int output_fd = -1;  // read end of stdout+stderr: non-blocking, close-on-exec
};

// argv[0] without a slash is looked up on the PATH of `env` (not the runner's: x-native.path
// only exists for the child), with a slash relative to `cwd`. Throws SpawnError.
std::filesystem::path find_executable(const std::string& program, const std::string& path_variable,
                                      const std::filesystem::path& cwd);

Child spawn_child(const SpawnSpec& spec);

// Sends `signal` to the whole process group; a group already gone is fine.
void signal_group(pid_t group, int signal);

// Makes the runner the reaper of orphaned grandchildren (a service's background jobs), so none is
// left a zombie when the init of a container does not reap.
void become_subreaper();

}  // namespace eco::launch
