// glTF reader, internal: smoothing groups from normals (the rule is in the
// header).
#include "gltf_read_smoothing.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

namespace aam::gltf_read {

namespace {

uint32_t find(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x)
    x = parent[x] = parent[parent[x]];
  return x;
}

bool agree(const Vec3& a, const Vec3& b) {
  const double la = std::sqrt(double(a.x) * a.x + double(a.y) * a.y + double(a.z) * a.z);
  const double lb = std::sqrt(double(b.x) * b.x + double(b.y) * b.y + double(b.z) * b.z);
  if (la == 0 || lb == 0) return false;
  return (double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z) / (la * lb) >= 0.999;
}

} // namespace

std::vector<uint32_t> smoothing_from_normals(const std::vector<Vec3>& positions,
                                             const std::vector<std::array<uint32_t, 3>>& triangles,
                                             const std::vector<Vec3>& corner_normals) {
  const size_t nt = triangles.size();
  // 1. Weld by exact position (+0.0f makes -0 and 0 one key).
  std::vector<uint32_t> order(positions.size());
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](uint32_t i) {
    const Vec3& p = positions[i];
    return std::make_tuple(p.x + 0.0f, p.y + 0.0f, p.z + 0.0f);
  };
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key(a) < key(b); });
  std::vector<uint32_t> weld(positions.size());
  uint32_t nw = 0;
  for (size_t i = 0; i < order.size(); ++i) {
    if (i > 0 && key(order[i]) != key(order[i - 1])) ++nw;
    weld[order[i]] = nw;
  }
  if (!order.empty()) ++nw;

  // 2. Edges by welded ends: (low, high, triangle, corner of low, corner of high).
  struct Edge {
    uint32_t lo, hi, t, clo, chi;
  };
  std::vector<Edge> edges;
  edges.reserve(nt * 3);
  for (uint32_t t = 0; t < nt; ++t)
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t k2 = (k + 1) % 3, a = weld[triangles[t][k]], b = weld[triangles[t][k2]];
      if (a == b) continue;
      if (a < b)
        edges.push_back({a, b, t, k, k2});
      else
        edges.push_back({b, a, t, k2, k});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return std::tie(x.lo, x.hi, x.t) < std::tie(y.lo, y.hi, y.t);
  });
  std::vector<uint32_t> parent(nt);
  std::iota(parent.begin(), parent.end(), 0u);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi)
      ++j;
    for (size_t x = i; x < j; ++x)
      for (size_t y = x + 1; y < j; ++y) {
        const Edge &e = edges[x], &f = edges[y];
        if (e.t == f.t) continue;
        if (agree(corner_normals[3 * e.t + e.clo], corner_normals[3 * f.t + f.clo]) &&
            agree(corner_normals[3 * e.t + e.chi], corner_normals[3 * f.t + f.chi]))
          parent[find(parent, e.t)] = find(parent, f.t);
      }
    i = j;
  }

  // 3. Regions numbered in order of their first triangle; single ones flat.
  std::vector<uint32_t> region(nt), size;
  std::vector<uint32_t> region_of_root(nt, UINT32_MAX);
  for (uint32_t t = 0; t < nt; ++t) {
    uint32_t r = find(parent, t);
    if (region_of_root[r] == UINT32_MAX) {
      region_of_root[r] = uint32_t(size.size());
      size.push_back(0);
    }
    region[t] = region_of_root[r];
    ++size[region[t]];
  }
  const size_t nr = size.size();

  // 4. Regions touching at a welded vertex, then greedy colouring.
  std::vector<std::pair<uint32_t, uint32_t>> touch; // (welded vertex, region)
  touch.reserve(nt * 3);
  for (uint32_t t = 0; t < nt; ++t)
    if (size[region[t]] > 1)
      for (uint32_t v : triangles[t])
        touch.emplace_back(weld[v], region[t]);
  std::sort(touch.begin(), touch.end());
  touch.erase(std::unique(touch.begin(), touch.end()), touch.end());
  std::vector<std::vector<uint32_t>> neighbours(nr);
  for (size_t i = 0; i < touch.size();) {
    size_t j = i;
    while (j < touch.size() && touch[j].first == touch[i].first)
      ++j;
    for (size_t x = i; x < j; ++x)
      for (size_t y = i; y < j; ++y)
        if (x != y) neighbours[touch[x].second].push_back(touch[y].second);
    i = j;
  }
  for (std::vector<uint32_t>& n : neighbours) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  std::vector<int> bit(nr, -1);
  for (size_t r = 0; r < nr; ++r) {
    if (size[r] <= 1) continue;
    std::array<uint32_t, 32> used{};
    for (uint32_t n : neighbours[r])
      if (bit[n] >= 0) ++used[size_t(bit[n])];
    bit[r] = int(std::min_element(used.begin(), used.end()) - used.begin());
  }
  std::vector<uint32_t> masks(nt, 0);
  for (uint32_t t = 0; t < nt; ++t)
    if (bit[region[t]] >= 0) masks[t] = 1u << bit[region[t]];
  return masks;
}

} // namespace aam::gltf_read
