// The YAML loaders: the scenario suite, the evaluation config, the PPO and training configs. The
// first byte picks the loader, the rest is the file. Any input either loads or is refused with
// an eco::config::ConfigError (or a runtime_error from a file it names) that says which file;
// nothing else may escape, crash or hang.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "eval/eval_config.hpp"
#include "learn/ppo_config.hpp"
#include "scenario/suite.hpp"
#include "training/training_config.hpp"

namespace {

const std::filesystem::path& scratch_file() {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("eco-fuzz-config-" + std::to_string(getpid()) + ".yaml");
  return file;
}

void load(char loader, const std::filesystem::path& file) {
  switch (loader) {
    case 's':
      eco::scenario::load_suite(file);
      break;
    case 'e':
      eco::eval::load_eval_config(file);
      break;
    case 'p':
      eco::learn::load_ppo_config(file);
      break;
    default:
      eco::training::load_training_config(file);
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto& file = scratch_file();
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    load(static_cast<char>(data[0]), file);
  } catch (const std::exception& e) {
    // A refusal must say what it refused: the file, or a file it points to.
    const std::string what = e.what();
    if (what.find(file.filename().string()) == std::string::npos &&
        what.find('/') == std::string::npos) {
      std::cerr << "a refusal that names no file: " << what << "\n";
      std::abort();
    }
  }
  return 0;
}
