#pragma once
// The settings every service config shares: how to reach DDS.
#include <filesystem>

#include "config/yaml_section.hpp"
#include "dds/participant.hpp"

namespace eco::service {

// Reads `dds: {profiles: FILE, domain: N}`; a relative profile path is taken from the config
// file's folder. Defaults: configs/dds/loopback.xml beside the configs, domain 0.
dds::ParticipantOptions read_dds_options(const config::Section& root, const std::string& name);

// A path from a config value, relative to the config file's folder.
std::filesystem::path config_relative(const config::Section& section, const std::string& value);

}  // namespace eco::service
