#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "config/yaml_section.hpp"
#include "test_support.hpp"

namespace eco::config {
namespace {

std::string message_of(const std::function<void()>& f) { return test::error_of<ConfigError>(f); }

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Config, ReadsValuesInRange) {
  const Section s = load_text("a: 3\nb: {c: 0.5}\nname: x\nlist: [1, 2]\n", "t.yaml");
  EXPECT_EQ(s.integer("a", {0, 10}), 3);
  EXPECT_EQ(s.section("b").number("c", {0, 1}), 0.5);
  EXPECT_EQ(s.text("name"), "x");
  EXPECT_EQ(s.number_list("list", {0, 5}).size(), 2u);
  EXPECT_EQ(s.number_or("missing", {0, 1}, 0.25), 0.25);
  EXPECT_NO_THROW(s.reject_unknown_keys());
}

TEST(Config, OutOfRangeNamesFileLineKeyAndRange) {
  const Section s = load_text("outer:\n  speed: 99\n", "suite.yaml");
  const auto m = message_of([&] { s.section("outer").number("speed", {1, 40}); });
  EXPECT_TRUE(contains(m, "suite.yaml:2:")) << m;
  EXPECT_TRUE(contains(m, "outer.speed")) << m;
  EXPECT_TRUE(contains(m, "[1, 40]")) << m;
}

TEST(Config, WrongTypeIsRefused) {
  const Section s = load_text("n: fast\nm: [1]\nw: 2.5\n", "t.yaml");
  EXPECT_TRUE(contains(message_of([&] { s.number("n", {0, 1}); }), "expected a number"));
  EXPECT_TRUE(contains(message_of([&] { s.text("m"); }), "expected a string"));
  EXPECT_TRUE(contains(message_of([&] { s.integer("w", {0, 5}); }), "whole number"));
}

TEST(Config, MissingKeyIsRefused) {
  const Section s = load_text("a: 1\n", "t.yaml");
  EXPECT_TRUE(contains(message_of([&] { s.number("b", {0, 1}); }), "'b': missing"));
}

TEST(Config, UnknownKeyIsRefused) {
  const Section s = load_text("a: 1\ntypo: 2\n", "t.yaml");
  s.integer("a", {0, 5});
  const auto m = message_of([&] { s.reject_unknown_keys(); });
  EXPECT_TRUE(contains(m, "unknown key 'typo'")) << m;
  EXPECT_TRUE(contains(m, "t.yaml:2")) << m;
}

TEST(Config, ChoiceListsAllowedValues) {
  const Section s = load_text("mode: sideways\n", "t.yaml");
  const auto m = message_of([&] { s.choice("mode", {"up", "down"}); });
  EXPECT_TRUE(contains(m, "up|down")) << m;
}

TEST(Config, MalformedYamlNamesTheLine) {
  const auto m = message_of([] { load_text("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_TRUE(contains(m, "bad.yaml:")) << m;
  EXPECT_TRUE(contains(m, "malformed YAML")) << m;
  EXPECT_TRUE(contains(message_of([] { load_text("- 1\n- 2\n", "list.yaml"); }), "mapping"));
  EXPECT_TRUE(contains(message_of([] { load_file("/nonexistent.yaml"); }), "cannot be read"));
}

TEST(Config, CommandLineOverridesAreValidatedLikeTheFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("eco-config-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "eval.yaml";
  std::ofstream(file) << "episode:\n  step_s: 0.5\nname: x\n";
  const Section s = load_file(file, {"episode.step_s=0.25", "noise.sigma2=0.5"});
  EXPECT_EQ(s.section("episode").number("step_s", {0, 1}), 0.25);
  EXPECT_EQ(s.section("noise").number("sigma2", {0, 1}), 0.5);  // created by the override
  EXPECT_EQ(s.text("name"), "x");
  EXPECT_TRUE(
      contains(message_of([&] {
                 load_file(file, {"episode.step_s=7"}).section("episode").number("step_s", {0, 1});
               }),
               "with --set overrides"));
  EXPECT_TRUE(contains(message_of([&] { load_file(file, {"episode.step_s"}); }), "KEY=VALUE"));
  EXPECT_TRUE(
      contains(message_of([&] { load_file(file, {"name.deeper=1"}); }), "is not a mapping"));
  // A misspelt override is an unknown key like a misspelt line of the file.
  const Section typo = load_file(file, {"nosie.sigma2=1"});
  typo.section("episode");
  typo.text("name");
  EXPECT_TRUE(contains(message_of([&] { typo.reject_unknown_keys(); }), "unknown key 'nosie'"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace eco::config
