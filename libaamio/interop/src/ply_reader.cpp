// PLY reader (see ply_reader.h).
//
// The header is parsed into elements and properties, and each property gets
// a role: x, y, z, u, v, the index list of faces and strips, or skipped.
// Before any data is read, every element count is checked against the bytes
// after the header (a record's fixed bytes in binary, two bytes per number
// in ASCII), so a claimed count never sizes an allocation the file cannot
// back. The data is then read once, element by element in file order, by
// one template over two sources: ASCII text and binary bytes of either
// endianness. Failures are thrown as ReadFailure inside and come back from
// read_ply as a Status.
#include "ply_reader.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace aam::interop {
namespace {

using detail::describe_at;
using detail::MeshData;
using detail::quoted;
using detail::ReadFailure;

// ---- types and roles ------------------------------------------------------------

enum class Scalar : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct ScalarName {
  std::string_view name;
  Scalar type;
};
constexpr ScalarName kScalarNames[] = {
    {"char", Scalar::Int8},      {"uchar", Scalar::UInt8},    {"short", Scalar::Int16},
    {"ushort", Scalar::UInt16},  {"int", Scalar::Int32},      {"uint", Scalar::UInt32},
    {"float", Scalar::Float32},  {"double", Scalar::Float64}, {"int8", Scalar::Int8},
    {"uint8", Scalar::UInt8},    {"int16", Scalar::Int16},    {"uint16", Scalar::UInt16},
    {"int32", Scalar::Int32},    {"uint32", Scalar::UInt32},  {"float32", Scalar::Float32},
    {"float64", Scalar::Float64}};
constexpr const char* kTypeNames = "a PLY type (char, uchar, short, ushort, int, uint, float, double, int8, "
                                   "uint8, int16, uint16, int32, uint32, float32, float64)";

bool find_scalar(std::string_view name, Scalar* out) {
  for (const ScalarName& s : kScalarNames)
    if (s.name == name) {
      *out = s.type;
      return true;
    }
  return false;
}

size_t scalar_size(Scalar t) {
  switch (t) {
  case Scalar::Int8:
  case Scalar::UInt8: return 1;
  case Scalar::Int16:
  case Scalar::UInt16: return 2;
  case Scalar::Int32:
  case Scalar::UInt32:
  case Scalar::Float32: return 4;
  case Scalar::Float64: return 8;
  }
  return 1;
}

bool is_integer(Scalar t) {
  return t != Scalar::Float32 && t != Scalar::Float64;
}

/// The largest value of an unsigned type (what -1 becomes when written as
/// one), or -2 (matching nothing) for signed and float types.
int64_t unsigned_max(Scalar t) {
  switch (t) {
  case Scalar::UInt8: return 0xFF;
  case Scalar::UInt16: return 0xFFFF;
  case Scalar::UInt32: return 0xFFFFFFFFll;
  default: return -2;
  }
}

enum class Role : uint8_t { Skip, X, Y, Z, U, V, Indices };
enum class Kind : uint8_t { Vertex, Face, Strips, Other };

struct Property {
  std::string_view name;
  bool list = false;
  Scalar type = Scalar::Float32;     ///< the value's type; for a list, its entries'
  Scalar count_type = Scalar::UInt8; ///< lists only
  Role role = Role::Skip;
  size_t offset = 0;      ///< of the token after `property` (the type or `list`), for messages
  size_t type_offset = 0; ///< of the (entry) type token
};

struct Element {
  std::string_view name;
  uint64_t count = 0;
  size_t name_offset = 0, count_offset = 0;
  std::vector<Property> properties;
  Kind kind = Kind::Other;
  bool fixed = true; ///< no list property: every record has `stride` bytes in binary
  size_t stride = 0; ///< binary: bytes of the scalars and list lengths (a record's minimum)
  size_t values = 0; ///< ASCII: numbers of the scalars and list lengths (a record's minimum)
};

enum class DataFormat : uint8_t { Ascii, BinaryLittle, BinaryBig };

struct Header {
  DataFormat format = DataFormat::Ascii;
  std::vector<Element> elements;
  size_t data_offset = 0;
  const Element* vertex = nullptr;
  bool has_uv = false;
};

// ---- header -------------------------------------------------------------------

/// The header, line by line: one pass, every line either understood or an
/// error, the end of the bytes without `end_header` an error.
class HeaderParser {
public:
  HeaderParser(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}

  Header parse() {
    Header h;
    if (!next_line()) fail(0, "'ply' (the first line of a PLY file)");
    size_t at = 0;
    std::string_view magic = next_token(&at);
    if (magic != "ply" && magic != "PLY") fail(at, "'ply' (the first line of a PLY file)");
    expect_line_end("the end of the line after 'ply'");
    bool have_format = false;
    for (;;) {
      if (!next_line()) fail(bytes_.size(), "'end_header'");
      std::string_view keyword = next_token(&at);
      if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
      if (keyword == "end_header") {
        if (!have_format) fail(at, "a 'format' line before 'end_header'");
        expect_line_end("the end of the line after 'end_header'");
        h.data_offset = next_;
        return h;
      }
      if (keyword == "format") {
        if (have_format) fail(at, "a single 'format' line");
        have_format = true;
        std::string_view f = next_token(&at);
        if (f == "ascii")
          h.format = DataFormat::Ascii;
        else if (f == "binary_little_endian")
          h.format = DataFormat::BinaryLittle;
        else if (f == "binary_big_endian")
          h.format = DataFormat::BinaryBig;
        else
          fail(at, "'ascii', 'binary_little_endian' or 'binary_big_endian'");
        std::string_view version = next_token(&at);
        float v = 0;
        if (version.empty() || !detail::parse_float(version.data(), version.data() + version.size(), &v))
          fail(at, "a format version ('1.0')");
        expect_line_end("the end of the 'format' line");
      } else if (keyword == "element") {
        Element e;
        e.name = next_token(&e.name_offset);
        if (e.name.empty()) fail(e.name_offset, "an element name");
        std::string_view count = next_token(&e.count_offset);
        if (!parse_count(count, &e.count)) fail(e.count_offset, "an element count (0 or more)");
        expect_line_end("the end of the 'element' line");
        h.elements.push_back(e);
      } else if (keyword == "property") {
        if (h.elements.empty()) fail(at, "an 'element' line before the first 'property'");
        Element& e = h.elements.back();
        Property p;
        std::string_view type = next_token(&p.offset);
        if (type == "list") {
          p.list = true;
          size_t count_at = 0;
          std::string_view count_type = next_token(&count_at);
          if (!find_scalar(count_type, &p.count_type)) fail(count_at, kTypeNames);
          if (!is_integer(p.count_type)) fail(count_at, "an integer type for the length of a list");
          type = next_token(&p.type_offset);
        } else {
          p.type_offset = p.offset;
        }
        if (!find_scalar(type, &p.type))
          fail(p.type_offset, p.list ? kTypeNames : "'list' or " + std::string(kTypeNames));
        size_t name_at = 0;
        p.name = next_token(&name_at);
        if (p.name.empty()) fail(name_at, "a property name");
        for (const Property& q : e.properties)
          if (q.name == p.name) fail(name_at, "a property name not yet given for element " + quoted(e.name));
        expect_line_end("the end of the 'property' line");
        e.properties.push_back(p);
      } else {
        fail(at, "'format', 'element', 'property', 'comment' or 'end_header'");
      }
    }
  }

private:
  [[noreturn]] void fail(size_t offset, const std::string& expected) const {
    if (offset > bytes_.size()) offset = bytes_.size();
    throw ReadFailure{Status::Code::InvalidInput,
                      detail::text_position(file_, bytes_, offset) + "expected " + expected + ", found " +
                          describe_at(bytes_.data() + offset, bytes_.data() + bytes_.size())};
  }

  /// Moves to the next line; false at the end of the bytes. LF, CR LF and
  /// a lone CR end a line, as text_position counts them.
  bool next_line() {
    if (next_ >= bytes_.size()) return false;
    const size_t start = next_;
    size_t end = start;
    while (end < bytes_.size() && bytes_[end] != '\n' && bytes_[end] != '\r')
      ++end;
    next_ = end;
    if (next_ < bytes_.size() && bytes_[next_] == '\r') ++next_;
    if (next_ < bytes_.size() && bytes_[next_] == '\n') ++next_;
    token_ = start;
    line_end_ = end;
    return true;
  }

  /// The next blank-separated token of the line, "" at its end; `*at` is
  /// its offset (or the line end's).
  std::string_view next_token(size_t* at) {
    while (token_ < line_end_ && detail::is_blank(bytes_[token_]))
      ++token_;
    const size_t start = token_;
    while (token_ < line_end_ && !detail::is_space(bytes_[token_]))
      ++token_;
    *at = start;
    return bytes_.substr(start, token_ - start);
  }

  void expect_line_end(const char* what) {
    size_t at = 0;
    if (!next_token(&at).empty()) fail(at, what);
  }

  static bool parse_count(std::string_view s, uint64_t* out) {
    if (s.empty() || s[0] < '0' || s[0] > '9') return false;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return ec == std::errc() && p == s.data() + s.size();
  }

  std::string_view bytes_;
  const std::string& file_;
  size_t next_ = 0;     ///< start of the line after the current one
  size_t token_ = 0;    ///< scan position in the current line
  size_t line_end_ = 0; ///< end of the current line, without CR LF
};

bool is_u_name(std::string_view n) {
  return n == "u" || n == "s" || n == "texture_u" || n == "texcoord_u";
}
bool is_v_name(std::string_view n) {
  return n == "v" || n == "t" || n == "texture_v" || n == "texcoord_v";
}

/// "'vertex' (1000), 'range_grid' (500)", or "none".
std::string element_summary(const Header& h) {
  std::string s;
  for (const Element& e : h.elements) {
    if (!s.empty()) s += ", ";
    s += quoted(e.name) + " (" + std::to_string(e.count) + ")";
  }
  return s.empty() ? "none" : s;
}

/// "properties 'x' (float), 'k' (list of uchar)", or "no properties".
std::string property_summary(const Element& e) {
  std::string s;
  for (const Property& p : e.properties) {
    if (!s.empty()) s += ", ";
    std::string type = "?";
    for (const ScalarName& n : kScalarNames)
      if (n.type == p.type) {
        type = std::string(n.name);
        break;
      }
    s += quoted(p.name) + " (" + (p.list ? "list of " : "") + type + ")";
  }
  return s.empty() ? "no properties" : "properties " + s;
}

/// Gives the properties their roles and the elements their kinds and
/// minimum record sizes; refuses layouts the reader cannot use.
void assign_roles(Header& h, std::string_view bytes, const std::string& file) {
  auto fail = [&](size_t offset, const std::string& expected, const std::string& found) {
    throw ReadFailure{Status::Code::InvalidInput, detail::text_position(file, bytes, offset) + "expected " +
                                                      expected + ", found " + found};
  };
  auto token_at = [&](size_t offset) {
    return describe_at(bytes.data() + offset, bytes.data() + bytes.size());
  };
  bool have_faces = false, have_strips = false;
  for (Element& e : h.elements) {
    for (const Property& p : e.properties) {
      e.stride += p.list ? scalar_size(p.count_type) : scalar_size(p.type);
      ++e.values;
      if (p.list) e.fixed = false;
    }
    if (e.name == "vertex") {
      if (h.vertex) fail(e.name_offset, "a single 'vertex' element", "a second one");
      e.kind = Kind::Vertex;
      h.vertex = &e;
      bool u = false, v = false;
      for (Property& p : e.properties) {
        const Role role = p.name == "x"             ? Role::X
                          : p.name == "y"           ? Role::Y
                          : p.name == "z"           ? Role::Z
                          : is_u_name(p.name) && !u ? Role::U
                          : is_v_name(p.name) && !v ? Role::V
                                                    : Role::Skip;
        if (role == Role::Skip) continue;
        if (p.list) fail(p.offset, "a scalar property " + quoted(p.name) + " on element 'vertex'", "a list");
        p.role = role;
        u = u || role == Role::U;
        v = v || role == Role::V;
      }
      int xyz = 0;
      for (const Property& p : e.properties)
        xyz += p.role == Role::X || p.role == Role::Y || p.role == Role::Z;
      if (xyz != 3)
        fail(e.name_offset, "properties 'x', 'y' and 'z' on element 'vertex'", property_summary(e));
      h.has_uv = u && v;
      if (!h.has_uv)
        for (Property& p : e.properties)
          if (p.role == Role::U || p.role == Role::V) p.role = Role::Skip;
    } else if (e.name == "face" || e.name == "tristrips") {
      const bool strips = e.name == "tristrips";
      if (strips ? have_strips : have_faces)
        fail(e.name_offset, "a single " + quoted(e.name) + " element", "a second one");
      (strips ? have_strips : have_faces) = true;
      e.kind = strips ? Kind::Strips : Kind::Face;
      Property* indices = nullptr;
      for (Property& p : e.properties)
        if (p.name == "vertex_indices" || p.name == "vertex_index") {
          indices = &p;
          break;
        }
      const std::string layout =
          "a property 'list <integer type> <integer type> vertex_indices' on element " + quoted(e.name);
      if (!indices) fail(e.name_offset, layout, property_summary(e));
      if (!indices->list) fail(indices->offset, layout, "a scalar " + token_at(indices->offset));
      if (!is_integer(indices->type))
        fail(indices->type_offset,
             "an integer type for the entries of " + quoted(indices->name) + " on " + quoted(e.name),
             token_at(indices->type_offset));
      indices->role = Role::Indices;
    }
  }
  if (!h.vertex)
    throw ReadFailure{Status::Code::InvalidInput, file + ": no vertices: elements are " + element_summary(h) +
                                                      "; vertices are read from 'vertex'"};
  if (!have_faces && !have_strips)
    throw ReadFailure{Status::Code::InvalidInput, file + ": no faces: elements are " + element_summary(h) +
                                                      "; faces are read from 'face' or 'tristrips'"};
  if (h.vertex->count > detail::kMaxVertices)
    fail(h.vertex->count_offset, detail::kMaxVerticesText, token_at(h.vertex->count_offset));
}

/// Refuses a count the rest of the file cannot hold, before anything is
/// allocated for it: each record of an element needs at least its fixed
/// bytes (binary) or one number of two bytes, a token and a separator, per
/// scalar and list length (ASCII); elements before it have taken theirs.
void check_counts(const Header& h, std::string_view bytes, const std::string& file) {
  const bool ascii = h.format == DataFormat::Ascii;
  uint64_t left = bytes.size() - h.data_offset; // bytes not yet claimed by earlier elements
  for (const Element& e : h.elements) {
    const uint64_t need = ascii ? e.values : e.stride; // numbers (ASCII) or bytes (binary) per record
    if (need == 0) continue;
    // In ASCII the first number needs one byte, every later one two.
    const uint64_t most = (ascii ? (left + 1) / 2 : left) / need;
    if (e.count > most) {
      const std::string each = ascii ? std::to_string(need) + " numbers each, 2 bytes per number at least"
                                     : std::to_string(need) + " bytes each at least";
      throw ReadFailure{Status::Code::InvalidInput,
                        detail::text_position(file, bytes, e.count_offset) + "expected " +
                            detail::count_expectation(quoted(e.name), most, each, left) + ", found " +
                            describe_at(bytes.data() + e.count_offset, bytes.data() + bytes.size())};
    }
    const uint64_t used = e.count * need * (ascii ? 2 : 1);
    left = used < left ? left - used : 0;
  }
}

// ---- data sources ---------------------------------------------------------------

/// "vertex 7", "face 3", "tristrips list 0", "element 'range_grid' 5".
std::string record_name(const Element& e, uint64_t i) {
  switch (e.kind) {
  case Kind::Vertex: return "vertex " + std::to_string(i);
  case Kind::Face: return "face " + std::to_string(i);
  case Kind::Strips: return "tristrips list " + std::to_string(i);
  case Kind::Other: break;
  }
  return "element " + quoted(e.name) + " " + std::to_string(i);
}

/// ASCII data: numbers separated by white space, any layout of lines.
class AsciiSource {
public:
  AsciiSource(std::string_view bytes, size_t start, const std::string& file)
      : n_(bytes, start, false, file) {}

  void start_record(const Element&, uint64_t) {}

  template <class What> float real(Scalar, const What& what) { return n_.real(what); }
  template <class What> int64_t integer(Scalar, const What& what) { return n_.integer(what); }
  /// Skipped values must still be numbers: anything else means the lines do
  /// not hold what the header says, and reading on would misplace values.
  template <class What> void skip_scalar(Scalar, const What& what) { n_.real(what); }
  template <class What> uint64_t list_length(const Property&, const What& what) {
    return n_.length([&] { return "the length of " + what(); });
  }
  template <class What> void skip_entries(Scalar t, uint64_t n, const What& what) {
    for (uint64_t k = 0; k < n; ++k)
      skip_scalar(t, what);
  }
  template <class What> void skip_fixed(const Element& e, const What& what) {
    for (uint64_t i = 0; i < e.count; ++i)
      for (const Property& p : e.properties)
        skip_scalar(p.type, [&] { return what(p, i); });
  }

  [[noreturn]] void fail_value(const std::string& expected) const { n_.fail_value(expected); }
  std::string message_value(const std::string& expected) const { return n_.message_value(expected); }

  void finish(MeshReadStats&) {
    n_.expect_end("the end of the file after the last element (the header's counts are used up)");
  }

private:
  detail::TextNumbers n_;
};

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

/// Binary data of either endianness.
template <bool kBigEndian> class BinarySource {
public:
  BinarySource(std::string_view bytes, size_t start, const std::string& file)
      : begin_(bytes.data()), p_(bytes.data() + start), end_(bytes.data() + bytes.size()), file_(file) {}

  void start_record(const Element& e, uint64_t i) {
    if (remaining() < e.stride)
      fail_short(
          e.stride, [&] { return record_name(e, i); }, e.fixed ? "" : "at least ");
  }

  template <class What> float real(Scalar t, const What& what) {
    take(t, what);
    switch (t) {
    case Scalar::Float32: {
      const uint32_t u = load<uint32_t>(value_);
      float f;
      std::memcpy(&f, &u, 4);
      return f;
    }
    case Scalar::Float64: return to_float(as_double(value_));
    default: return static_cast<float>(as_int(value_, t));
    }
  }
  template <class What> int64_t integer(Scalar t, const What& what) {
    take(t, what);
    return as_int(value_, t);
  }
  template <class What> void skip_scalar(Scalar t, const What& what) { take(t, what); }
  template <class What> uint64_t list_length(const Property& p, const What& what) {
    const int64_t n = integer(p.count_type, [&] { return "the length of " + what(); });
    if (n < 0) fail_value("the length of " + what() + " (0 or more)");
    const uint64_t size = scalar_size(p.type);
    if (static_cast<uint64_t>(n) > remaining() / size) {
      throw ReadFailure{Status::Code::InvalidInput, detail::byte_position(file_, offset(p_)) + "expected " +
                                                        std::to_string(static_cast<uint64_t>(n) * size) +
                                                        " bytes for the " + std::to_string(n) +
                                                        " entries of " + what() + ", found " +
                                                        std::to_string(remaining()) + " (the file ends)"};
    }
    return static_cast<uint64_t>(n);
  }
  template <class What> void skip_entries(Scalar t, uint64_t n, const What&) {
    p_ += n * scalar_size(t); // list_length checked the room
  }
  template <class What> void skip_fixed(const Element& e, const What&) {
    p_ += e.count * e.stride; // check_counts checked the room
  }

  [[noreturn]] void fail_value(const std::string& expected) const {
    throw ReadFailure{Status::Code::InvalidInput, message_value(expected)};
  }
  std::string message_value(const std::string& expected) const {
    return detail::byte_position(file_, offset(value_)) + "expected " + expected + ", found " + value_text();
  }

  void finish(MeshReadStats& stats) { stats.trailing_bytes = remaining(); }

private:
  static constexpr bool kSwap = kBigEndian != kHostBigEndian;

  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  size_t offset(const char* p) const { return static_cast<size_t>(p - begin_); }

  template <class What> [[noreturn]] void fail_short(size_t n, const What& what, const char* at_least) const {
    throw ReadFailure{Status::Code::InvalidInput, detail::byte_position(file_, offset(p_)) + "expected " +
                                                      at_least + std::to_string(n) + " bytes of " + what() +
                                                      ", found " + std::to_string(remaining()) +
                                                      " (the file ends)"};
  }

  template <class What> void take(Scalar t, const What& what) {
    const size_t n = scalar_size(t);
    if (remaining() < n) fail_short(n, what, "");
    value_ = p_;
    type_ = t;
    p_ += n;
  }

  template <class T> static T load(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    if constexpr (kSwap) {
      if constexpr (sizeof(T) == 2) v = static_cast<T>(__builtin_bswap16(v));
      if constexpr (sizeof(T) == 4) v = static_cast<T>(__builtin_bswap32(v));
      if constexpr (sizeof(T) == 8) v = static_cast<T>(__builtin_bswap64(v));
    }
    return v;
  }
  static double as_double(const char* p) {
    const uint64_t u = load<uint64_t>(p);
    double d;
    std::memcpy(&d, &u, 8);
    return d;
  }
  static int64_t as_int(const char* p, Scalar t) {
    switch (t) {
    case Scalar::Int8: return static_cast<int8_t>(*p);
    case Scalar::UInt8: return static_cast<uint8_t>(*p);
    case Scalar::Int16: return static_cast<int16_t>(load<uint16_t>(p));
    case Scalar::UInt16: return load<uint16_t>(p);
    case Scalar::Int32: return static_cast<int32_t>(load<uint32_t>(p));
    case Scalar::UInt32: return load<uint32_t>(p);
    case Scalar::Float32:
    case Scalar::Float64: break; // not reached: the header makes lengths and indices integers
    }
    return 0;
  }
  /// A double as the nearest float, as IEEE rounding gives it: infinity
  /// from the midpoint between the largest float and 2^128 on (the caller
  /// refuses it), without an out-of-range conversion, which C++ leaves
  /// undefined.
  static float to_float(double d) {
    constexpr double kOverflow = 0x1.ffffffp+127;
    if (d >= kOverflow) return std::numeric_limits<float>::infinity();
    if (d <= -kOverflow) return -std::numeric_limits<float>::infinity();
    return static_cast<float>(d);
  }

  /// The last value read, as a number.
  std::string value_text() const {
    char buf[40];
    if (type_ == Scalar::Float32 || type_ == Scalar::Float64) {
      double d = type_ == Scalar::Float64 ? as_double(value_) : 0;
      if (type_ == Scalar::Float32) {
        const uint32_t u = load<uint32_t>(value_);
        float f;
        std::memcpy(&f, &u, 4);
        d = f;
      }
      std::snprintf(buf, sizeof buf, "%.9g", d);
    } else {
      std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(as_int(value_, type_)));
    }
    return buf;
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  const std::string& file_;
  const char* value_ = nullptr;
  Scalar type_ = Scalar::UInt8;
};

// ---- the data ---------------------------------------------------------------------

/// Reads every element in file order from one source.
template <class Source> class DataReader {
public:
  DataReader(Source& src, const Header& h, MeshData& mesh, MeshReadStats& stats, detail::FaceRule& rule)
      : src_(src), h_(h), mesh_(mesh), stats_(stats), rule_(rule), vertex_count_(h.vertex->count) {}

  void run() {
    for (const Element& e : h_.elements) {
      switch (e.kind) {
      case Kind::Vertex: read_vertices(e); break;
      case Kind::Face: read_faces(e); break;
      case Kind::Strips: read_strips(e); break;
      case Kind::Other: skip_element(e); break;
      }
    }
    src_.finish(stats_);
  }

private:
  static std::string property_of(const Property& p, const Element& e, uint64_t i) {
    return "property " + quoted(p.name) + " of " + record_name(e, i);
  }

  void skip(const Property& p, const Element& e, uint64_t i) {
    auto what = [&] { return property_of(p, e, i); };
    if (!p.list) {
      src_.skip_scalar(p.type, what);
    } else {
      const uint64_t n = src_.list_length(p, what);
      src_.skip_entries(p.type, n, what);
    }
  }

  float finite(const Property& p, uint64_t i, const char* what) {
    const float f =
        src_.real(p.type, [&] { return std::string("the ") + what + " of vertex " + std::to_string(i); });
    if (!std::isfinite(f))
      src_.fail_value(std::string("a finite number for the ") + what + " of vertex " + std::to_string(i));
    return f;
  }

  void read_vertices(const Element& e) {
    mesh_.positions.reserve(e.count); // check_counts bounded it by the bytes
    mesh_.has_uv = h_.has_uv;
    if (h_.has_uv) mesh_.uvs.reserve(e.count);
    for (uint64_t i = 0; i < e.count; ++i) {
      src_.start_record(e, i);
      Vec3 p;
      Vec2 uv;
      for (const Property& prop : e.properties) {
        switch (prop.role) {
        case Role::X: p.x = finite(prop, i, "x coordinate"); break;
        case Role::Y: p.y = finite(prop, i, "y coordinate"); break;
        case Role::Z: p.z = finite(prop, i, "z coordinate"); break;
        case Role::U: uv.x = finite(prop, i, "u texture coordinate"); break;
        case Role::V: uv.y = finite(prop, i, "v texture coordinate"); break;
        default: skip(prop, e, i); break;
        }
      }
      mesh_.positions.push_back(p);
      if (h_.has_uv) mesh_.uvs.push_back(uv);
    }
  }

  /// A vertex index, checked against the vertex count: false when it is
  /// out of range and the rule (lenient) drops the face.
  template <class What> bool index(const Property& p, const What& what, uint32_t* out) {
    const int64_t v = src_.integer(p.type, [&] { return "a vertex index for " + what(); });
    if (v < 0 || static_cast<uint64_t>(v) >= vertex_count_) {
      out_of_range(what);
      return false;
    }
    *out = static_cast<uint32_t>(v);
    return true;
  }
  template <class What> void out_of_range(const What& what) {
    rule_.invalid([&] { return src_.message_value(detail::index_expectation(vertex_count_, what())); });
  }

  void read_faces(const Element& e) {
    mesh_.reserve_triangles(e.count); // check_counts bounded it by the bytes
    for (uint64_t i = 0; i < e.count; ++i) {
      src_.start_record(e, i);
      for (const Property& prop : e.properties) {
        if (prop.role != Role::Indices) {
          skip(prop, e, i);
          continue;
        }
        const uint64_t n =
            src_.list_length(prop, [&] { return quoted(prop.name) + " of face " + std::to_string(i); });
        ++stats_.faces;
        bool valid = true;
        if (n < 3) {
          rule_.invalid([&] {
            return src_.message_value("3 or more entries in " + quoted(prop.name) + " of face " +
                                      std::to_string(i) + " (a face has at least 3 corners)");
          });
          valid = false;
        }
        corners_.clear(); // list_length bounded its size by the bytes
        for (uint64_t k = 0; k < n; ++k) {
          auto what = [&] { return "corner " + std::to_string(k) + " of face " + std::to_string(i); };
          uint32_t v = 0;
          if (!valid) {
            // The face is already dropped: the rest is read, not judged.
            src_.integer(prop.type, [&] { return "a vertex index for " + what(); });
          } else if (index(prop, what, &v)) {
            corners_.push_back(v);
          } else {
            valid = false;
          }
        }
        if (valid) mesh_.add_fan(corners_, stats_);
      }
    }
  }

  void read_strips(const Element& e) {
    for (uint64_t i = 0; i < e.count; ++i) {
      src_.start_record(e, i);
      for (const Property& prop : e.properties) {
        if (prop.role != Role::Indices) {
          skip(prop, e, i);
          continue;
        }
        const uint64_t n = src_.list_length(
            prop, [&] { return quoted(prop.name) + " of tristrips list " + std::to_string(i); });
        ++stats_.strips;
        if (n >= 3) mesh_.reserve_triangles(n - 2); // list_length bounded it by the bytes
        const int64_t restart = unsigned_max(prop.type);
        uint64_t position = 0; // in the current strip
        uint32_t a = 0, b = 0;
        for (uint64_t k = 0; k < n; ++k) {
          auto what = [&] {
            return "entry " + std::to_string(k) + " of tristrips list " + std::to_string(i) + " (or -1)";
          };
          const int64_t v = src_.integer(prop.type, [&] { return "a vertex index for " + what(); });
          if (v == -1 || v == restart) {
            position = 0;
            continue;
          }
          if (v < 0 || static_cast<uint64_t>(v) >= vertex_count_) {
            // Lenient: the strip ends here, as at a -1; its triangles so far stay.
            out_of_range(what);
            position = 0;
            continue;
          }
          const uint32_t c = static_cast<uint32_t>(v);
          if (position >= 2) {
            // Odd triangles of a strip are wound the other way round.
            if (position % 2 == 0)
              mesh_.add_triangle(a, b, c, stats_);
            else
              mesh_.add_triangle(b, a, c, stats_);
          }
          a = b;
          b = c;
          ++position;
        }
      }
    }
  }

  void skip_element(const Element& e) {
    // An element without properties holds no bytes, whatever its count
    // (which check_counts cannot bound): nothing to loop over.
    if (e.properties.empty()) return;
    if (e.fixed) {
      src_.skip_fixed(e, [&](const Property& p, uint64_t i) { return property_of(p, e, i); });
      return;
    }
    for (uint64_t i = 0; i < e.count; ++i) {
      src_.start_record(e, i);
      for (const Property& prop : e.properties)
        skip(prop, e, i);
    }
  }

  Source& src_;
  const Header& h_;
  MeshData& mesh_;
  MeshReadStats& stats_;
  detail::FaceRule& rule_;
  const uint64_t vertex_count_;
  std::vector<uint32_t> corners_; ///< of the current face
};

template <class Source>
void read_data(Source src, const Header& h, MeshData& mesh, MeshReadStats& stats, detail::FaceRule& rule) {
  DataReader<Source>(src, h, mesh, stats, rule).run();
}

} // namespace

Status read_ply(std::string_view bytes, const std::string& file_name, const std::string& object_name,
                Document* doc, MeshReadStats* stats, const MeshReadOptions& options) {
  return detail::run_reader(file_name, [&] {
    Header h = HeaderParser(bytes, file_name).parse();
    assign_roles(h, bytes, file_name);
    check_counts(h, bytes, file_name);
    MeshData mesh;
    MeshReadStats counts;
    detail::FaceRule rule(options, counts);
    switch (h.format) {
    case DataFormat::Ascii:
      read_data(AsciiSource(bytes, h.data_offset, file_name), h, mesh, counts, rule);
      break;
    case DataFormat::BinaryLittle:
      read_data(BinarySource<false>(bytes, h.data_offset, file_name), h, mesh, counts, rule);
      break;
    case DataFormat::BinaryBig:
      read_data(BinarySource<true>(bytes, h.data_offset, file_name), h, mesh, counts, rule);
      break;
    }
    if (mesh.triangles.empty()) {
      throw ReadFailure{Status::Code::InvalidInput,
                        file_name + ": no faces: elements are " + element_summary(h) +
                            "; faces are read from 'face' or 'tristrips'" + detail::skipped_note(counts)};
    }
    *doc = detail::make_document(std::move(mesh), object_name);
    if (stats) *stats = counts;
  });
}

} // namespace aam::interop
