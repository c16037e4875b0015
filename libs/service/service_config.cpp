#include "service/service_config.hpp"

namespace eco::service {

std::filesystem::path config_relative(const config::Section& section, const std::string& value) {
  const std::filesystem::path p(value);
  if (p.is_absolute()) return p;
  return std::filesystem::absolute(section.file()).parent_path() / p;
}

dds::ParticipantOptions read_dds_options(const config::Section& root, const std::string& name) {
  const config::Section d = root.section_or_empty("dds");
  dds::ParticipantOptions o;
  o.name = name;
  o.profiles = config_relative(root, d.text_or("profiles", "../dds/loopback.xml"));
  o.domain = static_cast<int>(d.integer_or("domain", {0, 232}, 0));
  d.reject_unknown_keys();
  if (!std::filesystem::exists(o.profiles)) {
    throw d.error("profiles", "file " + o.profiles.string() + " does not exist");
  }
  return o;
}

}  // namespace eco::service
