#include "alloc_counter.hpp"

#include <atomic>

// GCC says __SANITIZE_ADDRESS__, clang __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
#define ECO_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ECO_ADDRESS_SANITIZER 1
#endif
#endif

#if defined(ECO_ADDRESS_SANITIZER)

namespace eco::learn::testing {
bool allocation_counting_available() { return false; }
std::size_t allocation_count() { return 0; }
}  // namespace eco::learn::testing

#else

extern "C" void* __libc_malloc(std::size_t size);

namespace {
std::atomic<std::size_t> g_allocations{0};
}

namespace eco::learn::testing {
bool allocation_counting_available() { return true; }
std::size_t allocation_count() { return g_allocations.load(); }
}  // namespace eco::learn::testing

extern "C" void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}

#endif
