#pragma once
// Drawing the suite's approaches from the context ranges. Approach i depends only on the suite
// seed and i, so `--limit N` yields a prefix of the full suite and not a different suite.
#include <vector>

#include "scenario/context.hpp"
#include "scenario/suite.hpp"

namespace eco::scenario {

ApproachContext sample_approach(const SuiteConfig& suite, int index);

// The first `count` approaches of the suite (count <= suite.approaches).
std::vector<ApproachContext> sample_approaches(const SuiteConfig& suite, int count);

// Held-out approaches: exactly round(test_fraction × approaches) of them, chosen by a seeded
// shuffle of the whole suite. Element i is true when approach i belongs to the test split.
std::vector<bool> test_split(const SuiteConfig& suite);

}  // namespace eco::scenario
