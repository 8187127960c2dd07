// normals — per-corner normals from smoothing groups (contract in normals.h).
//
// Why the algorithm is what it is:
// - AAM files come from 3ds Max, whose smoothing groups are a 32-bit mask per
//   face: at a vertex, a face is averaged with the faces whose masks share a
//   bit with its own, and with no others. The rule is not transitive (a face
//   with mask 1 beside faces 1|2 and 2 averages itself and the 1|2 face,
//   never the 2 face), so the faces around a vertex do not fall into
//   disjoint smoothing sets, and a union-find over shared bits would be
//   wrong. What the rule does give: the set a face averages at a vertex
//   depends only on its mask, so each distinct mask at a vertex is summed
//   once and every corner with that mask shares the result (and its normal
//   entry). A vertex with d faces and k distinct masks costs d * k; k is 1 or
//   2 almost everywhere.
// - "Vertex" means position (AAM.md, Decision): exporters that pre-split
//   vertices along UV seams (TV_List as long as V_List, TI equal to I) give
//   the two sides of a seam different indices at the same coordinates; 3ds
//   Max smoothed them as one vertex, so positions are compared exactly (as
//   numbers, through vertex_classes) and the corners grouped per position.
// - Weights: 3ds Max and most tools weight by the corner angle, which makes
//   the normal independent of how a polygon was triangulated; area is the
//   other common choice (it favours large faces) and is an option.
// - Without SmGEnabled the masks mean nothing (AAM.md), so the usual crease
//   angle decides, again per face and not transitively: a corner averages
//   the faces at its position whose normals are within the angle of its own
//   face's normal.
// - Degenerate (zero-area) triangles have no normal. They add nothing, and
//   their corners take what a face with their mask would get at that
//   position, so split does not make extra vertices for them (normals.h
//   gives the whole fallback chain).
//
// Layout (CONTRIBUTOR NOTES): memory traffic, not arithmetic, is what this
// costs (a page fault on fresh memory costs about 2 us per 4 KiB in the
// project's VM, as much as all the computing done on that page), so:
// - positions are numbered once by vertex_classes (flat hash, no nodes);
// - a position where all non-flat corners have one mask ("uniform": most of
//   a mesh) is summed in place, 16 bytes per position, with nothing stored
//   per corner; only positions where masks mix get buckets (a counting sort
//   of their corners, each entry carrying normal, weight and mask, so the
//   pass over a bucket reads memory in order);
// - flat corners (mask 0) take their face's normal at once, shared per
//   position through a short list;
// - results go straight into the groups' normal_indices arrays, and the
//   normal list is reserved at its upper bound so that it never moves.
// Tried and dropped: buckets for every corner (about twice the memory, and
// 30 % slower), arrays of face normals and weights (28 bytes per face more),
// angles in double through std::atan2 (about 20 ns a call: 60 ms per
// million triangles for the angles alone; the vector code below costs a
// few ns per triangle), double cross products (30 % slower than float).
//
// note: timing, make_large_mesh(1'000'000, 1) (1M triangles, 0.5M
// vertices, masks mixing by region, a fifth of them flat), one core of the
// project's shared 2-core VM, Release: about 55 ms when malloc is tuned so
// that nothing faults (GLIBC_TUNABLES mmap_threshold, trim_threshold), 75
// to 100 ms as is (about 13000 page faults); crease-angle mode about 2.5x.
#include "normals.h"

#include "common/remap.h"
#include "core_filters.h"

#include <aam/core_filter_names.h>
#include <aam/filter_binding.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace aam::filters {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr uint32_t kNone = UINT32_MAX;

// ---- corner angles ------------------------------------------------------------------

// The three corner angles of a triangle, all at once in one 4-lane float
// vector (GCC/Clang vector extensions; plain SSE2 on x86-64).
// note: angle k = atan2(|cross|, dot_k), |cross| being the same at every
// corner (twice the area). atan on [0, 1] is Abramowitz & Stegun 4.4.49
// (|error| <= 2e-8 rad, below float rounding), evaluated by Estrin's scheme,
// and the octant is chosen by selects, not branches: which octant applies
// is random from one triangle to the next. std::atan2 costs about 20 ns a
// call here, 60 ms per million triangles for three calls, more than all the
// rest of the filter; this costs about 10 ns per triangle.
typedef float V4 __attribute__((vector_size(16)));
typedef int32_t M4 __attribute__((vector_size(16)));

inline V4 splat(float f) {
  return V4{f, f, f, f};
}

inline void corner_angles(float len, float d0, float d1, float d2, float out[3]) {
  const V4 y = splat(len);
  const V4 x = {d0, d1, d2, 1.0f};
  const V4 ax = x < splat(0.0f) ? -x : x;
  const M4 steep = y > ax;
  const V4 t = (steep ? ax : y) / (steep ? y : ax);
  const V4 t2 = t * t, t4 = t2 * t2, t8 = t4 * t4;
  const V4 p01 = splat(0.9999993329f) - splat(0.3332985605f) * t2;
  const V4 p23 = splat(0.1994653599f) - splat(0.1390853351f) * t2;
  const V4 p45 = splat(0.0964200441f) - splat(0.0559098861f) * t2;
  const V4 p67 = splat(0.0218612288f) - splat(0.0040540580f) * t2;
  const V4 at = t * ((p01 + t4 * p23) + t8 * (p45 + t4 * p67));
  const V4 a = steep ? splat(static_cast<float>(kPi / 2)) - at : at;
  const V4 angle = x < splat(0.0f) ? splat(static_cast<float>(kPi)) - a : a;
  out[0] = angle[0];
  out[1] = angle[1];
  out[2] = angle[2];
}

/// face_geometry for a triangle too large for float products (coordinates
/// beyond about 1e19): in double, scaled down. Rare, so not fast.
bool large_face_geometry(const Vec3& a, const Vec3& b, const Vec3& c, NormalWeighting weighting, bool weights,
                         float n[3], float w[3]) {
  const double e01[3] = {double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z};
  const double e02[3] = {double(c.x) - a.x, double(c.y) - a.y, double(c.z) - a.z};
  const double e12[3] = {double(c.x) - b.x, double(c.y) - b.y, double(c.z) - b.z};
  const double cr[3] = {e01[1] * e02[2] - e01[2] * e02[1], e01[2] * e02[0] - e01[0] * e02[2],
                        e01[0] * e02[1] - e01[1] * e02[0]};
  const double len = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
  for (int i = 0; i < 3; ++i)
    n[i] = static_cast<float>(cr[i] / len) + 0.0f;
  const double d[3] = {e01[0] * e02[0] + e01[1] * e02[1] + e01[2] * e02[2],
                       -(e01[0] * e12[0] + e01[1] * e12[1] + e01[2] * e12[2]),
                       e02[0] * e12[0] + e02[1] * e12[1] + e02[2] * e12[2]};
  for (int k = 0; k < 3; ++k)
    w[k] = !weights ? 1.0f
           : weighting == NormalWeighting::Angle
               ? static_cast<float>(std::atan2(len, d[k]))
               : static_cast<float>(std::min(len, 1e20)); // capped so that float sums cannot overflow
  return true;
}

/// Unit normal of a triangle (0 when degenerate, with false) and, for
/// `weights`, its corner weights (angles, or twice the area; 0 when
/// degenerate).
/// note: in float, like the positions: double was 30 % slower here, and a
/// triangle whose float cross product underflows (edges below about 1e-19)
/// is degenerate at float precision anyway.
__attribute__((always_inline)) inline bool face_geometry(const Object& o, const Triangle& t,
                                                         NormalWeighting weighting, bool weights, float n[3],
                                                         float w[3]) {
  const Vec3& a = o.positions[t.v[0]];
  const Vec3& b = o.positions[t.v[1]];
  const Vec3& c = o.positions[t.v[2]];
  const float e01[3] = {b.x - a.x, b.y - a.y, b.z - a.z};
  const float e02[3] = {c.x - a.x, c.y - a.y, c.z - a.z};
  const float cr[3] = {e01[1] * e02[2] - e01[2] * e02[1], e01[2] * e02[0] - e01[0] * e02[2],
                       e01[0] * e02[1] - e01[1] * e02[0]};
  const float len2 = cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2];
  if (!(len2 > 0)) {
    n[0] = n[1] = n[2] = 0;
    w[0] = w[1] = w[2] = 0;
    return false;
  }
  if (!std::isfinite(len2)) return large_face_geometry(a, b, c, weighting, weights, n, w);
  const float len = std::sqrt(len2);
  const float inv = 1.0f / len;
  for (int i = 0; i < 3; ++i)
    n[i] = cr[i] * inv + 0.0f; // -0 -> 0, so equal normals have equal bits
  if (!weights) {
    w[0] = w[1] = w[2] = 1;
  } else if (weighting == NormalWeighting::Angle) {
    const float e12[3] = {c.x - b.x, c.y - b.y, c.z - b.z};
    corner_angles(len, e01[0] * e02[0] + e01[1] * e02[1] + e01[2] * e02[2],
                  -(e01[0] * e12[0] + e01[1] * e12[1] + e01[2] * e12[2]),
                  e02[0] * e12[0] + e02[1] * e12[1] + e02[2] * e12[2], w);
  } else {
    w[0] = w[1] = w[2] = len;
  }
  return true;
}

// ---- sums -------------------------------------------------------------------------

/// One corner in its position's bucket.
struct Entry {
  float n[3];      ///< unit normal of the corner's face; 0 for a degenerate face
  float w;         ///< the corner's weight (angle or twice the face area); 0 for a degenerate face
  uint32_t mask;   ///< the face's smoothing mask
  uint32_t corner; ///< 3 * face + k, faces numbered through the groups in order
};

/// A weighted sum of unit normals and the sum of the weights.
struct Sum {
  double x = 0, y = 0, z = 0, w = 0;
  void add(const Entry& e) {
    x += static_cast<double>(e.w) * e.n[0];
    y += static_cast<double>(e.w) * e.n[1];
    z += static_cast<double>(e.w) * e.n[2];
    w += e.w;
  }
};

/// Below this fraction of its weights, a sum counts as cancelled.
/// note: back-to-back faces (double-sided geometry in one smoothing group,
/// whose sides share positions) cancel only up to rounding, since their
/// corner angles come out of different corner orders; the direction of
/// that residue is noise.
constexpr double kCancelling = 1e-5;

/// A unit vector from a sum, with -0 turned into 0 (so equal normals have
/// equal bits); false when the sum is zero or cancelled.
bool unit(const Sum& s, Vec3* out) {
  const double len2 = s.x * s.x + s.y * s.y + s.z * s.z;
  if (!(len2 > 0) || len2 <= (kCancelling * s.w) * (kCancelling * s.w)) return false;
  const double len = std::sqrt(len2);
  *out = Vec3{static_cast<float>(s.x / len) + 0.0f, static_cast<float>(s.y / len) + 0.0f,
              static_cast<float>(s.z / len) + 0.0f};
  return true;
}

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(&a, &b, sizeof(Vec3)) == 0;
}

constexpr Vec3 kUp{0, 0, 1}; // the normal of a corner nothing defines

// ---- one object ---------------------------------------------------------------------

struct ObjectResult {
  std::vector<Vec3> normals;
  std::vector<std::vector<std::array<uint32_t, 3>>> group_normals; // normal_indices of each group
  size_t degenerate = 0;
};

/// Per position, over the corners of non-zero masks (flat corners, mask 0,
/// are handled on their own): kUnseen, kUniform (every such corner there has
/// the same mask, so each averages all of them: the common case, summed in
/// place without buckets), kMixed, or kCancelled (uniform, but the normals
/// sum to zero); plus kSolid when a non-degenerate face has a corner there.
/// In crease-angle mode every position is mixed.
enum : uint8_t { kUnseen = 0, kUniform = 1, kMixed = 2, kCancelled = 3, kKind = 3, kSolid = 4 };

class ObjectNormals {
public:
  ObjectNormals(const NormalsOptions& options, bool smoothing, ObjectResult* out)
      : options_(options), smoothing_(smoothing), out_(out) {
    if (!smoothing)
      cos_limit_ = options.crease_angle >= 180.0 ? -2.0 : std::cos(options.crease_angle * kPi / 180.0);
  }

  /// False when cancelled.
  bool run(const Object& o, Progress* progress, double done, double share) {
    size_t position_count = 0;
    const std::vector<uint32_t> position = vertex_classes(o, false, false, &position_count);
    // 1. Masks per position, and the corner counts of the buckets.
    std::vector<uint32_t> slot(position_count); // first mask; then bucket cursor or normal entry
    std::vector<uint8_t> state(position_count, kUnseen);
    std::vector<uint32_t> start(position_count + 1, 0); // corner counts, then bucket offsets
    size_t flat_corners = 0;
    for (const Group& g : o.groups)
      for (const Triangle& t : g.triangles) {
        if (smoothing_ && t.smoothing == 0) {
          flat_corners += 3;
          continue;
        }
        for (uint32_t v : t.v) {
          const uint32_t p = position[v];
          if (state[p] == kUnseen) {
            state[p] = smoothing_ ? kUniform : kMixed;
            slot[p] = t.smoothing;
          } else if (slot[p] != t.smoothing) {
            state[p] = kMixed;
          }
          ++start[p + 1];
        }
      }
    size_t uniform = 0;
    for (size_t p = 0; p < position_count; ++p) {
      uniform += state[p] == kUniform;
      start[p + 1] = start[p] + (state[p] == kMixed ? start[p + 1] : 0);
      slot[p] = start[p];
    }
    if (progress && !progress->update(done + 0.2 * share)) return false;

    // 2. Faces. A flat corner takes its face's normal at once (shared with
    // the flat corners before it at that position: flat_head_ lists them);
    // a corner of a uniform position adds its weighted face normal to the
    // position's sum; one of a mixed position goes to its bucket.
    // The results go straight into per-group arrays; buckets address
    // corners by number (3 * face + k), group_first_ maps faces to groups.
    out_->group_normals.resize(o.groups.size());
    group_first_.clear();
    for (size_t g = 0, first = 0; g < o.groups.size(); first += o.groups[g].triangles.size(), ++g) {
      out_->group_normals[g].resize(o.groups[g].triangles.size());
      group_first_.push_back(static_cast<uint32_t>(first));
    }
    out_->normals.clear();
    // Upper bound, so the list never moves: one entry per flat corner, per
    // uniform position, per bucketed corner.
    out_->normals.reserve(flat_corners + uniform + start[position_count]);
    flat_head_.assign(flat_corners ? position_count : 0, kNone);
    flat_next_.clear();
    std::vector<float> sum(4 * position_count, 0.0f); // x, y, z, total weight
    std::vector<Entry> bucket(start[position_count]);
    uint32_t face = 0;
    for (size_t gi = 0; gi < o.groups.size(); ++gi)
      for (size_t ti = 0; ti < o.groups[gi].triangles.size(); ++ti) {
        const Triangle& t = o.groups[gi].triangles[ti];
        float n[3], w[3];
        const bool flat = smoothing_ && t.smoothing == 0;
        if (!face_geometry(o, t, options_.weighting, !flat, n, w)) ++out_->degenerate;
        for (uint32_t k = 0; k < 3; ++k) {
          const uint32_t p = position[t.v[k]];
          if (flat) {
            out_->group_normals[gi][ti][k] = flat_entry(p, w[k] > 0 ? Vec3{n[0], n[1], n[2]} : kUp);
          } else if (state[p] & kUniform) { // kUniform, possibly with kSolid
            float* s = &sum[4 * p];
            s[0] += w[k] * n[0];
            s[1] += w[k] * n[1];
            s[2] += w[k] * n[2];
            s[3] += w[k];
            if (w[k] > 0) state[p] |= kSolid;
          } else {
            bucket[slot[p]++] = Entry{{n[0], n[1], n[2]}, w[k], t.smoothing, 3 * face + k};
          }
        }
        ++face;
      }
    if (progress && !progress->update(done + 0.6 * share)) return false;

    // 3. Positions in order: a uniform one gets one entry, a mixed one its
    // per-mask (or per-face) entries.
    size_t cancelled = 0;
    for (size_t p = 0; p < position_count; ++p) {
      if ((p & 0xFFFF) == 0xFFFF && progress &&
          !progress->update(done + share * (0.6 + 0.3 * static_cast<double>(p) / position_count)))
        return false;
      position_ = static_cast<uint32_t>(p);
      first_ = out_->normals.size();
      if ((state[p] & kKind) == kUniform) {
        const float* s = &sum[4 * p];
        Vec3 n = kUp; // when only degenerate faces meet here
        if (!unit(Sum{s[0], s[1], s[2], s[3]}, &n) && (state[p] & kSolid)) {
          state[p] = kCancelled; // back-to-back faces: each corner takes its own face's normal (below)
          ++cancelled;
          continue;
        }
        slot[p] = entry_of(n);
        state[p] = kUniform;
      } else if (state[p] == kMixed) {
        const Entry* begin = bucket.data() + start[p];
        const Entry* end = bucket.data() + start[p + 1];
        if (smoothing_)
          smoothing_bucket(begin, end);
        else
          crease_bucket(begin, end);
      }
    }

    // 4. The corners of uniform positions (and of cancelled ones, rare:
    // gathered by position, each corner with its own face's normal).
    std::vector<std::pair<uint32_t, uint32_t>> odd; // (position, corner)
    uint32_t corner = 0;
    for (size_t gi = 0; gi < o.groups.size(); ++gi) {
      std::array<uint32_t, 3>* out = out_->group_normals[gi].data();
      for (const Triangle& t : o.groups[gi].triangles) {
        if (!(smoothing_ && t.smoothing == 0))
          for (int k = 0; k < 3; ++k) {
            const uint32_t p = position[t.v[k]];
            if (state[p] == kUniform)
              (*out)[k] = slot[p];
            else if (state[p] == kCancelled)
              odd.emplace_back(p, corner + k);
          }
        ++out;
        corner += 3;
      }
    }
    if (cancelled) own_normals(o, odd);
    return true;
  }

private:
  /// Corners at cancelled positions: their own face's normal, shared per
  /// position. `odd` holds (position, corner) in corner order.
  void own_normals(const Object& o, std::vector<std::pair<uint32_t, uint32_t>>& odd) {
    std::vector<const Triangle*> face_of;
    for (const Group& g : o.groups)
      for (const Triangle& t : g.triangles)
        face_of.push_back(&t);
    std::stable_sort(odd.begin(), odd.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (size_t i = 0; i < odd.size(); ++i) {
      if (i == 0 || odd[i].first != odd[i - 1].first) {
        position_ = odd[i].first;
        first_ = out_->normals.size();
      }
      float n[3], w[3];
      const bool solid = face_geometry(o, *face_of[odd[i].second / 3], options_.weighting, false, n, w);
      set_corner(odd[i].second, entry_of(solid ? Vec3{n[0], n[1], n[2]} : kUp));
    }
  }

  /// The normal_indices entry of corner 3 * face + k.
  uint32_t& corner_slot(uint32_t corner) {
    const uint32_t face = corner / 3;
    const size_t g = static_cast<size_t>(std::upper_bound(group_first_.begin(), group_first_.end(), face) -
                                         group_first_.begin()) -
                     1;
    return out_->group_normals[g][face - group_first_[g]][corner % 3];
  }
  void set_corner(uint32_t corner, uint32_t normal) { corner_slot(corner) = normal; }
  uint32_t corner_entry(uint32_t corner) { return corner_slot(corner); }

  /// The flat entry for `n` at position `p`, added when new.
  uint32_t flat_entry(uint32_t p, const Vec3& n) {
    std::vector<Vec3>& normals = out_->normals;
    for (uint32_t e = flat_head_[p]; e != kNone; e = flat_next_[e])
      if (same_bits(normals[e], n)) return e;
    // Flat entries are made first, so they are entries 0, 1, ... and
    // flat_next_ is indexed like them.
    const uint32_t e = static_cast<uint32_t>(normals.size());
    normals.push_back(n);
    flat_next_.push_back(flat_head_[p]);
    flat_head_[p] = e;
    return e;
  }

  /// The entry for `n` at the current position: among the entries made for
  /// it in this pass, or its flat entries; added when new.
  uint32_t entry_of(const Vec3& n) {
    std::vector<Vec3>& normals = out_->normals;
    for (size_t i = first_; i < normals.size(); ++i)
      if (same_bits(normals[i], n)) return static_cast<uint32_t>(i);
    if (!flat_head_.empty())
      for (uint32_t e = flat_head_[position_]; e != kNone; e = flat_next_[e])
        if (same_bits(normals[e], n)) return e;
    normals.push_back(n);
    return static_cast<uint32_t>(normals.size() - 1);
  }

  /// Crease-angle mode only: the normal of a degenerate corner, which has no
  /// normal to compare: every non-degenerate face at the position, else +Z.
  static Vec3 all_faces(const Entry* begin, const Entry* end) {
    Sum s;
    for (const Entry* e = begin; e != end; ++e)
      s.add(*e);
    Vec3 n;
    return unit(s, &n) ? n : kUp;
  }

  void smoothing_bucket(const Entry* begin, const Entry* end) {
    masks_.clear();
    mask_entry_.clear();
    for (const Entry* e = begin; e != end; ++e) {
      size_t m = 0;
      while (m < masks_.size() && masks_[m] != e->mask)
        ++m;
      if (m == masks_.size()) {
        // First corner with this mask here: sum its set once.
        Sum s;
        for (const Entry* f = begin; f != end; ++f)
          if (f->mask & e->mask) s.add(*f);
        Vec3 n;
        masks_.push_back(e->mask);
        mask_entry_.push_back(unit(s, &n) ? entry_of(n) : kNone);
      }
      uint32_t normal = mask_entry_[m];
      if (normal == kNone) // the set sums to zero: each corner decides alone
        normal = entry_of(e->w > 0 ? Vec3{e->n[0], e->n[1], e->n[2]} : kUp);
      set_corner(e->corner, normal);
    }
  }

  void crease_bucket(const Entry* begin, const Entry* end) {
    for (const Entry* e = begin; e != end; ++e) {
      Vec3 n;
      if (!(e->w > 0)) {
        n = all_faces(begin, end);
      } else {
        // Corners of faces with the same normal get the same result.
        const Entry* same = begin;
        while (same != e && !(same->w > 0 && std::memcmp(same->n, e->n, sizeof e->n) == 0))
          ++same;
        if (same != e) {
          set_corner(e->corner, corner_entry(same->corner));
          continue;
        }
        Sum s;
        for (const Entry* f = begin; f != end; ++f) {
          const double dot =
              double(e->n[0]) * f->n[0] + double(e->n[1]) * f->n[1] + double(e->n[2]) * f->n[2];
          // note: a face's own normal can miss a 0-degree limit by rounding
          // (a unit float vector's dot with itself may be 1 - 2^-24).
          if (f->w > 0 && (dot >= cos_limit_ || std::memcmp(f->n, e->n, sizeof e->n) == 0)) s.add(*f);
        }
        if (!unit(s, &n)) n = Vec3{e->n[0], e->n[1], e->n[2]};
      }
      set_corner(e->corner, entry_of(n));
    }
  }

  const NormalsOptions& options_;
  const bool smoothing_;
  double cos_limit_ = 1.0;
  ObjectResult* out_;
  uint32_t position_ = 0;                    // the position being processed
  size_t first_ = 0;                         // its normal entries made in this pass begin here
  std::vector<uint32_t> flat_head_;          // per position: newest flat entry, kNone
  std::vector<uint32_t> flat_next_;          // per flat entry: the one before it at its position
  std::vector<uint32_t> group_first_;        // first face of each group
  std::vector<uint32_t> masks_, mask_entry_; // a bucket's distinct masks and their entries
};

const char* weighting_name(NormalWeighting w) {
  return w == NormalWeighting::Area ? "area" : "angle";
}

} // namespace

Status normals(Document& doc, const NormalsOptions& options, NormalsReport* report, Progress* progress) {
  if (!(options.crease_angle >= 0.0 && options.crease_angle <= 180.0))
    return Status::invalid("normals: crease_angle must be in 0..180 degrees, got " +
                           std::to_string(options.crease_angle));
  const bool smoothing = doc.smoothing_groups_enabled;
  size_t total_corners = 0;
  for (const Object& o : doc.objects)
    total_corners += 3 * o.triangle_count();

  // Everything is computed first and committed at the end, so a cancelled
  // run leaves the document as it was.
  std::vector<ObjectResult> results(doc.objects.size());
  size_t done = 0;
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const double share = total_corners ? 3.0 * doc.objects[i].triangle_count() / total_corners : 0.0;
    const double at = total_corners ? static_cast<double>(done) / total_corners : 0.0;
    if (progress && !progress->update(at)) return Status::cancelled("normals: cancelled");
    ObjectNormals pass(options, smoothing, &results[i]);
    if (!pass.run(doc.objects[i], progress, at, share)) return Status::cancelled("normals: cancelled");
    done += 3 * doc.objects[i].triangle_count();
  }

  NormalsReport r;
  r.smoothing_groups = smoothing;
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    Object& o = doc.objects[i];
    ObjectResult& res = results[i];
    o.normals = std::move(res.normals);
    size_t face = 0;
    for (size_t g = 0; g < o.groups.size(); ++g) {
      o.groups[g].normal_indices = std::move(res.group_normals[g]);
      face += o.groups[g].triangles.size();
    }
    r.objects += 1;
    r.corners += 3 * face;
    r.normals += o.normals.size();
    r.degenerate_triangles += res.degenerate;
  }
  if (progress) progress->update(1.0);
  if (report) *report = r;
  return Status::success();
}

namespace {

std::string summary(const NormalsOptions& options, const NormalsReport& r) {
  const std::string how = r.smoothing_groups
                              ? "smoothing groups"
                              : "crease angle " + param_value_text(ParamValue(options.crease_angle)) + " deg";
  std::string s = std::to_string(r.normals) + " normals for " + std::to_string(r.corners) + " corners (" +
                  how + ", " + weighting_name(options.weighting) + "-weighted)";
  if (r.degenerate_triangles) s += ", " + std::to_string(r.degenerate_triangles) + " degenerate triangles";
  return s;
}

OutputValue mode(const NormalsReport& r) {
  return std::string(r.smoothing_groups ? "smoothing_groups" : "crease_angle");
}

} // namespace

const Filter& normals_filter() {
  static const FilterBinding<NormalsOptions, NormalsReport> filter{
      {core_filters::kNormals, "Smoothing-group normals", FilterCategory::Normals,
       "Computes per-corner render normals of frame 0 with 3ds Max smoothing-group semantics: at a "
       "vertex, a face averages the faces whose smoothing masks share a bit with its own (not "
       "transitively); mask 0 is flat; vertices at the same position count as one, so files pre-split "
       "along UV seams still smooth across them. Without SmGEnabled, faces within the crease angle "
       "are averaged. Zero-area triangles add nothing and take a neighbour's normal. The normals are "
       "not written to AAM (the format has none): later filters (split) and the exports (OBJ, PLY) "
       "use them."},
      ParamTable<NormalsOptions>()
          .choice(
              "weighting", &NormalsOptions::weighting, "Weighting",
              "How faces are weighted in the average at a vertex: by corner angle (3ds Max) or by face area.",
              {{"angle", NormalWeighting::Angle}, {"area", NormalWeighting::Area}})
          .number(
              "crease_angle", &NormalsOptions::crease_angle, "Crease angle",
              "Without SmGEnabled only: faces whose normals differ by at most this many degrees are smoothed "
              "together (180 smooths everything).",
              0.0, 180.0),
      OutputTable<NormalsReport>()
          .count("objects", &NormalsReport::objects, "Objects given normals (every object).")
          .count("corners", &NormalsReport::corners, "Corners given a normal: 3 per triangle.")
          .count("normals", &NormalsReport::normals, "Entries in all objects' normal lists after the run.")
          .count("degenerate_triangles", &NormalsReport::degenerate_triangles,
                 "Zero-area triangles (they took a neighbour's normal).")
          .computed("mode", "What decided which faces smooth together: smoothing_groups or crease_angle.",
                    mode),
      normals,
      summary};
  return filter;
}

} // namespace aam::filters
