#pragma once
// Running external programs (netconvert, sumo) without a shell, so paths with spaces or quotes
// are passed through untouched.
#include <filesystem>
#include <string>
#include <vector>

namespace eco {

struct ProcessResult {
  int exit_code = -1;  // -1 when the program could not be started or was killed by a signal
  std::string output;  // standard output and standard error together
};

// Runs argv[0] (looked up on PATH) in `working_dir` and waits for it.
ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::filesystem::path& working_dir = {});

// The absolute path of the running executable, to start helper processes of the same program.
std::filesystem::path self_executable();

}  // namespace eco
