#include "emissions/model_location.hpp"

#include <cstdlib>
#include <string>

#ifndef ECO_DEFAULT_NEURALMOVES_DIR
#error "ECO_DEFAULT_NEURALMOVES_DIR must be defined by the build (libs/emissions/CMakeLists.txt)"
#endif

namespace eco::emissions {

std::filesystem::path default_model_dir() {
  const char* from_environment = std::getenv(std::string(kModelDirEnvironmentVariable).c_str());
  if (from_environment != nullptr && *from_environment != '\0') return from_environment;
  return ECO_DEFAULT_NEURALMOVES_DIR;
}

std::filesystem::path model_file(const std::filesystem::path& model_dir) {
  return model_dir / kModelFileName;
}

}  // namespace eco::emissions
