#include "learn/policy_file.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "learn/normal.hpp"

namespace eco::learn {
namespace {

namespace fs = std::filesystem;

PolicyBundle example_policy() {
  GaussianPolicy actor({4, 8, 8, 2}, {}, 11, -0.7f);
  Mlp critic({4, 6, 1}, {}, 12);
  ObservationNormalizer norm(4, {5.0, 1e-6});
  NormalSampler normal(13);
  Eigen::MatrixXf data(4, 50);
  for (float& v : data.reshaped()) v = static_cast<float>(2.0 * normal.next() + 1.0);
  norm.update(data);
  return {"mrtl", 42, actor, critic, norm, "ppo:\n  gamma: 0.99\n", "idm.tau_s=1\n"};
}

// The pieces of an encoded file, to damage one and seal it again with a correct checksum, as a
// writer with a bug (rather than a broken disk) would.
struct Parts {
  std::string header;  // JSON line, without the newline
  std::string payload;
};

Parts split(const std::string& bytes) {
  const std::size_t magic = std::strlen("ECO-POLICY\n");
  const std::size_t header_end = bytes.find('\n', magic);
  return {bytes.substr(magic, header_end - magic),
          bytes.substr(header_end + 1, bytes.size() - header_end - 1 - 15)};
}

std::string seal(const Parts& p) {
  std::string out = "ECO-POLICY\n" + p.header + "\n" + p.payload;
  const auto crc =
      ::crc32(0L, reinterpret_cast<const Bytef*>(out.data()), static_cast<uInt>(out.size()));
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08lx", static_cast<unsigned long>(crc));
  return out + "crc32 " + hex + "\n";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

void expect_refused(const std::string& bytes, const std::string& fragment) {
  try {
    decode_policy(bytes, "policy.bin");
    ADD_FAILURE() << "accepted a file that should fail with: " << fragment;
  } catch (const PolicyFileError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.starts_with("policy.bin: ")) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(PolicyFile, RoundTripGivesIdenticalOutputs) {
  const PolicyBundle original = example_policy();
  const fs::path file = fs::temp_directory_path() / "eco_learn_policy_roundtrip.bin";
  save_policy_file(file, original);
  const PolicyBundle loaded = load_policy_file(file);
  fs::remove(file);

  EXPECT_EQ(loaded.kind, "mrtl");
  EXPECT_EQ(loaded.policy_version, 42);
  EXPECT_EQ(loaded.training_config, original.training_config);
  EXPECT_EQ(loaded.nominal, "idm.tau_s=1\n");
  EXPECT_EQ(loaded.actor.mean_net().layer_sizes(), original.actor.mean_net().layer_sizes());
  EXPECT_EQ(loaded.actor.parameters(), original.actor.parameters());
  ASSERT_TRUE(loaded.critic.has_value());
  EXPECT_EQ(loaded.critic->parameters(), original.critic->parameters());
  EXPECT_EQ(loaded.normalizer.settings().clip, 5.0);
  EXPECT_EQ(loaded.normalizer.moments().count(), 50.0);

  // Same inputs through normaliser, actor and critic give bit-identical outputs.
  Eigen::MatrixXf raw(4, 3);
  raw << 1, 2, 3, -4, 0.5f, 9, 1, 1, -2, 0, 0, 7;
  Eigen::MatrixXf za(4, 3), zb(4, 3);
  original.normalizer.normalize(raw, za);
  loaded.normalizer.normalize(raw, zb);
  EXPECT_EQ(za, zb);
  MlpActivations a, b;
  original.actor.mean_net().forward(za, a);
  loaded.actor.mean_net().forward(zb, b);
  EXPECT_EQ(a.output(), b.output());
  original.critic->forward(za, a);
  loaded.critic->forward(zb, b);
  EXPECT_EQ(a.output(), b.output());
  EXPECT_EQ(encode_policy(loaded), encode_policy(original));
}

TEST(PolicyFile, TheNominalControllerIsRecordedOnlyWhenKnown) {
  PolicyBundle unrecorded = example_policy();
  unrecorded.nominal.clear();
  const std::string bytes = encode_policy(unrecorded);
  EXPECT_EQ(bytes.find("\"nominal\""), std::string::npos);  // as files written before it
  EXPECT_EQ(decode_policy(bytes, "p").nominal, "");
  // Recorded, it is sealed by the checksum; sealed again, anything but text is refused.
  const std::string recorded = encode_policy(example_policy());
  const std::string key = "\"nominal\":\"idm.tau_s=1\\n\"";
  expect_refused(replaced(recorded, key, "\"nominal\":\"idm.tau_s=0.6\\n\""), "checksum mismatch");
  Parts parts = split(recorded);
  parts.header = replaced(parts.header, key, "\"nominal\":17");
  expect_refused(seal(parts), "malformed header");
}

TEST(PolicyFile, CriticIsOptional) {
  PolicyBundle p = example_policy();
  p.critic.reset();
  p.kind = "mtl";
  const PolicyBundle loaded = decode_policy(encode_policy(p), "p");
  EXPECT_FALSE(loaded.critic.has_value());
  EXPECT_EQ(loaded.kind, "mtl");
}

TEST(PolicyFile, RefusesTruncatedFiles) {
  const std::string good = encode_policy(example_policy());
  for (std::size_t keep : {std::size_t{0}, std::size_t{5}, std::size_t{40}, good.size() / 2,
                           good.size() - 10, good.size() - 1}) {
    expect_refused(good.substr(0, keep), "truncated");
  }
}

TEST(PolicyFile, RefusesABadChecksum) {
  std::string bytes = encode_policy(example_policy());
  bytes[bytes.size() - 100] ^= 0x01;  // one bit of the payload
  expect_refused(bytes, "checksum mismatch");
  std::string header_changed = encode_policy(example_policy());
  header_changed = replaced(header_changed, "\"policy_version\":42", "\"policy_version\":43");
  expect_refused(header_changed, "checksum mismatch");
}

TEST(PolicyFile, RefusesAShapeThatDoesNotMatchTheArchitecture) {
  Parts p = split(encode_policy(example_policy()));
  p.header = replaced(p.header, "\"layers\":[4,8,8,2]", "\"layers\":[4,8,9,2]");
  expect_refused(seal(p), "declared architecture needs");
  Parts short_payload = split(encode_policy(example_policy()));
  short_payload.payload.resize(short_payload.payload.size() - 8);
  expect_refused(seal(short_payload), "truncated");
  Parts bad_critic = split(encode_policy(example_policy()));
  bad_critic.header = replaced(bad_critic.header, "\"layers\":[4,6,1]", "\"layers\":[4,6,2]");
  expect_refused(seal(bad_critic), "one value");
}

TEST(PolicyFile, RefusesNonFiniteWeights) {
  for (float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Parts p = split(encode_policy(example_policy()));
    std::memcpy(p.payload.data() + 4 * 7, &bad, 4);  // an actor weight
    expect_refused(seal(p), "actor weights contain NaN or infinite");
  }
  Parts p = split(encode_policy(example_policy()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(p.payload.data() + p.payload.size() - 8, &nan, 8);  // last normaliser variance
  expect_refused(seal(p), "normaliser variances");
}

TEST(PolicyFile, RefusesUnknownVersionsKindsAndForeignFiles) {
  Parts p = split(encode_policy(example_policy()));
  p.header = replaced(p.header, "\"format_version\":1", "\"format_version\":2");
  expect_refused(seal(p), "unknown format version 2");
  Parts k = split(encode_policy(example_policy()));
  k.header = replaced(k.header, "\"kind\":\"mrtl\"", "\"kind\":\"nominal\"");
  expect_refused(seal(k), "unknown policy kind 'nominal'");
  Parts j = split(encode_policy(example_policy()));
  j.header = j.header.substr(0, j.header.size() - 1);  // the closing brace
  expect_refused(seal(j), "not valid JSON");
  expect_refused("{\"format_version\": 1}\n", "not a policy file");
}

// The reload pattern of a running service: a failed load leaves the current policy untouched.
TEST(PolicyFile, AFailedLoadKeepsTheLastGoodPolicy) {
  const fs::path file = fs::temp_directory_path() / "eco_learn_policy_reload.bin";
  save_policy_file(file, example_policy());
  PolicyBundle current = load_policy_file(file);
  {
    std::ofstream damage(file, std::ios::binary | std::ios::trunc);
    damage << "ECO-POLICY\n{\"format_version\":1";
  }
  try {
    current = load_policy_file(file);
    ADD_FAILURE() << "loaded a damaged file";
  } catch (const PolicyFileError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(current.actor.parameters(), example_policy().actor.parameters());
  fs::remove(file);
  EXPECT_THROW(load_policy_file(file), PolicyFileError);
}

}  // namespace
}  // namespace eco::learn
