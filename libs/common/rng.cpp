#include "common/rng.hpp"

#include <cmath>

namespace eco {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::uint64_t derive_seed(std::uint64_t parent, std::string_view label, std::uint64_t index) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : label) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return splitmix64(splitmix64(parent ^ h) ^ splitmix64(index + 0x632be59bd9b4e019ULL));
}

long Rng::uniform_int(long lo, long hi) {
  const auto span = static_cast<double>(hi - lo + 1);
  const long k = lo + static_cast<long>(std::floor(uniform01() * span));
  return k > hi ? hi : k;
}

double Rng::exponential(double rate) { return -std::log1p(-uniform01()) / rate; }

}  // namespace eco
