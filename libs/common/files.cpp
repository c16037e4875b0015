#include "common/files.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace eco {

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path staging_path(const std::filesystem::path& target) {
  return target.parent_path() /
         ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()));
}

void write_file_atomically(const std::filesystem::path& file, const std::string& content) {
  const auto tmp = staging_path(file);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(file.string() + ": cannot be written");
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(file.string() + ": write failed");
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace eco
