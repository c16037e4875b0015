#pragma once
// Where the NeuralMOVES weights live: the folder compiled in at build time (the shared data
// checkout), unless the environment variable ECO_NEURALMOVES_DIR names another, so installed
// binaries and CI can point at a copy without rebuilding.
#include <filesystem>
#include <string_view>

namespace eco::emissions {

inline constexpr std::string_view kModelFileName = "neuralmoves.json";
inline constexpr std::string_view kModelDirEnvironmentVariable = "ECO_NEURALMOVES_DIR";

// $ECO_NEURALMOVES_DIR when set and not empty, else the build's ECO_DEFAULT_NEURALMOVES_DIR.
std::filesystem::path default_model_dir();

// The weights file inside a model folder.
std::filesystem::path model_file(const std::filesystem::path& model_dir);

}  // namespace eco::emissions
