// simplify core — see simplify_core.h for the contract; the measurements
// and the reasons for the choices are in filters/simplify.cpp (CONTRIBUTOR
// NOTES). In short:
//
// - Topology over exact positions: render vertices (wedges) at one position
//   in every frame are one vertex. Each triangle corner keeps its wedge.
// - Classification once (classify()): open borders, attribute seams,
//   smoothing and region borders are feature edges; a vertex with none is
//   interior (moves freely), with exactly two is on a feature line (moves
//   only along it, onto the vertex at the other end of one of its feature
//   edges), anything else (1 or >= 3 feature edges, an edge of more than two
//   triangles, several fans, a locked border) never moves.
// - Quadrics in double: area-weighted planes per vertex and per frame,
//   constraint planes along feature edges, and Hoppe's attribute quadrics
//   per wedge (frame 0), whose best attribute values for a position are
//   eliminated in closed form, so the optimal position stays a 3x3 solve.
// - Passes in the style of meshoptimizer: every candidate edge is ranked,
//   the ranks are radix-sorted, and collapses are done in order while none
//   of their endpoints was touched in this pass, up to the pass's share of
//   the reduction; then the triangles are rebuilt and the next pass starts.
//   Each collapse checks the link condition (no non-manifold result) and
//   that no surviving triangle flips or degenerates in any frame.
#include "simplify_core.h"

#include <aam/hash.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace aam::filters::simplify_core {

namespace {

constexpr uint32_t kNone = UINT32_MAX;
/// Vertices with more corners than this are locked with their ring (classify()).
constexpr uint32_t kMaxValence = 256;
constexpr uint8_t kNext[3] = {1, 2, 0};
constexpr uint8_t kPrev[3] = {2, 0, 1};

inline uint32_t next_corner(uint32_t c) {
  return c - c % 3 + kNext[c % 3];
}
inline uint32_t prev_corner(uint32_t c) {
  return c - c % 3 + kPrev[c % 3];
}

enum Kind : uint8_t { kInterior = 0, kFeature = 1, kLocked = 2 };

// Edge states of a half-edge (the corner's edge to the next corner).
constexpr uint32_t kBorderEdge = UINT32_MAX;      ///< no opposite half-edge
constexpr uint32_t kNonManifold = UINT32_MAX - 1; ///< more than two triangles, or inconsistent orientation

struct P3 {
  float x, y, z;
};

inline uint32_t float_bits(float f) {
  f += 0.0f; // -0 -> +0
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

/// A candidate collapse. mode kMerge: v0 and v1 (both interior) merge at
/// the optimal position p (frame 0; later frames are recomputed); kMove: v0
/// moves onto v1.
struct Collapse {
  uint32_t v0, v1;
  float error; ///< Cost::rank
  float limit; ///< Cost::normalized: a squared distance relative to the diagonal (max_error)
  uint32_t mode;
  float p[3]; ///< kMerge: the position rank() found (frame 0), so the collapse need not solve again
};
constexpr uint32_t kMerge = 0, kMove = 1;

/// What a collapse costs. For each frame, Q is the quadric error at the new
/// position (the integral over the merged faces of the squared distance to
/// their planes, plus the weighted attribute terms) and A the area merged.
/// `normalized` is the mean over the frames of Q / A, a squared distance
/// (the attribute terms counted in frame 0), which max_error limits and the
/// reports give, whatever the number of frames. `rank`, which orders the collapses, sums Q / sqrt(A):
/// ranking by Q / A alone lets large flat-ish triangles grow into long
/// slivers (higher mean error: 1.32x PyMeshLab's on nefertiti at 10 %),
/// ranking by Q alone makes small features cheap to destroy (Hausdorff
/// 0.054 instead of 0.033 on shapes_streetlamp2 at 10 %); the geometric
/// mean of the two was the best compromise measured (bench_simplify and the
/// real files: mean 1.14x PyMeshLab's on nefertiti, Hausdorff within 5 % of
/// the better of the two everywhere else).
struct Cost {
  double rank = 0, normalized = 0;
};

inline double rank_of(double q, double area) {
  return area > 0 ? q / std::sqrt(area) : q;
}

/// Wedges on the two sides of an edge: at the moving vertex and at the target.
struct SidePairs {
  uint32_t from[2];
  uint32_t to[2];
  int count = 0;
  uint32_t faces = 0; ///< live triangles containing the edge
};

/// LSD radix sort of the float keys' top 22 bits (errors are >= 0, so the
/// bits order like the values), stable: ties keep candidate order.
void sort_by_error(const Collapse* items, size_t n, std::vector<uint32_t>& order,
                   std::vector<uint32_t>& tmp) {
  order.resize(n);
  tmp.resize(n);
  std::vector<uint32_t> keys(n);
  for (size_t i = 0; i < n; ++i) {
    uint32_t u;
    std::memcpy(&u, &items[i].error, sizeof u);
    keys[i] = u >> 10;
  }
  uint32_t hist0[2048] = {}, hist1[2048] = {};
  for (size_t i = 0; i < n; ++i) {
    ++hist0[keys[i] & 2047];
    ++hist1[(keys[i] >> 11) & 2047];
  }
  uint32_t s0 = 0, s1 = 0;
  for (int b = 0; b < 2048; ++b) {
    const uint32_t c0 = hist0[b], c1 = hist1[b];
    hist0[b] = s0;
    hist1[b] = s1;
    s0 += c0;
    s1 += c1;
  }
  for (size_t i = 0; i < n; ++i)
    tmp[hist0[keys[i] & 2047]++] = static_cast<uint32_t>(i);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t j = tmp[i];
    order[hist1[(keys[j] >> 11) & 2047]++] = j;
  }
}

class Engine {
public:
  Engine(const CoreMesh& mesh, const CoreOptions& options) : in_(mesh), opt_(options) {}

  CoreResult run();

private:
  // ---- setup ----
  void build_vertices();
  void build_faces();
  void build_adjacency();
  void classify();
  void build_quadrics();
  // ---- passes ----
  bool pass(size_t target);
  void rank(std::vector<Collapse>& out);
  bool evaluate_corner(uint32_t c, Collapse& out);
  bool side_pairs(uint32_t v, uint32_t t, SidePairs& s) const;
  bool evaluate_move(uint32_t v, uint32_t t, const SidePairs& s, Cost& cost) const;
  Cost evaluate_merge(uint32_t v0, uint32_t v1, uint32_t w0, uint32_t w1, double* p) const;
  bool check_collapse(const Collapse& c, const double* p, SidePairs& sides);
  void apply(const Collapse& c, const double* p, const SidePairs& s);
  void finish_pass();
  void make_result(CoreResult& r);

  uint32_t wedge_of(uint32_t v) const { return wedge_first_[v]; }
  const P3& pos(size_t f, uint32_t v) const { return pos_[f * nv_ + v]; }
  P3& pos(size_t f, uint32_t v) { return pos_[f * nv_ + v]; }
  const Quadric& quad(size_t f, uint32_t v) const { return quad_[f * nv_ + v]; }
  Quadric& quad(size_t f, uint32_t v) { return quad_[f * nv_ + v]; }
  uint32_t rv(uint32_t v) const { return vremap_[v]; }

  const CoreMesh& in_;
  const CoreOptions& opt_;
  size_t frames_ = 1, k_ = 0;
  uint32_t nv_ = 0; ///< topological vertices
  double center_[3] = {0, 0, 0}, scale_ = 1, diagonal_ = 0;
  double weights2_[kMaxAttributes] = {}; ///< attribute weights squared

  // wedges (input vertices)
  std::vector<uint32_t> wedge_vertex_; ///< wedge -> topological vertex (kNone: unused)
  std::vector<uint32_t> wedge_first_;  ///< vertex -> its first wedge (input position source)
  std::vector<float> attr_;            ///< current attribute values, k_ per wedge
  std::vector<uint8_t> attr_changed_;
  std::vector<AttributeQuadric> wquad_;
  std::vector<uint32_t> wremap_;

  // vertices
  std::vector<P3> pos_; ///< frames_ * nv_, normalized
  std::vector<uint8_t> moved_;
  std::vector<Quadric> quad_; ///< frames_ * nv_
  std::vector<uint8_t> kind_;
  std::vector<uint32_t> vwedge_; ///< the one wedge of an interior vertex
  std::vector<uint32_t> fn_;     ///< 2 per feature vertex: the other ends of its feature edges
  std::vector<uint8_t> fborder_; ///< bit i: feature edge i is an open border
  std::vector<uint32_t> vremap_;
  std::vector<uint8_t> touched_;
  std::vector<uint32_t> touched_list_, wtouched_list_;
  std::vector<uint32_t> mark_;
  uint32_t stamp_ = 0;

  // faces (live, compacted between passes)
  std::vector<uint32_t> fv_, fw_, fsrc_;
  size_t live_ = 0;
  // vertex -> corners of the live faces
  std::vector<uint32_t> offsets_, corners_;
  struct Ring {
    uint32_t next, prev; ///< the corner's face's other vertices, in order
  };
  std::vector<Ring> ring_; ///< parallel to corners_
  struct Fan {
    uint32_t x, y; ///< a live face (v, x, y) around a vertex, after this pass's remap
  };
  std::vector<Fan> fan0_, fan1_;
  std::vector<uint32_t> opposite_; ///< per corner at classification
  std::vector<uint8_t> feature_;   ///< per corner at classification: its edge is a feature edge
  std::vector<double> pscratch_;   ///< 3 per frame

  // per pass
  std::vector<Collapse> collapses_;
  size_t collapse_count_ = 0;
  std::vector<uint32_t> order_, sort_tmp_;
  size_t removed_in_pass_ = 0;
  double result_error_ = 0;    ///< squared: the largest Collapse::limit done
  size_t over_limit_ = 0;      ///< candidates of the last pass skipped for max_error
  double rank_max_ = 0;        ///< the largest Collapse::error done
  double geometric_error_ = 0; ///< squared, the plane quadrics' part of result_error_
  double geometric_error(const Collapse& c, const double* p) const;
  CoreStats stats_;
};

// ---- setup ----------------------------------------------------------------------

void Engine::build_vertices() {
  const size_t n = in_.vertex_count;
  std::vector<char> used(n, 0);
  for (size_t i = 0; i < in_.index_count; ++i)
    used[in_.indices[i]] = 1;

  // Bounding box of every used position of every frame.
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool any = false;
  for (size_t f = 0; f < frames_; ++f) {
    const float* p = in_.positions + f * n * 3;
    for (size_t i = 0; i < n; ++i) {
      if (!used[i]) continue;
      for (int a = 0; a < 3; ++a) {
        const double c = p[i * 3 + a];
        if (!any || c < lo[a]) lo[a] = c;
        if (!any || c > hi[a]) hi[a] = c;
      }
      any = true;
    }
  }
  for (int a = 0; a < 3; ++a)
    center_[a] = 0.5 * (lo[a] + hi[a]);
  const double box = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                               (hi[2] - lo[2]) * (hi[2] - lo[2]));
  diagonal_ = opt_.diagonal > 0 ? opt_.diagonal : box;
  scale_ = diagonal_ > 0 ? 1.0 / diagonal_ : 1.0;

  // Position classes: a flat hash table of wedge indices over the bits of
  // every frame's coordinates (-0 as 0).
  size_t capacity = 16;
  while (capacity < 2 * n)
    capacity <<= 1;
  const size_t mask = capacity - 1;
  std::vector<uint32_t> table(capacity, kNone);
  wedge_vertex_.assign(n, kNone);
  const uint32_t* component = in_.vertex_component;
  auto hash = [&](size_t i) {
    uint64_t h = 0x9E3779B97F4A7C15ull ^ (component ? mix64(uint64_t(component[i]) + 1) : 0);
    for (size_t f = 0; f < frames_; ++f) {
      const float* p = in_.positions + (f * n + i) * 3;
      h = mix64(h ^ (uint64_t(float_bits(p[0])) << 32 | float_bits(p[1])));
      h = mix64(h ^ float_bits(p[2]));
    }
    return h;
  };
  auto equal = [&](size_t i, size_t j) {
    if (component && component[i] != component[j]) return false;
    for (size_t f = 0; f < frames_; ++f) {
      const float* p = in_.positions + (f * n + i) * 3;
      const float* q = in_.positions + (f * n + j) * 3;
      if (!(p[0] == q[0] && p[1] == q[1] && p[2] == q[2])) return false;
    }
    return true;
  };
  // note: vertices are numbered in the order the triangles first use them,
  // which keeps the vertices of nearby triangles near in memory (the
  // collapses visit the mesh in error order, i.e. at random).
  nv_ = 0;
  for (size_t ci = 0; ci < in_.index_count; ++ci) {
    const size_t i = in_.indices[ci];
    if (wedge_vertex_[i] != kNone) continue;
    for (size_t slot = hash(i) & mask;; slot = (slot + 1) & mask) {
      const uint32_t e = table[slot];
      if (e == kNone) {
        table[slot] = static_cast<uint32_t>(i);
        wedge_vertex_[i] = nv_++;
        wedge_first_.push_back(static_cast<uint32_t>(i));
        break;
      }
      if (equal(e, i)) {
        wedge_vertex_[i] = wedge_vertex_[e];
        break;
      }
    }
  }

  pos_.resize(frames_ * nv_);
  for (size_t f = 0; f < frames_; ++f)
    for (uint32_t v = 0; v < nv_; ++v) {
      const float* p = in_.positions + (f * n + wedge_first_[v]) * 3;
      pos_[f * nv_ + v] = {static_cast<float>((p[0] - center_[0]) * scale_),
                           static_cast<float>((p[1] - center_[1]) * scale_),
                           static_cast<float>((p[2] - center_[2]) * scale_)};
    }
  moved_.assign(nv_, 0);
  vremap_.resize(nv_);
  for (uint32_t v = 0; v < nv_; ++v)
    vremap_[v] = v;
  touched_.assign(nv_, 0);
  mark_.assign(nv_, 0);

  if (k_ > 0) attr_.assign(in_.attributes, in_.attributes + n * k_);
  attr_changed_.assign(k_ > 0 ? n : 0, 0);
  wremap_.resize(n);
  for (size_t i = 0; i < n; ++i)
    wremap_[i] = static_cast<uint32_t>(i);
}

void Engine::build_faces() {
  const size_t nf = in_.index_count / 3;
  fv_.resize(nf * 3);
  fw_.resize(nf * 3);
  fsrc_.resize(nf);
  size_t out = 0;
  for (size_t t = 0; t < nf; ++t) {
    const uint32_t* w = in_.indices + t * 3;
    const uint32_t a = wedge_vertex_[w[0]], b = wedge_vertex_[w[1]], c = wedge_vertex_[w[2]];
    if (a == b || b == c || a == c) {
      ++stats_.degenerate_triangles;
      continue;
    }
    fv_[3 * out] = a;
    fv_[3 * out + 1] = b;
    fv_[3 * out + 2] = c;
    fw_[3 * out] = w[0];
    fw_[3 * out + 1] = w[1];
    fw_[3 * out + 2] = w[2];
    fsrc_[out] = static_cast<uint32_t>(t);
    ++out;
  }
  live_ = out;
}

void Engine::build_adjacency() {
  offsets_.assign(nv_ + 1, 0);
  const size_t nc = live_ * 3;
  for (size_t c = 0; c < nc; ++c)
    ++offsets_[fv_[c] + 1];
  for (uint32_t v = 0; v < nv_; ++v)
    offsets_[v + 1] += offsets_[v];
  corners_.resize(nc);
  ring_.resize(nc);
  std::vector<uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (size_t t = 0; t < live_; ++t) {
    const uint32_t a = fv_[3 * t], b = fv_[3 * t + 1], c = fv_[3 * t + 2];
    const uint32_t ia = fill[a]++, ib = fill[b]++, ic = fill[c]++;
    corners_[ia] = static_cast<uint32_t>(3 * t);
    ring_[ia] = {b, c};
    corners_[ib] = static_cast<uint32_t>(3 * t + 1);
    ring_[ib] = {c, a};
    corners_[ic] = static_cast<uint32_t>(3 * t + 2);
    ring_[ic] = {a, b};
  }
}

void Engine::classify() {
  const size_t nc = live_ * 3;
  opposite_.assign(nc, kBorderEdge);
  feature_.assign(nc, 0);
  std::vector<uint8_t>& feature = feature_;
  std::vector<uint8_t> locked(nv_, 0), has_border(nv_, 0), count(nv_, 0);
  fn_.assign(size_t(nv_) * 2, kNone);
  fborder_.assign(nv_, 0);

  auto add_feature = [&](uint32_t v, uint32_t n, bool border) {
    if (count[v] < 2) {
      fn_[2 * v + count[v]] = n;
      if (border) fborder_[v] |= uint8_t(1u << count[v]);
    }
    if (count[v] < 255) ++count[v];
  };

  // Opposite half-edges, found around each vertex: the half-edge a -> b of
  // the corner at a has its opposite b -> a in a face of a whose previous
  // vertex is b.
  for (uint32_t a = 0; a < nv_; ++a) {
    const uint32_t begin = offsets_[a], end = offsets_[a + 1];
    if (end - begin > kMaxValence) {
      // note: the search below is quadratic in the valence; a hub of a
      // pathological fan (tens of thousands of triangles on one vertex)
      // would take minutes. Such a vertex and its ring never move: their
      // edges are marked non-manifold, which locks both ends.
      for (uint32_t i = begin; i < end; ++i) {
        opposite_[corners_[i]] = kNonManifold;
        locked[ring_[i].next] = locked[ring_[i].prev] = 1;
      }
      locked[a] = 1;
      continue;
    }
    for (uint32_t i = begin; i < end; ++i) {
      const uint32_t c = corners_[i], b = ring_[i].next;
      uint32_t n_opp = 0, opp = kNone, n_same = 0;
      for (uint32_t j = begin; j < end; ++j) {
        n_same += ring_[j].next == b;
        if (ring_[j].prev == b) {
          ++n_opp;
          opp = prev_corner(corners_[j]);
        }
      }
      if (n_same == 1 && n_opp == 1) {
        opposite_[c] = opp;
        const uint32_t f = c / 3, g = opp / 3;
        bool smooth = false;
        if (in_.face_smoothing) {
          const uint32_t mf = in_.face_smoothing[fsrc_[f]], mg = in_.face_smoothing[fsrc_[g]];
          // note: an edge between two flat (mask 0) faces is geometry, not a
          // shading border: a flat face's normal follows its plane, and the
          // faces a collapse leaves are flat-shaded too, so what the edge
          // shows is its dihedral angle, which the plane quadrics already
          // weigh. Only a border between faces that smooth apart (masks
          // sharing no bit, at least one of them smooth) keeps its shading
          // only if it stays where it is. Without this, a faceted asset
          // (every mask 0) would have every vertex locked.
          smooth = (mf & mg) == 0 && (mf != 0 || mg != 0);
        }
        const bool region = in_.face_region && in_.face_region[fsrc_[f]] != in_.face_region[fsrc_[g]];
        // note: wedges compare by index; the caller gives one index per
        // distinct attribute set at a position (the filter does), or else a
        // split without a value change is kept as a seam, which is safe.
        const bool seam = fw_[c] != fw_[next_corner(opp)] || fw_[next_corner(c)] != fw_[opp];
        const bool feat = smooth || region || seam;
        if (c < opp) {
          stats_.smoothing_edges += smooth;
          stats_.region_edges += region;
          stats_.seam_edges += seam;
        }
        feature[c] = feat;
        if (feat) add_feature(a, b, false);
      } else if (n_same == 1 && n_opp == 0) {
        opposite_[c] = kBorderEdge;
        feature[c] = 1;
        ++stats_.border_edges;
        add_feature(a, b, true);
        add_feature(b, a, true);
        has_border[a] = has_border[b] = 1;
      } else {
        opposite_[c] = kNonManifold;
        locked[a] = locked[b] = 1;
        ++stats_.non_manifold_edges;
      }
    }
  }

  // One fan per vertex: walk around it across manifold edges.
  for (uint32_t v = 0; v < nv_; ++v) {
    const uint32_t deg = offsets_[v + 1] - offsets_[v];
    if (deg == 0 || locked[v]) continue;
    const uint32_t start = corners_[offsets_[v]];
    uint32_t visited = 1;
    bool closed = false;
    for (uint32_t c = start;;) {
      const uint32_t o = opposite_[c]; // edge v -> next
      if (o >= kNonManifold) break;
      c = next_corner(o); // the corner at v in the neighbouring face
      if (c == start) {
        closed = true;
        break;
      }
      if (++visited > deg) break;
    }
    if (!closed) {
      for (uint32_t c = start;;) {
        const uint32_t o = opposite_[prev_corner(c)]; // edge prev -> v
        if (o >= kNonManifold) break;
        c = o; // the half-edge v -> prev in the neighbouring face starts at v
        if (c == start || ++visited > deg) break;
      }
    }
    if (visited != deg) locked[v] = 1;
  }

  kind_.assign(nv_, kInterior);
  vwedge_.assign(nv_, kNone);
  for (size_t c = 0; c < nc; ++c)
    vwedge_[fv_[c]] = fw_[c];
  for (uint32_t v = 0; v < nv_; ++v) {
    Kind k = count[v] == 0 ? kInterior : (count[v] == 2 ? kFeature : kLocked);
    if (locked[v] || (opt_.lock_borders && has_border[v])) k = kLocked;
    kind_[v] = k;
    if (offsets_[v + 1] == offsets_[v]) continue;
    if (k == kInterior) ++stats_.interior_vertices;
    if (k == kFeature) ++stats_.feature_vertices;
    if (k == kLocked) ++stats_.locked_vertices;
  }
  stats_.topological_vertices = nv_;
}

void Engine::build_quadrics() {
  quad_.assign(frames_ * nv_, Quadric{});
  const size_t nf = live_;
  for (size_t f = 0; f < frames_; ++f) {
    for (size_t t = 0; t < nf; ++t) {
      const uint32_t a = fv_[3 * t], b = fv_[3 * t + 1], c = fv_[3 * t + 2];
      const P3 &pa = pos(f, a), &pb = pos(f, b), &pc = pos(f, c);
      const double e1[3] = {double(pb.x) - pa.x, double(pb.y) - pa.y, double(pb.z) - pa.z};
      const double e2[3] = {double(pc.x) - pa.x, double(pc.y) - pa.y, double(pc.z) - pa.z};
      double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                     e1[0] * e2[1] - e1[1] * e2[0]};
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (!(len > 0)) continue;
      for (double& x : n)
        x /= len;
      const double d = -(n[0] * pa.x + n[1] * pa.y + n[2] * pa.z);
      const Quadric q = quadric_plane(n[0], n[1], n[2], d, 0.5 * len);
      quadric_add(quad(f, a), q);
      quadric_add(quad(f, b), q);
      quadric_add(quad(f, c), q);
    }
  }
  // Constraint planes along feature edges (through the edge, perpendicular to
  // its triangle), so that a feature line keeps its shape where it is
  // straight and collapses that would bend it cost what they move.
  constexpr double kBorderWeight = 4.0, kFeatureWeight = 1.0;
  for (size_t f = 0; f < frames_; ++f) {
    for (size_t c = 0; c < 3 * nf; ++c) {
      if (!feature_[c]) continue;
      const uint32_t a = fv_[c], b = fv_[next_corner(static_cast<uint32_t>(c))],
                     o = fv_[prev_corner(static_cast<uint32_t>(c))];
      const P3 &pa = pos(f, a), &pb = pos(f, b), &po = pos(f, o);
      const double e[3] = {double(pb.x) - pa.x, double(pb.y) - pa.y, double(pb.z) - pa.z};
      const double g[3] = {double(po.x) - pa.x, double(po.y) - pa.y, double(po.z) - pa.z};
      const double n[3] = {e[1] * g[2] - e[2] * g[1], e[2] * g[0] - e[0] * g[2], e[0] * g[1] - e[1] * g[0]};
      // perpendicular to e within the face: n x e
      double q[3] = {n[1] * e[2] - n[2] * e[1], n[2] * e[0] - n[0] * e[2], n[0] * e[1] - n[1] * e[0]};
      const double ql = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
      if (!(ql > 0)) continue;
      for (double& x : q)
        x /= ql;
      const double len2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
      const double w = len2 * (opposite_[c] == kBorderEdge ? kBorderWeight : kFeatureWeight);
      const Quadric qq = quadric_plane(q[0], q[1], q[2], -(q[0] * pa.x + q[1] * pa.y + q[2] * pa.z), w);
      quadric_add(quad(f, a), qq);
      quadric_add(quad(f, b), qq);
    }
  }
  feature_.clear();
  feature_.shrink_to_fit();
  if (k_ == 0) return;

  // Attribute quadrics (frame 0), per wedge.
  wquad_.assign(in_.vertex_count, AttributeQuadric{});
  for (size_t t = 0; t < nf; ++t) {
    const uint32_t* v = &fv_[3 * t];
    const uint32_t* w = &fw_[3 * t];
    const P3 &p0 = pos(0, v[0]), &p1 = pos(0, v[1]), &p2 = pos(0, v[2]);
    const double e1[3] = {double(p1.x) - p0.x, double(p1.y) - p0.y, double(p1.z) - p0.z};
    const double e2[3] = {double(p2.x) - p0.x, double(p2.y) - p0.y, double(p2.z) - p0.z};
    const double d00 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
    const double d01 = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
    const double d11 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
    const double denom = d00 * d11 - d01 * d01;
    if (!(denom > 0)) continue;
    const double area = 0.5 * std::sqrt(denom);
    // gradient of the barycentric interpolation: g = ga * (s1 - s0) + gb * (s2 - s0)
    double ga[3], gb[3];
    for (int i = 0; i < 3; ++i) {
      ga[i] = (d11 * e1[i] - d01 * e2[i]) / denom;
      gb[i] = (d00 * e2[i] - d01 * e1[i]) / denom;
    }
    AttributeQuadric aq;
    aq.alpha = area;
    for (size_t j = 0; j < k_; ++j) {
      const double s0 = attr_[w[0] * k_ + j], s1 = attr_[w[1] * k_ + j], s2 = attr_[w[2] * k_ + j];
      const double g[3] = {ga[0] * (s1 - s0) + gb[0] * (s2 - s0), ga[1] * (s1 - s0) + gb[1] * (s2 - s0),
                           ga[2] * (s1 - s0) + gb[2] * (s2 - s0)};
      const double d = s0 - (g[0] * p0.x + g[1] * p0.y + g[2] * p0.z);
      const double ww = area * weights2_[j];
      Quadric q;
      q.a00 = ww * g[0] * g[0];
      q.a11 = ww * g[1] * g[1];
      q.a22 = ww * g[2] * g[2];
      q.a01 = ww * g[0] * g[1];
      q.a02 = ww * g[0] * g[2];
      q.a12 = ww * g[1] * g[2];
      q.b0 = ww * g[0] * d;
      q.b1 = ww * g[1] * d;
      q.b2 = ww * g[2] * d;
      q.c = ww * d * d;
      quadric_add(aq.q, q);
      aq.g[4 * j + 0] = area * g[0];
      aq.g[4 * j + 1] = area * g[1];
      aq.g[4 * j + 2] = area * g[2];
      aq.g[4 * j + 3] = area * d;
    }
    for (int i = 0; i < 3; ++i)
      attribute_add(wquad_[w[i]], aq, k_);
  }
}

// ---- ranking ------------------------------------------------------------------------

/// The wedges on each side of the edge v -> t (live faces containing both),
/// from v's corners; false when the sides' wedges are inconsistent (one
/// wedge at v facing two at t: the collapse would open a seam) or the edge
/// has more than two triangles.
bool Engine::side_pairs(uint32_t v, uint32_t t, SidePairs& s) const {
  s.count = 0;
  s.faces = 0;
  for (uint32_t i = offsets_[v]; i < offsets_[v + 1]; ++i) {
    const uint32_t vn = rv(ring_[i].next), vp = rv(ring_[i].prev);
    if (vn == vp) continue; // dead in this pass
    if (vn != t && vp != t) continue;
    const uint32_t c = corners_[i];
    const uint32_t ct = vn == t ? next_corner(c) : prev_corner(c);
    if (++s.faces > 2) return false;
    const uint32_t from = fw_[c], to = fw_[ct];
    bool found = false;
    for (int k = 0; k < s.count; ++k)
      if (s.from[k] == from) {
        if (s.to[k] != to) return false;
        found = true;
      }
    if (!found) {
      s.from[s.count] = from;
      s.to[s.count] = to;
      ++s.count;
    }
  }
  return s.faces > 0;
}

bool Engine::evaluate_move(uint32_t v, uint32_t t, const SidePairs& s, Cost& cost) const {
  Cost e;
  for (size_t f = 0; f < frames_; ++f) {
    const Quadric q = quadric_sum(quad(f, v), quad(f, t));
    const P3& p = pos(f, t);
    const double qe = std::max(quadric_eval(q, p.x, p.y, p.z), 0.0);
    e.rank += rank_of(qe, q.w);
    e.normalized += q.w > 0 ? qe / q.w : 0.0;
  }
  if (k_ > 0) {
    const P3& p = pos(0, t);
    const double w = quad(0, v).w + quad(0, t).w;
    double ea = 0;
    for (int i = 0; i < s.count; ++i) {
      AttributeQuadric a = wquad_[s.from[i]];
      attribute_add(a, wquad_[s.to[i]], k_);
      double r = quadric_eval(a.q, p.x, p.y, p.z);
      const float* val = &attr_[size_t(s.to[i]) * k_];
      for (size_t j = 0; j < k_; ++j) {
        const double* g = &a.g[4 * j];
        const double sj = val[j];
        r += weights2_[j] * (a.alpha * sj * sj - 2.0 * sj * (g[0] * p.x + g[1] * p.y + g[2] * p.z + g[3]));
      }
      ea += std::max(r, 0.0);
    }
    e.rank += rank_of(ea, w);
    e.normalized += w > 0 ? ea / w : 0.0;
  }
  e.normalized /= double(frames_);
  cost = e;
  return true;
}

/// Optimal placement of the merge of interior v0 and v1 (wedges w0, w1):
/// fills p (3 per frame) and returns the squared relative error.
namespace {
/// The best position for the quadric q on the edge a-b: its regularised
/// minimiser when that lies near the edge, else the best of the endpoints
/// and the midpoint. Returns q there.
inline double place(const Quadric& q, const P3& a, const P3& b, double* out) {
  const double m[3] = {0.5 * (double(a.x) + b.x), 0.5 * (double(a.y) + b.y), 0.5 * (double(a.z) + b.z)};
  if (quadric_minimize(q, m, out)) {
    // Keep the optimum only near the edge: beyond, the quadric is
    // extrapolating (a nearly flat region) and endpoints are safer.
    const double ex = double(b.x) - a.x, ey = double(b.y) - a.y, ez = double(b.z) - a.z;
    const double dx = out[0] - m[0], dy = out[1] - m[1], dz = out[2] - m[2];
    if (dx * dx + dy * dy + dz * dz <= 4.0 * (ex * ex + ey * ey + ez * ez))
      return quadric_eval(q, out[0], out[1], out[2]);
  }
  double best = quadric_eval(q, m[0], m[1], m[2]);
  out[0] = m[0];
  out[1] = m[1];
  out[2] = m[2];
  const double ea = quadric_eval(q, a.x, a.y, a.z);
  if (ea < best) {
    best = ea;
    out[0] = a.x;
    out[1] = a.y;
    out[2] = a.z;
  }
  const double eb = quadric_eval(q, b.x, b.y, b.z);
  if (eb < best) {
    best = eb;
    out[0] = b.x;
    out[1] = b.y;
    out[2] = b.z;
  }
  return best;
}
} // namespace

Cost Engine::evaluate_merge(uint32_t v0, uint32_t v1, uint32_t w0, uint32_t w1, double* p) const {
  Cost e;
  for (size_t f = 0; f < frames_; ++f) {
    const Quadric g = quadric_sum(quad(f, v0), quad(f, v1));
    double best;
    if (f == 0 && k_ > 0) {
      Quadric q = g;
      AttributeQuadric at = wquad_[w0];
      attribute_add(at, wquad_[w1], k_);
      quadric_add(q, at.q);
      if (at.alpha > 0) {
        // eliminate the attributes: q -= sum_j w_j^2 (G_j.p + D_j)^2 / alpha
        const double ia = 1.0 / at.alpha;
        for (size_t j = 0; j < k_; ++j) {
          const double* G = &at.g[4 * j];
          const double s = weights2_[j] * ia;
          q.a00 -= s * G[0] * G[0];
          q.a11 -= s * G[1] * G[1];
          q.a22 -= s * G[2] * G[2];
          q.a01 -= s * G[0] * G[1];
          q.a02 -= s * G[0] * G[2];
          q.a12 -= s * G[1] * G[2];
          q.b0 -= s * G[0] * G[3];
          q.b1 -= s * G[1] * G[3];
          q.b2 -= s * G[2] * G[3];
          q.c -= s * G[3] * G[3];
        }
      }
      best = place(q, pos(f, v0), pos(f, v1), p + 3 * f);
    } else {
      best = place(g, pos(f, v0), pos(f, v1), p + 3 * f);
    }
    best = std::max(best, 0.0);
    e.rank += rank_of(best, g.w);
    e.normalized += g.w > 0 ? best / g.w : 0.0;
  }
  e.normalized /= double(frames_);
  return e;
}

bool Engine::evaluate_corner(uint32_t c, Collapse& out) {
  const uint32_t a = fv_[c], b = fv_[next_corner(c)];
  const uint8_t ka = kind_[a], kb = kind_[b];
  if (ka == kLocked && kb == kLocked) return false;
  if (ka == kInterior && kb == kInterior) {
    if (a > b) return false;
    Cost e;
    double* p = pscratch_.data();
    if (frames_ == 1 && k_ == 0) {
      // the common case, inlined
      const Quadric g = quadric_sum(quad_[a], quad_[b]);
      const double q = std::max(place(g, pos_[a], pos_[b], p), 0.0);
      e.rank = rank_of(q, g.w);
      e.normalized = g.w > 0 ? q / g.w : 0.0;
    } else {
      e = evaluate_merge(a, b, fw_[c], fw_[next_corner(c)], p);
    }
    out = {a, b, float(e.rank), float(e.normalized), kMerge, {float(p[0]), float(p[1]), float(p[2])}};
    return true;
  }
  if (ka == kInterior || kb == kInterior) {
    if (a > b) return false; // both half-edges exist: an interior vertex has no border edge
    const uint32_t v = ka == kInterior ? a : b, t = ka == kInterior ? b : a;
    // note: an interior vertex has one wedge, and the edge is no seam, so
    // the target's wedge is the same in both triangles of the edge.
    SidePairs sp;
    sp.count = 1;
    sp.from[0] = vwedge_[v];
    sp.to[0] = ka == kInterior ? fw_[next_corner(c)] : fw_[c];
    Cost e;
    evaluate_move(v, t, sp, e);
    out = {v, t, float(e.rank), float(e.normalized), kMove, {0, 0, 0}};
    return true;
  }
  // Both on feature lines or locked: only along a feature edge.
  int slot = -1;
  bool border = false;
  if (ka == kFeature) {
    if (fn_[2 * a] == b)
      slot = 0;
    else if (fn_[2 * a + 1] == b)
      slot = 1;
    if (slot >= 0) border = (fborder_[a] >> slot) & 1;
  } else {
    if (fn_[2 * b] == a)
      slot = 0;
    else if (fn_[2 * b + 1] == a)
      slot = 1;
    if (slot >= 0) border = (fborder_[b] >> slot) & 1;
  }
  if (slot < 0) return false;
  if (!border && a > b) return false;
  Cost best;
  uint32_t bv = kNone, bt = kNone;
  for (int dir = 0; dir < 2; ++dir) {
    const uint32_t v = dir == 0 ? a : b, t = dir == 0 ? b : a;
    if (kind_[v] != kFeature) continue;
    SidePairs sp;
    if (!side_pairs(v, t, sp)) continue;
    Cost e;
    evaluate_move(v, t, sp, e);
    if (bv == kNone || e.rank < best.rank) {
      best = e;
      bv = v;
      bt = t;
    }
  }
  if (bv == kNone) return false;
  out = {bv, bt, float(best.rank), float(best.normalized), kMove, {0, 0, 0}};
  return true;
}

void Engine::rank(std::vector<Collapse>& out) {
  const size_t nc = live_ * 3;
  if (out.size() < nc) out.resize(nc);
  size_t count = 0;
  // note: caching each corner's candidate across passes (valid while
  // neither end is touched) was measured slower: rank is bound by memory
  // traffic, not by the quadric arithmetic, and the cache only adds to it.
  for (size_t i = 0; i < nc; ++i) {
    // note: the corners' vertices are near each other in memory but their
    // quadrics (88 bytes each) are not all cached; fetch those a few faces ahead.
    if (i + 16 < nc) {
      const uint32_t v = fv_[i + 16];
      __builtin_prefetch(&quad_[v]);
      __builtin_prefetch(reinterpret_cast<const char*>(&quad_[v]) + 64);
    }
    if (evaluate_corner(static_cast<uint32_t>(i), out[count])) ++count;
  }
  collapse_count_ = count;
}

// ---- collapsing --------------------------------------------------------------------

namespace {
/// Whether the triangle (m, x, y) keeps its orientation and a non-zero area
/// when m moves to p.
inline bool keeps_orientation(const P3& m, const P3& x, const P3& y, const double* p) {
  const double ex[3] = {double(x.x) - m.x, double(x.y) - m.y, double(x.z) - m.z};
  const double ey[3] = {double(y.x) - m.x, double(y.y) - m.y, double(y.z) - m.z};
  const double n0[3] = {ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2],
                        ex[0] * ey[1] - ex[1] * ey[0]};
  const double fx[3] = {double(x.x) - p[0], double(x.y) - p[1], double(x.z) - p[2]};
  const double fy[3] = {double(y.x) - p[0], double(y.y) - p[1], double(y.z) - p[2]};
  const double n1[3] = {fx[1] * fy[2] - fx[2] * fy[1], fx[2] * fy[0] - fx[0] * fy[2],
                        fx[0] * fy[1] - fx[1] * fy[0]};
  const double d = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
  const double l0 = n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2];
  const double l1 = n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2];
  const double exy[3] = {double(y.x) - x.x, double(y.y) - x.y, double(y.z) - x.z};
  const double base2 = exy[0] * exy[0] + exy[1] * exy[1] + exy[2] * exy[2];
  // note: a new triangle thinner than 1e-6 of its base is as good as
  // degenerate (and would be after rounding to float).
  if (!(l1 > 1e-12 * base2 * base2)) return false;
  return d > 0 && d * d > 0.04 * l0 * l1; // the angle between the normals below acos(0.2) = 78 degrees
}
} // namespace

bool Engine::check_collapse(const Collapse& c, const double* p, SidePairs& sides) {
  const uint32_t v0 = c.v0, v1 = c.v1;
  sides.count = 0;
  if (c.mode == kMerge) {
    sides.count = 1;
    sides.from[0] = vwedge_[v0];
    sides.to[0] = vwedge_[v1];
  }
  // A feature line u - v0 - v1 becomes u - v1. Where u and v1 are already
  // joined by a feature edge, the line is a loop of three edges (the
  // outline of a UV island, a hole): one more collapse would close it and
  // the island would vanish, so the loop stays a triangle.
  uint32_t line_other = kNone;
  if (c.mode == kMove && kind_[v0] == kFeature) {
    line_other = fn_[2 * v0] == v1 ? fn_[2 * v0 + 1] : fn_[2 * v0];
    if (line_other == v1) return false;
    if (line_other != kNone && kind_[v1] == kFeature &&
        (fn_[2 * v1] == line_other || fn_[2 * v1 + 1] == line_other))
      return false;
  }
  // The live faces around both ends, after this pass's remap; the faces on
  // the edge give the third vertices.
  uint32_t third[2];
  int thirds = 0;
  fan0_.clear();
  fan1_.clear();
  for (uint32_t i = offsets_[v0]; i < offsets_[v0 + 1]; ++i) {
    const uint32_t x = rv(ring_[i].next), y = rv(ring_[i].prev);
    if (x == y) continue;
    if (x == v1 || y == v1) {
      if (thirds == 2) return false;
      third[thirds++] = x == v1 ? y : x;
      if (c.mode == kMove) {
        // the wedges on this side: v0's moves onto v1's
        const uint32_t k = corners_[i];
        const uint32_t from = fw_[k], to = fw_[x == v1 ? next_corner(k) : prev_corner(k)];
        bool found = false;
        for (int j = 0; j < sides.count; ++j)
          if (sides.from[j] == from) {
            if (sides.to[j] != to) return false; // one wedge facing two: would open a seam
            found = true;
          }
        if (!found) {
          sides.from[sides.count] = from;
          sides.to[sides.count] = to;
          ++sides.count;
        }
      }
      continue;
    }
    fan0_.push_back({x, y});
  }
  if (thirds == 0) return false;
  // note: with v1 or u locked (a junction) the edge u - v1 is not known to be
  // a feature edge; when it is an edge of the collapsed faces, be safe.
  if (line_other != kNone && (kind_[v1] != kFeature || kind_[line_other] != kFeature))
    for (int i = 0; i < thirds; ++i)
      if (third[i] == line_other) return false;
  sides.faces = static_cast<uint32_t>(thirds);
  for (uint32_t i = offsets_[v1]; i < offsets_[v1 + 1]; ++i) {
    const uint32_t x = rv(ring_[i].next), y = rv(ring_[i].prev);
    if (x == y || x == v0 || y == v0) continue;
    fan1_.push_back({x, y});
  }
  // A component of the edge's triangles alone would vanish; a closed
  // tetrahedron would fold onto two back-to-back triangles.
  if (fan0_.empty() && fan1_.empty()) return false;
  if (thirds == 2 && fan0_.size() == 1 && fan1_.size() == 1) return false;
  // Link condition: the common neighbours of v0 and v1 are exactly the
  // third vertices.
  const uint32_t s = ++stamp_;
  for (const Fan& e : fan0_) {
    mark_[e.x] = s;
    mark_[e.y] = s;
  }
  for (int i = 0; i < thirds; ++i)
    mark_[third[i]] = 0;
  for (const Fan& e : fan1_)
    if (mark_[e.x] == s || mark_[e.y] == s) return false;

  // No triangle flips or degenerates, in any frame.
  for (size_t f = 0; f < frames_; ++f) {
    const double* pf = p + 3 * f;
    const P3& p0 = pos(f, v0);
    for (const Fan& e : fan0_)
      if (!keeps_orientation(p0, pos(f, e.x), pos(f, e.y), pf)) return false;
    if (c.mode == kMerge) {
      const P3& p1 = pos(f, v1);
      for (const Fan& e : fan1_)
        if (!keeps_orientation(p1, pos(f, e.x), pos(f, e.y), pf)) return false;
    }
  }
  return true;
}

void Engine::apply(const Collapse& c, const double* p, const SidePairs& s) {
  const uint32_t v0 = c.v0, v1 = c.v1;
  vremap_[v0] = v1;
  touched_[v0] = touched_[v1] = 1;
  touched_list_.push_back(v0);
  touched_list_.push_back(v1);
  for (size_t f = 0; f < frames_; ++f)
    quadric_add(quad(f, v1), quad(f, v0));
  if (c.mode == kMerge) {
    for (size_t f = 0; f < frames_; ++f)
      pos(f, v1) = {static_cast<float>(p[3 * f]), static_cast<float>(p[3 * f + 1]),
                    static_cast<float>(p[3 * f + 2])};
    moved_[v1] = 1;
  }
  for (int i = 0; i < s.count; ++i) {
    const uint32_t from = s.from[i], to = s.to[i];
    if (from == to) continue;
    wremap_[from] = to;
    wtouched_list_.push_back(from);
    if (k_ > 0) attribute_add(wquad_[to], wquad_[from], k_);
  }
  if (c.mode == kMerge && k_ > 0) {
    // The merged wedge takes the attributes that are best at the new position.
    const uint32_t w = s.to[0];
    const AttributeQuadric& a = wquad_[w];
    if (a.alpha > 0) {
      for (size_t j = 0; j < k_; ++j) {
        const double* g = &a.g[4 * j];
        attr_[size_t(w) * k_ + j] =
            static_cast<float>((g[0] * p[0] + g[1] * p[1] + g[2] * p[2] + g[3]) / a.alpha);
      }
      attr_changed_[w] = 1;
    }
  }
  if (c.mode == kMove && kind_[v0] == kFeature) {
    // The feature line v0 had now runs through v1: u - v0 - v1 becomes u - v1.
    const int slot = fn_[2 * v0] == v1 ? 0 : 1;
    const uint32_t u = fn_[2 * v0 + (1 - slot)];
    const uint8_t u_border = (fborder_[v0] >> (1 - slot)) & 1;
    if (u != kNone && kind_[u] == kFeature) {
      if (fn_[2 * u] == v0)
        fn_[2 * u] = v1;
      else if (fn_[2 * u + 1] == v0)
        fn_[2 * u + 1] = v1;
    }
    if (kind_[v1] == kFeature) {
      const int ts = fn_[2 * v1] == v0 ? 0 : 1;
      fn_[2 * v1 + ts] = u;
      fborder_[v1] = static_cast<uint8_t>((fborder_[v1] & ~(1u << ts)) | (u_border << ts));
    }
  }
  removed_in_pass_ += s.faces;
  ++stats_.collapses;
}

bool Engine::pass(size_t target) {
  build_adjacency();
  rank(collapses_);
  if (collapse_count_ == 0) return false;
  sort_by_error(collapses_.data(), collapse_count_, order_, sort_tmp_);

  const size_t goal = live_ - target;
  size_t edge_goal = goal / 2;
  const double limit = opt_.max_error >= 1.0 ? 1e300 : opt_.max_error * opt_.max_error;
  removed_in_pass_ = 0;
  over_limit_ = 0;
  const size_t nc = collapse_count_;
  std::vector<double> pbuf(3 * frames_);
  SidePairs sides;
  for (size_t i = 0; i < nc; ++i) {
    // note: the candidates come in error order, i.e. from all over the
    // mesh, so every one misses the caches; a three-stage software pipeline
    // prefetches the record, then its vertices' adjacency offsets, then the
    // adjacency and quadrics, far enough ahead to hide the latency.
    if (i + 24 < nc) __builtin_prefetch(&collapses_[order_[i + 24]]);
    if (i + 12 < nc) {
      const Collapse& a = collapses_[order_[i + 12]];
      __builtin_prefetch(&offsets_[a.v0]);
      __builtin_prefetch(&offsets_[a.v1]);
      __builtin_prefetch(&touched_[a.v0]);
      __builtin_prefetch(&touched_[a.v1]);
    }
    if (i + 6 < nc) {
      const Collapse& a = collapses_[order_[i + 6]];
      __builtin_prefetch(&ring_[offsets_[a.v0]]);
      __builtin_prefetch(&ring_[offsets_[a.v1]]);
      __builtin_prefetch(&quad_[a.v0]);
      __builtin_prefetch(reinterpret_cast<const char*>(&quad_[a.v0]) + 64);
      __builtin_prefetch(&quad_[a.v1]);
      __builtin_prefetch(reinterpret_cast<const char*>(&quad_[a.v1]) + 64);
      __builtin_prefetch(&pos_[a.v0]);
      __builtin_prefetch(&pos_[a.v1]);
    }
    const Collapse& c = collapses_[order_[i]];
    // note: candidates come in rank order, not in `limit` order, so one
    // over the limit does not end the pass.
    if (c.limit > limit) {
      ++over_limit_;
      continue;
    }
    if (removed_in_pass_ >= goal) break;
    // note: the error of the collapse at the goal's rank, with a margin, as
    // meshoptimizer does: many collapses are skipped because a neighbour
    // moved, and passes that go far beyond it spend the error budget badly.
    const double error_goal = edge_goal < nc ? 1.5 * collapses_[order_[edge_goal]].error : 1e300;
    if (c.error > error_goal && c.error > rank_max_ && removed_in_pass_ > goal / 6) break;
    if (touched_[c.v0] | touched_[c.v1]) continue;
    double* p = pbuf.data();
    if (c.mode == kMerge && frames_ == 1) {
      p[0] = c.p[0];
      p[1] = c.p[1];
      p[2] = c.p[2];
    } else if (c.mode == kMerge) {
      evaluate_merge(c.v0, c.v1, vwedge_[c.v0], vwedge_[c.v1], p);
    } else {
      for (size_t f = 0; f < frames_; ++f) {
        const P3& t = pos(f, c.v1);
        p[3 * f] = t.x;
        p[3 * f + 1] = t.y;
        p[3 * f + 2] = t.z;
      }
    }
    // A merge whose best place is one of its ends is a move onto that end:
    // that vertex then keeps its position, UVs and per-vertex data bit for
    // bit (a merge recomputes the UVs and keeps v1's wedge).
    Collapse cc = c;
    if (c.mode == kMerge) {
      bool at0 = true, at1 = true;
      for (size_t f = 0; f < frames_; ++f) {
        const P3 &a = pos(f, c.v0), &b = pos(f, c.v1);
        const double* pf = p + 3 * f;
        at0 = at0 && pf[0] == a.x && pf[1] == a.y && pf[2] == a.z;
        at1 = at1 && pf[0] == b.x && pf[1] == b.y && pf[2] == b.z;
      }
      if (at1 || at0) cc.mode = kMove;
      if (!at1 && at0) std::swap(cc.v0, cc.v1);
    }
    if (!check_collapse(cc, p, sides)) {
      ++edge_goal;
      continue;
    }
    apply(cc, p, sides);
    result_error_ = std::max(result_error_, double(cc.limit));
    rank_max_ = std::max(rank_max_, double(cc.error));
    geometric_error_ = std::max(geometric_error_, geometric_error(cc, p));
  }
  finish_pass();
  return removed_in_pass_ > 0;
}

/// The plane quadrics' part of a collapse's normalized error at its new
/// position p (averaged over the frames, as Cost::normalized is); called
/// after apply(), which added v0's quadrics to v1's. At most the collapse's
/// `limit` (its float rounding aside, hence the clamp).
double Engine::geometric_error(const Collapse& c, const double* p) const {
  double e = 0;
  for (size_t f = 0; f < frames_; ++f) {
    const Quadric& q = quad(f, c.v1);
    const double qe = quadric_eval(q, p[3 * f], p[3 * f + 1], p[3 * f + 2]);
    e += q.w > 0 ? std::max(qe, 0.0) / q.w : 0.0;
  }
  return std::min(e / double(frames_), double(c.limit));
}

void Engine::finish_pass() {
  size_t out = 0;
  for (size_t t = 0; t < live_; ++t) {
    const uint32_t a = vremap_[fv_[3 * t]], b = vremap_[fv_[3 * t + 1]], c = vremap_[fv_[3 * t + 2]];
    if (a == b || b == c || a == c) continue;
    fv_[3 * out] = a;
    fv_[3 * out + 1] = b;
    fv_[3 * out + 2] = c;
    fw_[3 * out] = wremap_[fw_[3 * t]];
    fw_[3 * out + 1] = wremap_[fw_[3 * t + 1]];
    fw_[3 * out + 2] = wremap_[fw_[3 * t + 2]];
    fsrc_[out] = fsrc_[t];
    ++out;
  }
  live_ = out;
  for (uint32_t v : touched_list_) {
    touched_[v] = 0;
    vremap_[v] = v;
  }
  for (uint32_t w : wtouched_list_)
    wremap_[w] = w;
  touched_list_.clear();
  wtouched_list_.clear();
  ++stats_.passes;
}

void Engine::make_result(CoreResult& r) {
  const size_t n = in_.vertex_count;
  std::vector<uint32_t> out_index(n, kNone);
  r.indices.resize(live_ * 3);
  r.face_source.assign(fsrc_.begin(), fsrc_.begin() + live_);
  for (size_t c = 0; c < live_ * 3; ++c) {
    const uint32_t w = fw_[c];
    if (out_index[w] == kNone) {
      out_index[w] = static_cast<uint32_t>(r.vertex_source.size());
      r.vertex_source.push_back(w);
    }
    r.indices[c] = out_index[w];
  }
  const size_t m = r.vertex_source.size();
  r.vertex_count = m;
  r.positions.resize(frames_ * m * 3);
  for (size_t f = 0; f < frames_; ++f)
    for (size_t i = 0; i < m; ++i) {
      const uint32_t w = r.vertex_source[i];
      const uint32_t v = wedge_vertex_[w];
      float* o = &r.positions[(f * m + i) * 3];
      if (!moved_[v]) {
        const float* src = in_.positions + (f * n + w) * 3;
        o[0] = src[0];
        o[1] = src[1];
        o[2] = src[2];
      } else {
        const P3& p = pos(f, v);
        o[0] = static_cast<float>(p.x * diagonal_ + center_[0]);
        o[1] = static_cast<float>(p.y * diagonal_ + center_[1]);
        o[2] = static_cast<float>(p.z * diagonal_ + center_[2]);
      }
    }
  r.attributes.resize(m * k_);
  for (size_t i = 0; i < m; ++i) {
    const uint32_t w = r.vertex_source[i];
    const float* src =
        attr_changed_.empty() || !attr_changed_[w] ? in_.attributes + size_t(w) * k_ : &attr_[size_t(w) * k_];
    for (size_t j = 0; j < k_; ++j)
      r.attributes[i * k_ + j] = src[j];
  }
}

CoreResult Engine::run() {
  CoreResult r;
  frames_ = std::max<size_t>(1, in_.frame_count);
  k_ = std::min(in_.attribute_count, kMaxAttributes);
  for (size_t j = 0; j < k_; ++j) {
    const double w = opt_.attribute_weights ? opt_.attribute_weights[j] : 1.0;
    weights2_[j] = w * w;
  }
  build_vertices();
  build_faces();
  build_adjacency();
  classify();
  pscratch_.resize(3 * frames_);
  build_quadrics();
  opposite_.clear();
  opposite_.shrink_to_fit();

  const size_t start = live_;
  const size_t target = opt_.target_triangles;
  while (live_ > target) {
    if (opt_.progress &&
        !opt_.progress(opt_.progress_context,
                       start > target ? double(start - live_) / double(start - target) : 1.0)) {
      r.cancelled = true;
      break;
    }
    if (!pass(target)) break;
  }
  make_result(r);
  // note: the last pass found nothing to do, or stopped short, while
  // candidates waited beyond max_error: the limit, not the locks, decided.
  stats_.error_limited = live_ > target && over_limit_ > 0;
  r.error = std::sqrt(result_error_);
  r.geometric_error = std::sqrt(geometric_error_);
  r.diagonal = diagonal_;
  r.stats = stats_;
  return r;
}

} // namespace

CoreResult simplify_mesh(const CoreMesh& mesh, const CoreOptions& options) {
  Engine engine(mesh, options);
  return engine.run();
}

} // namespace aam::filters::simplify_core
