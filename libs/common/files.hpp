#pragma once
// File writes that never leave a half-written file behind: content goes to a temporary sibling
// that is renamed over the target only when complete.
#include <filesystem>
#include <string>

namespace eco {

std::string read_text_file(const std::filesystem::path& file);
void write_file_atomically(const std::filesystem::path& file, const std::string& content);
// A sibling path unique to this process, for staging a file or folder before a rename.
std::filesystem::path staging_path(const std::filesystem::path& target);

}  // namespace eco
