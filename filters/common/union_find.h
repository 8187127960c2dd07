// Disjoint sets over 0..n-1 (charts, connected pieces). The smaller root
// always wins a union, so the sets and their representatives do not depend
// on the order of the unions: what the deterministic filters need.
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

namespace aam::filters {

struct UnionFind {
  std::vector<uint32_t> parent;

  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }

  /// The representative of a's set: its smallest member (path halving).
  uint32_t find(uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }

  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b)
      parent[b] = a;
    else if (b < a)
      parent[a] = b;
  }
};

} // namespace aam::filters
