// STL reader (see stl_reader.h).
//
// The encoding is decided by the size rule before anything else: a binary
// file has exactly 84 + 50 x count bytes, and exporters do write binary
// headers starting with "solid", so the text is only looked at when the
// size rules binary out. Both readings then feed one merger, which turns
// corners into vertices by exact value. Failures are thrown as ReadFailure
// inside and come back from read_stl as a Status.
#include "stl_reader.h"

#include <aam/hash.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace aam::interop {
namespace {

using detail::MeshData;
using detail::ReadFailure;

constexpr size_t kHeaderBytes = 80;
constexpr size_t kBinaryStart = 84; ///< header and count
constexpr size_t kFacetBytes = 50;  ///< normal, 3 corners (12 floats), 2 attribute bytes

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

uint32_t load_u32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  if constexpr (kHostBigEndian) v = __builtin_bswap32(v);
  return v;
}
float load_float(const char* p) {
  const uint32_t u = load_u32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

/// The bits of a coordinate compared as a number: -0.0 as 0.0 (NaN never
/// gets here).
uint32_t value_bits(float f) {
  f += 0.0f;
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

/// Corners to vertices by exact value, in order of first appearance.
class Merger {
public:
  Merger(MeshData& mesh, MeshReadStats& stats, const std::string& file)
      : mesh_(mesh), stats_(stats), file_(file) {}

  void reserve(size_t facets) {
    // Closed meshes have about half as many vertices as facets.
    index_.reserve(facets / 2 + 1);
    mesh_.positions.reserve(facets / 2 + 1);
    mesh_.reserve_triangles(facets);
  }

  void add_facet(const Vec3 (&corners)[3]) {
    uint32_t v[3];
    for (size_t k = 0; k < 3; ++k) {
      const Key key{value_bits(corners[k].x), value_bits(corners[k].y), value_bits(corners[k].z)};
      bool added = false;
      v[k] = index_.find_or_add(key, static_cast<uint32_t>(mesh_.positions.size()), &added);
      if (added) {
        if (mesh_.positions.size() >= detail::kMaxVertices)
          throw ReadFailure{Status::Code::InvalidInput, file_ + ": expected " + detail::kMaxVerticesText +
                                                            ", found more distinct positions"};
        mesh_.positions.push_back(corners[k]);
      }
    }
    mesh_.add_triangle(v[0], v[1], v[2], stats_);
  }

private:
  struct Key {
    uint32_t x = 0, y = 0, z = 0;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct KeyHash {
    uint64_t operator()(const Key& k) const {
      return mix64((uint64_t(k.x) << 32 | k.y) ^ mix64(uint64_t(k.z) + 1));
    }
  };

  MeshData& mesh_;
  MeshReadStats& stats_;
  const std::string& file_;
  detail::FlatIndex<Key, KeyHash> index_;
};

const char* const kAxes[] = {"x", "y", "z"};

void read_binary(std::string_view bytes, const std::string& file, Merger& merger, MeshReadStats& stats) {
  const size_t count = load_u32(bytes.data() + kHeaderBytes);
  merger.reserve(count); // the size rule backs the count with bytes
  const char* p = bytes.data() + kBinaryStart;
  for (size_t i = 0; i < count; ++i, p += kFacetBytes) {
    ++stats.faces;
    Vec3 corners[3];
    for (size_t k = 0; k < 3; ++k) {
      float c[3];
      for (size_t a = 0; a < 3; ++a) {
        const char* at = p + 12 + 12 * k + 4 * a; // after the normal
        c[a] = load_float(at);
        if (!std::isfinite(c[a])) {
          char value[32];
          std::snprintf(value, sizeof value, "%g", double(c[a]));
          throw ReadFailure{Status::Code::InvalidInput,
                            detail::byte_position(file, static_cast<size_t>(at - bytes.data())) +
                                "expected a finite number for the " + kAxes[a] + " coordinate of vertex " +
                                std::to_string(k) + " of facet " + std::to_string(i) + ", found " + value};
        }
      }
      corners[k] = Vec3{c[0], c[1], c[2]};
    }
    merger.add_facet(corners);
  }
}

bool iequals(std::string_view a, const char* b) {
  const size_t n = std::strlen(b);
  if (a.size() != n) return false;
  for (size_t i = 0; i < n; ++i) {
    char c = a[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != b[i]) return false;
  }
  return true;
}

/// ASCII STL: the keywords and numbers as white-space separated tokens.
class AsciiReader {
public:
  AsciiReader(std::string_view bytes, const std::string& file) : n_(bytes, 0, false, file), c_(n_.cursor()) {}

  void run(Merger& merger, MeshReadStats& stats) {
    expect("solid", "'solid' (the first word of an ASCII STL)");
    c_.skip_line(); // the solid's name
    uint64_t facet = 0;
    for (;;) {
      c_.skip_space();
      const char* at = c_.pos();
      const std::string_view word = c_.token();
      if (iequals(word, "endsolid")) {
        c_.skip_line(); // its name
        c_.skip_space();
        if (c_.at_end()) return;
        expect("solid", "another 'solid' or the end of the file after 'endsolid'");
        c_.skip_line();
        continue;
      }
      if (!iequals(word, "facet")) fail(at, "'facet' or 'endsolid'");
      c_.advance(word.size());
      ++stats.faces;
      expect("normal", "'normal' after 'facet'");
      for (const char* axis : kAxes)
        n_.real(
            [&] { return std::string("the ") + axis + " of the normal of facet " + std::to_string(facet); });
      expect("outer", "'outer loop' in facet " + std::to_string(facet));
      expect("loop", "'outer loop' in facet " + std::to_string(facet));
      Vec3 corners[3];
      for (size_t k = 0; k < 3; ++k) {
        expect("vertex", "'vertex' for corner " + std::to_string(k) + " of facet " + std::to_string(facet));
        float c[3];
        for (size_t a = 0; a < 3; ++a)
          c[a] = n_.finite([&] {
            return std::string("the ") + kAxes[a] + " coordinate of vertex " + std::to_string(k) +
                   " of facet " + std::to_string(facet);
          });
        corners[k] = Vec3{c[0], c[1], c[2]};
      }
      expect("endloop", "'endloop' after the 3 vertices of facet " + std::to_string(facet));
      expect("endfacet", "'endfacet' after facet " + std::to_string(facet));
      merger.add_facet(corners);
      ++facet;
    }
  }

  [[noreturn]] void fail(const char* at, const std::string& expected) const { n_.fail_at(at, expected); }

private:
  void expect(const char* keyword, const std::string& expected) {
    c_.skip_space();
    const std::string_view word = c_.token();
    if (!iequals(word, keyword)) fail(c_.pos(), expected);
    c_.advance(word.size());
  }

  detail::TextNumbers n_;
  detail::TextCursor& c_;
};

/// True when `bytes` hold a byte no text has (a control character other
/// than white space).
bool looks_binary(std::string_view bytes) {
  return std::any_of(bytes.begin(), bytes.end(), [](char ch) {
    const unsigned char u = static_cast<unsigned char>(ch);
    return (u < 0x20 && !detail::is_space(ch)) || u == 0x7f;
  });
}

bool starts_with_solid(std::string_view bytes) {
  size_t i = 0;
  while (i < bytes.size() && detail::is_space(bytes[i]))
    ++i;
  return i + 5 <= bytes.size() && iequals(bytes.substr(i, 5), "solid") &&
         (i + 5 == bytes.size() || detail::is_space(bytes[i + 5]));
}

} // namespace

Status read_stl(std::string_view bytes, const std::string& file_name, const std::string& object_name,
                Document* doc, MeshReadStats* stats, const MeshReadOptions&) {
  return detail::run_reader(file_name, [&] {
    MeshData mesh;
    MeshReadStats counts;
    Merger merger(mesh, counts, file_name);
    const bool sized = bytes.size() >= kBinaryStart;
    const uint64_t count = sized ? load_u32(bytes.data() + kHeaderBytes) : 0;
    const uint64_t binary_size = kBinaryStart + kFacetBytes * count;
    if (sized && binary_size == bytes.size()) {
      read_binary(bytes, file_name, merger, counts);
    } else if (starts_with_solid(bytes)) {
      try {
        AsciiReader(bytes, file_name).run(merger, counts);
      } catch (ReadFailure& f) {
        // A binary file whose header starts with "solid" and whose size is
        // off (truncated, padded) fails here: say why it was read as text.
        if (sized && looks_binary(bytes))
          f.message += " (read as ASCII STL: it starts with 'solid', and its " +
                       std::to_string(bytes.size()) + " bytes are not the 84 + 50 x " +
                       std::to_string(count) + " = " + std::to_string(binary_size) +
                       " of a binary STL with the count at byte 80)";
        throw;
      }
    } else if (!sized) {
      throw ReadFailure{Status::Code::InvalidInput,
                        file_name +
                            ": expected an STL file (a binary one has at least 84 bytes, an ASCII one "
                            "starts with 'solid'), found " +
                            std::to_string(bytes.size()) + " bytes"};
    } else {
      const uint64_t room = (bytes.size() - kBinaryStart) / kFacetBytes;
      throw ReadFailure{
          Status::Code::InvalidInput,
          detail::byte_position(file_name, kHeaderBytes) +
              "expected a triangle count that matches the file size (" + std::to_string(bytes.size()) +
              " bytes hold " + std::to_string(room) + " triangles of 50 bytes after the 84-byte header" +
              ((bytes.size() - kBinaryStart) % kFacetBytes
                   ? " and " + std::to_string((bytes.size() - kBinaryStart) % kFacetBytes) + " bytes more"
                   : std::string()) +
              "), found " + std::to_string(count) + " (not an ASCII STL either: no 'solid')"};
    }
    if (mesh.triangles.empty())
      throw ReadFailure{Status::Code::InvalidInput, file_name +
                                                        ": no faces: " + std::to_string(counts.faces) +
                                                        " facets" + detail::skipped_note(counts)};
    *doc = detail::make_document(std::move(mesh), object_name);
    if (stats) *stats = counts;
  });
}

} // namespace aam::interop
