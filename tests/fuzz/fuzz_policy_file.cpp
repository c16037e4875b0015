// The policy-file decoder (files on disk and weights off the trainer's topic): any bytes either
// decode into a policy whose shapes agree and whose numbers are finite, or are refused with an
// error that names the source. Nothing else may escape, crash or hang.
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>

#include "learn/policy_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const eco::learn::PolicyBundle policy = eco::learn::decode_policy(bytes, "fuzzed.eco");
    if (policy.normalizer.size() != policy.actor.observation_size()) {
      std::cerr << "a policy whose normaliser and actor disagree was accepted\n";
      std::abort();
    }
  } catch (const std::exception& e) {
    if (std::string_view(e.what()).find("fuzzed.eco") == std::string_view::npos) {
      std::cerr << "a refusal that does not name its source: " << e.what() << "\n";
      std::abort();
    }
  }
  return 0;
}
