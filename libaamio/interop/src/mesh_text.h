// What the mesh readers (PLY, OFF, OBJ, STL) share: scanning text by
// pointer (white space, comments, line continuations, tokens, numbers),
// turning a byte offset into "FILE:LINE:COL: " when a message needs it,
// describing what was found, the rule for invalid faces (an error, or in
// lenient mode dropped and counted), capped warnings, and collecting the
// mesh (positions, per-vertex UVs, fan-triangulated faces) into the Document
// that document_from_openmesh gives for the same file.
//
// Header-only and internal to the readers: nothing here is installed.
#pragma once

#include <aam/diagnostics.h>
#include <aam/document.h>
#include <aam/hash.h>
#include <aam/mesh_files.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace aam::interop {

// The readers report through the public types (aam/mesh_files.h).
using aam::MeshReadOptions;
using aam::MeshReadStats;

namespace detail {

/// A finished message ("FILE...: expected X, found Y"), thrown inside a
/// reader and caught at its entry point, which turns it into a Status.
struct ReadFailure {
  Status::Code code = Status::Code::InvalidInput;
  std::string message;
};

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\f' || c == '\v';
}
inline bool is_line_end(char c) {
  return c == '\n' || c == '\r';
}

/// "FILE:LINE:COL: " of the byte at `offset`, lines and columns from 1.
/// LF, CR LF and a lone CR each end a line, as a text editor counts them.
/// Cost: a scan of the bytes before `offset` (messages only).
inline std::string text_position(const std::string& file, std::string_view bytes, size_t offset) {
  if (offset > bytes.size()) offset = bytes.size();
  size_t line = 1, line_start = 0;
  for (size_t i = 0; i < offset; ++i) {
    if (bytes[i] == '\n' || (bytes[i] == '\r' && (i + 1 >= bytes.size() || bytes[i + 1] != '\n'))) {
      ++line;
      line_start = i + 1;
    }
  }
  return file + ":" + std::to_string(line) + ":" + std::to_string(offset - line_start + 1) + ": ";
}

/// "FILE: byte N: " for binary data, where lines mean nothing.
inline std::string byte_position(const std::string& file, size_t offset) {
  return file + ": byte " + std::to_string(offset) + ": ";
}

/// What is at `p`, for "found ...": the token in quotes (at most 40 bytes,
/// non-printable bytes as \xNN), or "end of line" / "end of file".
inline std::string describe_at(const char* p, const char* end) {
  if (p >= end) return "end of file";
  if (is_line_end(*p)) return "end of line";
  std::string out = "'";
  const char* q = p;
  for (; q < end && !is_space(*q) && q - p < 40; ++q) {
    const unsigned char c = static_cast<unsigned char>(*q);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (q < end && !is_space(*q)) out += "...";
  return out + "'";
}

/// Quotes a name from a header: 'vertex'.
inline std::string quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

/// Parses a decimal number (from_chars syntax, plus a leading '+'; "nan"
/// and "inf" included, rejected later where they matter) directly as a
/// float, so that the value is the correctly rounded float of the text, as
/// the stream readers OpenMesh uses give. Returns the end of the number, or
/// nullptr when [p, end) does not start with one. Values beyond the float
/// range come out as infinity (rejected by the callers that keep them),
/// values below its smallest denormal as zero, as strtof gives them.
inline const char* parse_float(const char* p, const char* end, float* out) {
  const char* start = p;
  if (p < end && *p == '+' && p + 1 < end && *(p + 1) != '-' && *(p + 1) != '+') ++p;
  auto [q, ec] = std::from_chars(p, end, *out);
  if (ec == std::errc()) return q;
  if (ec != std::errc::result_out_of_range) return nullptr;
  // Rare: let strtof decide between infinity and zero on a terminated copy.
  std::string copy(start, static_cast<size_t>(q - start));
  *out = std::strtof(copy.c_str(), nullptr);
  return q;
}

/// Parses a decimal integer (an optional sign, digits). Returns its end, or
/// nullptr when there is none or it does not fit in 64 bits.
inline const char* parse_int(const char* p, const char* end, int64_t* out) {
  if (p < end && *p == '+' && p + 1 < end && *(p + 1) >= '0' && *(p + 1) <= '9') ++p;
  auto [q, ec] = std::from_chars(p, end, *out);
  return ec == std::errc() ? q : nullptr;
}

/// True when `p` starts a line continuation: a backslash that ends its line
/// (OBJ), which joins the next line to this one.
inline bool is_continuation(const char* p, const char* end) {
  return p < end && *p == '\\' && (p + 1 == end || is_line_end(p[1]));
}

/// A position in text held in memory. Only a pointer moves; positions for
/// messages are computed from the offset when one is needed.
class TextCursor {
public:
  /// `hash_comments`: `#` at the start of a token starts a comment that runs
  /// to the end of the line and counts as white space (OFF, OBJ). A `#`
  /// right after a number is not a comment but part of the token, so that
  /// MSVC's `-1.#IND` is refused rather than read as -1.
  /// `continuations`: a backslash ending a line joins the next line to it,
  /// so it counts as a blank between tokens (OBJ).
  TextCursor(std::string_view bytes, size_t start, bool hash_comments, bool continuations = false)
      : begin_(bytes.data()), p_(bytes.data() + start), end_(bytes.data() + bytes.size()),
        hash_comments_(hash_comments), continuations_(continuations) {}

  const char* pos() const { return p_; }
  const char* end() const { return end_; }
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  size_t offset_of(const char* p) const { return static_cast<size_t>(p - begin_); }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  bool at_end() const { return p_ >= end_; }
  std::string_view bytes() const { return {begin_, static_cast<size_t>(end_ - begin_)}; }

  /// Skips white space, line ends and comments.
  void skip_space() {
    while (p_ < end_) {
      if (is_space(*p_)) {
        ++p_;
      } else if (hash_comments_ && *p_ == '#') {
        while (p_ < end_ && !is_line_end(*p_))
          ++p_;
      } else if (continuations_ && is_continuation(p_, end_)) {
        ++p_;
      } else {
        break;
      }
    }
  }
  /// Skips blanks (and line continuations) and a comment on the current
  /// line; stops at its end.
  void skip_blanks() {
    for (;;) {
      while (p_ < end_ && is_blank(*p_))
        ++p_;
      if (!continuations_ || !is_continuation(p_, end_)) break;
      ++p_; // the backslash, then the line end it escapes
      if (p_ < end_ && *p_ == '\r') ++p_;
      if (p_ < end_ && *p_ == '\n') ++p_;
    }
    if (hash_comments_ && p_ < end_ && *p_ == '#')
      while (p_ < end_ && !is_line_end(*p_))
        ++p_;
  }
  /// True when only blanks (and a comment) remain on the current line.
  bool at_line_end() {
    skip_blanks();
    return p_ >= end_ || is_line_end(*p_);
  }
  /// Moves past the end of the current line (whatever is left on it; with
  /// continuations, the lines it continues on too).
  void skip_line() {
    for (;;) {
      while (p_ < end_ && !is_line_end(*p_))
        ++p_;
      const bool continued = continuations_ && p_ > begin_ && p_[-1] == '\\';
      if (p_ < end_ && *p_ == '\r') ++p_;
      if (p_ < end_ && *p_ == '\n') ++p_;
      if (!continued || p_ >= end_) break;
    }
  }
  /// Moves past one line end (LF, CR LF or a lone CR), if the cursor is on one.
  void take_line_end() {
    if (p_ < end_ && *p_ == '\r') ++p_;
    if (p_ < end_ && *p_ == '\n') ++p_;
  }
  /// True when a token ends at `q`: white space, the end, or a line
  /// continuation.
  bool token_ends_at(const char* q) const {
    return q >= end_ || is_space(*q) || (continuations_ && is_continuation(q, end_));
  }
  /// The run of non-space bytes at the cursor (not consumed).
  std::string_view token() const {
    const char* q = p_;
    while (!token_ends_at(q))
      ++q;
    return {p_, static_cast<size_t>(q - p_)};
  }
  void advance(size_t n) { p_ += n; }
  void set_pos(const char* p) { p_ = p; }

  /// After skip_space(): a float ending at white space (or the end). On
  /// success the cursor is after it; otherwise it stays on the token.
  bool take_float(float* out) {
    const char* q = parse_float(p_, end_, out);
    if (!q || !token_ends_at(q)) return false;
    p_ = q;
    return true;
  }
  /// After skip_space(): an integer ending at white space (or the end).
  bool take_int(int64_t* out) {
    const char* q = parse_int(p_, end_, out);
    if (!q || !token_ends_at(q)) return false;
    p_ = q;
    return true;
  }

private:
  const char* begin_;
  const char* p_;
  const char* end_;
  bool hash_comments_;
  bool continuations_;
};

/// "a vertex index in 0..7 for corner 2 of face 3" (or a note that there
/// are no vertices): what an out-of-range index was expected to be.
inline std::string index_expectation(uint64_t vertex_count, const std::string& what) {
  if (vertex_count == 0) return "a vertex index for " + what + ", but there are no vertices";
  return "a vertex index in 0.." + std::to_string(vertex_count - 1) + " for " + what;
}

/// "a 'vertex' count the data can hold (at most 4: 12 bytes each at least,
/// 56 bytes left)": what a count beyond the bytes was expected to be.
inline std::string count_expectation(const std::string& what, uint64_t most, const std::string& each,
                                     uint64_t bytes_left) {
  return "a " + what + " count the data can hold (at most " + std::to_string(most) + ": " + each + ", " +
         std::to_string(bytes_left) + " bytes left)";
}

/// What a vertex count must be: AAM indices are 32-bit.
constexpr uint64_t kMaxVertices = UINT32_MAX;
constexpr const char* kMaxVerticesText = "at most 4294967295 vertices (AAM indices are 32-bit)";

/// " (2 invalid faces dropped, 1 triangles with a repeated vertex dropped)"
/// for a "no faces" message, or "" when nothing was.
inline std::string skipped_note(const MeshReadStats& stats) {
  std::string parts;
  auto add = [&](size_t n, const char* what) {
    if (n == 0) return;
    if (!parts.empty()) parts += ", ";
    parts += std::to_string(n) + " " + what;
  };
  add(stats.invalid_faces, "invalid faces dropped");
  add(stats.degenerate_triangles, "triangles with a repeated vertex dropped");
  add(stats.lines, "'l' lines skipped");
  add(stats.points, "'p' points skipped");
  return parts.empty() ? "" : " (" + parts + ")";
}

/// The rule for a face a reader cannot use (MeshReadOptions::lenient): an
/// error, or in lenient mode dropped and counted, the first one's message
/// kept. `message` is a callable giving the finished message, built only
/// when it is thrown or is the first.
class FaceRule {
public:
  FaceRule(const MeshReadOptions& options, MeshReadStats& stats) : lenient_(options.lenient), stats_(stats) {}

  bool lenient() const { return lenient_; }

  /// Throws the message (strict) or counts the face (lenient), which the
  /// caller then drops.
  template <class Message> void invalid(const Message& message) {
    if (!lenient_) throw ReadFailure{Status::Code::InvalidInput, message()};
    if (stats_.invalid_faces++ == 0) stats_.first_invalid = message();
  }

private:
  bool lenient_;
  MeshReadStats& stats_;
};

/// Adds a warning to `stats`, at most MeshReadStats::kMaxWarnings of them;
/// the ones beyond are counted in a last line. `message` is a callable
/// giving it, built only when it is kept (positions cost a scan).
class Warnings {
public:
  explicit Warnings(MeshReadStats& stats) : stats_(stats) {}

  template <class Message> void add(const Message& message) {
    if (stats_.warnings.size() < MeshReadStats::kMaxWarnings)
      stats_.warnings.push_back(message());
    else
      ++more_;
  }
  /// Appends the "... more" line; call once, at the end.
  void finish() {
    if (more_) stats_.warnings.push_back("... and " + std::to_string(more_) + " more warnings");
    more_ = 0;
  }

private:
  MeshReadStats& stats_;
  size_t more_ = 0;
};

/// Numbers read from text for a reader, with its messages: "FILE:LINE:COL:
/// expected X, found Y", Y being the token at the value that failed.
/// `What` arguments are callables giving the description of the value
/// ("the x coordinate of vertex 7"), built only when a message needs it.
class TextNumbers {
public:
  /// `same_line`: values must be on the current line (OBJ statements);
  /// otherwise any white space, line ends included, separates them.
  TextNumbers(std::string_view bytes, size_t start, bool hash_comments, const std::string& file,
              bool continuations = false, bool same_line = false)
      : c_(bytes, start, hash_comments, continuations), file_(file), same_line_(same_line) {}

  TextCursor& cursor() { return c_; }
  const std::string& file() const { return file_; }

  /// The next number (white space and comments before it skipped).
  template <class What> float real(const What& what) {
    skip();
    value_ = c_.pos();
    float f;
    if (!c_.take_float(&f)) fail_value(what() + " (a number)");
    return f;
  }
  /// real(), refusing NaN and infinities (AAM has neither).
  template <class What> float finite(const What& what) {
    const float f = real(what);
    if (!std::isfinite(f)) fail_value("a finite number for " + what());
    return f;
  }
  template <class What> int64_t integer(const What& what) {
    skip();
    value_ = c_.pos();
    int64_t i;
    if (!c_.take_int(&i)) fail_value(what() + " (an integer)");
    return i;
  }
  /// The length of a list that must fit in the rest of the text: each
  /// entry needs a separator and at least one byte, so a length is refused
  /// before anything is sized by it.
  template <class What> uint64_t length(const What& what) {
    const int64_t n = integer(what);
    if (n < 0) fail_value(what() + " (0 or more)");
    const uint64_t most = c_.remaining() / 2;
    if (static_cast<uint64_t>(n) > most)
      fail_value(what() + " that the rest of the file can hold (at most " + std::to_string(most) +
                 " entries in its " + std::to_string(c_.remaining()) + " bytes)");
    return static_cast<uint64_t>(n);
  }
  /// A vertex index for `what()` ("corner 2 of face 3"): below
  /// `vertex_count`, or else an invalid face for `rule` (which throws, or
  /// counts it and returns false).
  template <class What> bool index(uint64_t vertex_count, FaceRule& rule, const What& what, uint32_t* out) {
    const int64_t v = integer([&] { return "a vertex index for " + what(); });
    if (v < 0 || static_cast<uint64_t>(v) >= vertex_count) {
      rule.invalid([&] { return message_value(index_expectation(vertex_count, what())); });
      return false;
    }
    *out = static_cast<uint32_t>(v);
    return true;
  }

  /// "FILE:LINE:COL: expected X, found Y" at the start of the last value read.
  std::string message_value(const std::string& expected) const { return message_at(value_, expected); }
  /// The same at `p`, naming what is there.
  std::string message_at(const char* p, const std::string& expected) const {
    return text_position(file_, c_.bytes(), c_.offset_of(p)) + "expected " + expected + ", found " +
           describe_at(p, c_.end());
  }
  /// An error at the start of the last value read.
  [[noreturn]] void fail_value(const std::string& expected) const { fail_at(value_, expected); }
  /// An error at `p`, naming what is there.
  [[noreturn]] void fail_at(const char* p, const std::string& expected) const {
    throw ReadFailure{Status::Code::InvalidInput, message_at(p, expected)};
  }
  /// Refuses anything but white space (and comments) from here to the end.
  void expect_end(const std::string& expected) {
    c_.skip_space();
    if (!c_.at_end()) fail_at(c_.pos(), expected);
  }

private:
  void skip() {
    if (same_line_)
      c_.skip_blanks();
    else
      c_.skip_space();
  }

  TextCursor c_;
  const std::string& file_;
  bool same_line_;
  const char* value_ = nullptr;
};

/// The bits of a UV, for deduplicating by exact value (0.0 and -0.0 differ,
/// as they do for Document equality).
inline uint64_t uv_bits(const Vec2& uv) {
  uint32_t x, y;
  std::memcpy(&x, &uv.x, 4);
  std::memcpy(&y, &uv.y, 4);
  return (static_cast<uint64_t>(x) << 32) | y;
}

/// Numbers for distinct keys in order of first sight (texture vertices by
/// UV bits, STL vertices by position bits): an open-addressing hash table
/// of keys to 32-bit values, flat so that millions of keys cost no node
/// allocations. `Key` has ==, `Hash` gives a well-mixed 64-bit hash.
template <class Key, class Hash> class FlatIndex {
public:
  /// Room for `n` keys without growing.
  void reserve(size_t n) {
    if (n * 2 > slots_.size()) rehash(n * 2);
  }
  /// The value of `key`, adding it with `value` when absent; `*added` says
  /// which.
  uint32_t find_or_add(const Key& key, uint32_t value, bool* added) {
    if ((size_ + 1) * 2 > slots_.size()) rehash(std::max<size_t>(16, slots_.size() * 2));
    const size_t mask = slots_.size() - 1;
    for (size_t i = static_cast<size_t>(Hash()(key)) & mask;; i = (i + 1) & mask) {
      Slot& slot = slots_[i];
      if (slot.value == kEmpty) {
        slot.key = key;
        slot.value = value;
        ++size_;
        *added = true;
        return value;
      }
      if (slot.key == key) {
        *added = false;
        return slot.value;
      }
    }
  }
  /// Hints that `key` is looked up soon (the slot it hashes to is fetched).
  void prefetch(const Key& key) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[static_cast<size_t>(Hash()(key)) & (slots_.size() - 1)]);
  }
  void clear() {
    for (Slot& slot : slots_)
      slot.value = kEmpty;
    size_ = 0;
  }

private:
  static constexpr uint32_t kEmpty = UINT32_MAX; // values are indices below it
  // Key and value side by side: a lookup touches one cache line.
  struct Slot {
    Key key{};
    uint32_t value = kEmpty;
  };

  void rehash(size_t at_least) {
    size_t n = 16;
    while (n < at_least)
      n *= 2;
    std::vector<Slot> old(n);
    old.swap(slots_);
    for (const Slot& s : old) {
      if (s.value == kEmpty) continue;
      for (size_t j = static_cast<size_t>(Hash()(s.key)) & (n - 1);; j = (j + 1) & (n - 1))
        if (slots_[j].value == kEmpty) {
          slots_[j] = s;
          break;
        }
    }
  }

  std::vector<Slot> slots_;
  size_t size_ = 0;
};

struct Bits64Hash {
  uint64_t operator()(uint64_t k) const { return mix64(k); }
};
/// Texture vertices by the bits of their UV.
using UvIndex = FlatIndex<uint64_t, Bits64Hash>;

/// The mesh a reader collects, in file order.
struct MeshData {
  std::vector<Vec3> positions;
  bool has_uv = false;
  std::vector<Vec2> uvs; ///< one per position when has_uv
  std::vector<Triangle> triangles;

  /// Makes room for `n` more triangles, growing geometrically so that many
  /// small requests (one per strip list) stay linear. Callers bound `n` by
  /// the bytes left.
  void reserve_triangles(size_t n) {
    const size_t need = triangles.size() + n;
    if (need > triangles.capacity()) triangles.reserve(std::max(need, 2 * triangles.capacity()));
  }

  /// Adds a triangle unless two of its corners are the same vertex (those
  /// are counted in `stats` and dropped).
  void add_triangle(uint32_t a, uint32_t b, uint32_t c, MeshReadStats& stats) {
    if (a == b || b == c || a == c) {
      ++stats.degenerate_triangles;
      return;
    }
    Triangle t;
    t.v = {a, b, c};
    triangles.push_back(t);
  }

  /// Adds the polygon `corners` (3 or more) as the fan (c0,c1,c2), (c0,c2,c3),
  /// ..., which is what OpenMesh's TriMesh add_face does with a polygon.
  void add_fan(const std::vector<uint32_t>& corners, MeshReadStats& stats) {
    for (size_t k = 2; k < corners.size(); ++k)
      add_triangle(corners[0], corners[k - 1], corners[k], stats);
  }
};

/// The document document_from_openmesh gives for the mesh OpenMesh would
/// have read (for manifold input): header Mesh, no SmGEnabled, one object
/// (id 0, parent -1, MatID -1) with every position in file order and one
/// group 0 of the triangles, smoothing 0. With UVs, one texture vertex per
/// distinct UV (exact bits) in order of first use over the triangles and
/// their corners, and one TI stream.
inline Document make_document(MeshData&& mesh, const std::string& object_name) {
  Document doc;
  doc.header = Header::Mesh;
  doc.smoothing_groups_enabled = false;
  Object object;
  object.id = 0;
  object.name = object_name;
  object.parent = -1;
  object.material_id = -1;
  Group group;
  group.id = 0;
  if (mesh.has_uv) {
    std::vector<TexTriangle>& tex = group.tex[0];
    tex.reserve(mesh.triangles.size());
    constexpr uint32_t kNone = UINT32_MAX;
    std::vector<uint32_t> tv_of_vertex(mesh.positions.size(), kNone);
    UvIndex tv_of_value;
    tv_of_value.reserve(mesh.positions.size());
    for (const Triangle& t : mesh.triangles) {
      TexTriangle tt;
      for (size_t k = 0; k < 3; ++k) {
        uint32_t& tv = tv_of_vertex[t.v[k]];
        if (tv == kNone) {
          const Vec2& uv = mesh.uvs[t.v[k]];
          bool added = false;
          tv = tv_of_value.find_or_add(uv_bits(uv), static_cast<uint32_t>(object.tex_coords.size()), &added);
          if (added) object.tex_coords.push_back(uv);
        }
        tt[k] = tv;
      }
      tex.push_back(tt);
    }
  }
  group.triangles = std::move(mesh.triangles);
  object.positions = std::move(mesh.positions);
  object.groups.push_back(std::move(group));
  doc.objects.push_back(std::move(object));
  return doc;
}

/// Runs a reader body, turning a ReadFailure into its Status and running
/// out of memory into an I/O failure: the readers never throw.
template <class Body> Status run_reader(const std::string& file_name, Body&& body) {
  try {
    body();
    return Status::success();
  } catch (const ReadFailure& f) {
    return Status{f.code, f.message};
  } catch (const std::bad_alloc&) {
    return Status::io(file_name + ": not enough memory to read the file");
  } catch (const std::exception& e) {
    return Status::io(file_name + ": " + e.what());
  }
}

} // namespace detail
} // namespace aam::interop
