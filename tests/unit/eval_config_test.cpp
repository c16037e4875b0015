#include "eval/eval_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace eco::eval {
namespace {

const std::filesystem::path kDefault =
    std::filesystem::path(ECO_SOURCE_DIR) / "configs/eval/default.yaml";

TEST(EvalConfig, EpisodesRunThePlannedSignalsUnlessTheSignalFreeReferenceIsAsked) {
  sumo::EpisodeSpec spec;
  apply_episode_settings(load_eval_config(kDefault), spec);
  EXPECT_FALSE(spec.approach_green);
  EXPECT_TRUE(spec.permissive_stop_bound);
  EXPECT_DOUBLE_EQ(spec.timing.horizon_s, 1000.0);

  const auto reference =
      load_eval_config(kDefault, {"episode.signals=approach_green", "episode.horizon_s=300"});
  apply_episode_settings(reference, spec);
  EXPECT_TRUE(spec.approach_green);
  EXPECT_DOUBLE_EQ(spec.timing.horizon_s, 300.0);
}

TEST(EvalConfig, UnknownSignalsAreRefusedByName) {
  try {
    load_eval_config(kDefault, {"episode.signals=all_green"});
    FAIL() << "accepted episode.signals=all_green";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("episode.signals"), std::string::npos) << what;
    EXPECT_NE(what.find("planned|approach_green"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace eco::eval
