// FNV-1a, 64 bits: the one hash of trajectories (goldens), specs (spec_hash) and pictures
// (ETags). An identity, not a security property.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace swarm {

constexpr uint64_t kFnv1aBasis = 0xCBF29CE484222325ULL;

// `h` folded with the n bytes at `data` (start from kFnv1aBasis).
inline uint64_t fnv1a(uint64_t h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 0x100000001B3ULL;
  return h;
}

// The hash of `bytes` as 16 lower-case hex digits.
inline std::string fnv1a_hex(std::string_view bytes) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(fnv1a(kFnv1aBasis, bytes.data(), bytes.size())));
  return buf;
}

}  // namespace swarm
