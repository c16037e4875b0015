#pragma once
// Counts heap allocations of the test binary: malloc is interposed in alloc_counter.cpp (Eigen
// allocates with malloc, operator new ends there too), so a test can show that a hot path does
// not allocate. glibc only, and not under AddressSanitizer, which owns malloc itself.
#include <cstddef>

namespace eco::learn::testing {

bool allocation_counting_available();
std::size_t allocation_count();

}  // namespace eco::learn::testing
