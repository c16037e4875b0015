#pragma once
// `eco-eval --transport dds`: the same evaluation through the deployed services. It starts an
// eco-spat and a pooled eco-policy on a DDS domain of its own, then runs one eco-simulator per
// episode against them and reads back the simulator's result row.
#include <filesystem>
#include <string>
#include <vector>

#include "scenario/catalog.hpp"

namespace eco::eval {

struct DdsDeploymentOptions {
  // The folder of the calling program (eco-eval): the services sit beside it where installed
  // (bin/eco-spat), or in sibling folders in the build tree (services/spat/eco-spat).
  std::filesystem::path services_dir;
  std::filesystem::path configs_dir;  // configs/ of the repository
  std::filesystem::path eval_config;  // timing, fleet and nominal parameters
  std::filesystem::path catalog;
  std::string method;                 // nominal | idm | mrtl | mtl
  std::filesystem::path policy_file;  // the learned methods' policy
  int domain = 0;
};

class DdsDeployment {
 public:
  explicit DdsDeployment(DdsDeploymentOptions options);
  ~DdsDeployment();  // stops the services it started
  DdsDeployment(const DdsDeployment&) = delete;
  DdsDeployment& operator=(const DdsDeployment&) = delete;

  // The result fields (eval::result_columns()) of one episode through the services.
  std::string run(const scenario::ScenarioEntry& entry, int seed);

 private:
  std::filesystem::path executable(const std::string& name) const;

  DdsDeploymentOptions options_;
  std::filesystem::path scratch_;
  std::vector<int> services_;  // pids
};

}  // namespace eco::eval
