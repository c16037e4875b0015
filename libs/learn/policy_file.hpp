#pragma once
// Trained policies on disk and on the wire. A policy file is
//
//   ECO-POLICY\n
//   <header: one line of JSON>\n
//   <payload: header.payload_bytes bytes>
//   crc32 <8 lowercase hex digits>\n
//
// The CRC-32 (zlib's) covers every byte before the `crc32` line, header included. The header:
//   format_version  1
//   kind            "mrtl" (residual on the nominal controller) | "mtl" (from scratch)
//   policy_version  training iteration that produced the weights
//   actor           {layers: [obs, hidden..., actions], hidden_activation: "tanh",
//                    output_activation: "linear"}
//   critic          the same for the value network, or null
//   normalizer      {size, clip, epsilon}
//   payload_bytes   the payload's length
//   training_config the PPO configuration as YAML text
//   nominal         optional: the nominal controller the policy was trained on, as
//                   control::describe_nominal writes it (absent in files written before it was
//                   recorded)
// The payload, little-endian: actor parameters (float32, Mlp layout), log_std (float32 per
// action), critic parameters (float32, if any), then the observation normaliser's count
// (float64), mean (float64 x size) and variance (float64 x size).
//
// Loading either returns a complete, validated policy or throws PolicyFileError naming the file
// and the fault, so a service that reloads weights keeps its last good policy on any failure.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "learn/gaussian_policy.hpp"
#include "learn/mlp.hpp"
#include "learn/observation_normalizer.hpp"

namespace eco::learn {

class PolicyFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kPolicyFormatVersion = 1;

struct PolicyBundle {
  std::string kind;  // "mrtl" | "mtl"
  long policy_version = 0;
  GaussianPolicy actor;
  std::optional<Mlp> critic;
  ObservationNormalizer normalizer;  // size = the actor's observation size
  std::string training_config;
  // The nominal controller's parameters at training (control::describe_nominal); empty: not
  // recorded. Kept as text here: this library knows nothing of the controller.
  std::string nominal;
};

std::string encode_policy(const PolicyBundle& policy);
// `name` (a file name, a topic) prefixes every error message.
PolicyBundle decode_policy(std::string_view bytes, const std::string& name);

// Writes to a temporary file beside `file` and renames it, so readers never see half a file.
void save_policy_file(const std::filesystem::path& file, const PolicyBundle& policy);
PolicyBundle load_policy_file(const std::filesystem::path& file);

}  // namespace eco::learn
