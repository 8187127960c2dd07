// aamio — the 64-bit finalizer of MurmurHash3 (fmix64), for the hash tables
// of the filters and the exporters: it spreads every input bit over the whole
// word, so the low bits of a flat table's slot index are good even for keys
// that are float bit patterns or small integers.
#pragma once

#include <cstdint>

namespace aam {

inline uint64_t mix64(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

} // namespace aam
