// AAM reader: text and binary encodings -> Document.
//
// One recursive-descent pass over the bytes. The two encodings share every
// tag; they differ only in the payload of V_List, TV_List, C_List and the
// triangle records, so one grammar serves both and the payload readers
// switch on `binary_`.
//
// Tolerant where AAM.md says so (missing or stray braces, spaced tag
// spellings, wrapped numbers, unknown lines kept as opaque data: warnings),
// strict where it matters (counts, indices, numbers: errors). Errors are
// thrown as ParseError inside the reader and come out as one Diagnostic; the
// public API never throws.
//
// note: line and column are not tracked while parsing. Diagnostics keep a
// byte offset and are located at the end (cursor.h), so the hot loops only
// move a pointer.
#include <aam/aamio.h>

#include "cursor.h"
#include "format.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <unordered_map>

namespace aam {

namespace detail {
namespace {

struct ParseError {
  size_t offset;
  std::string expected, found, note;
};

struct Pending {
  Severity severity;
  size_t offset;
  std::string expected, found, note;
};

struct TagPeek {
  Tag tag = Tag::Unknown;
  const char* begin = nullptr; ///< first byte of the token
  const char* end = nullptr;   ///< after the tag (spaced spellings: after both words)
  std::string_view token;      ///< the first word as written
};

bool looks_numeric(std::string_view token) {
  if (token.empty()) return false;
  char c = token[0];
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
}

bool is_track_tag(Tag tag) {
  return tag >= Tag::PsBez && tag <= Tag::RtIPA;
}

/// Tags that end a material body (or a texture block) when its closing brace
/// is missing: the next material, the end of the list, or anything outside.
bool ends_material(Tag tag) {
  switch (tag) {
  case Tag::MatNumber:
  case Tag::EndMaterials:
  case Tag::Sub:
  case Tag::Geometry:
  case Tag::Materials: return true;
  default: return false;
  }
}

bool ends_object(Tag tag) {
  return tag == Tag::Obj || tag == Tag::Frame || tag == Tag::EndGeometry;
}

/// Puts opaque lines in the writer's order: by slot (`after`), file order
/// within a slot. File order alone is not enough: fields may come in any
/// order (`Tx: N`, an unknown line, then `Name:`), a repeated field is kept
/// at its own slot, and NObj:/NFrames:/Animation_mode: may be swapped, so
/// a later slot can come first. The writer emits by slot, and documents
/// compare extras in vector order, so without this `read(write(doc))`
/// would differ from `doc` in the order of its extras.
void sort_extras(std::vector<ExtraLine>& extras) {
  std::stable_sort(extras.begin(), extras.end(),
                   [](const ExtraLine& a, const ExtraLine& b) { return a.after < b.after; });
}

void sort_extras(Material& m) {
  sort_extras(m.extras);
  sort_extras(m.primary.texture.extras);
  sort_extras(m.secondary.texture.extras);
  if (m.sub_materials)
    for (Material& sub : *m.sub_materials)
      sort_extras(sub);
}

void sort_extras(Document& doc) {
  sort_extras(doc.extras);
  for (Material& m : doc.materials)
    sort_extras(m);
  for (Object& o : doc.objects)
    sort_extras(o.extras);
}

std::string quote(std::string_view s) {
  return quote_text(s);
}

class Reader {
public:
  Reader(std::string_view bytes, const ReadOptions& options) : bytes_(bytes), c_(bytes), options_(options) {}

  ReadResult run() {
    ReadResult result;
    try {
      parse_file();
      result.document = std::move(doc_);
    } catch (const ParseError& e) {
      error_ = Pending{Severity::Error, e.offset, e.expected, e.found, e.note};
    }
    // One line per kind of warning that was cut short, then the error.
    for (const std::string& expected : dropped_kinds_) {
      const WarningKind& kind = warning_kinds_[expected];
      pending_.push_back({Severity::Warning, kind.first_dropped, expected,
                          std::to_string(kind.count - kMaxWarningsPerKind) + " more like the " +
                              std::to_string(kMaxWarningsPerKind) + " above, from here on",
                          "not listed one by one"});
    }
    if (error_) pending_.push_back(std::move(*error_));
    // Warnings come in parse order, so offsets increase; locate them in one
    // go (the error may point back, e.g. to a count, and costs one rescan).
    result.diagnostics.reserve(pending_.size());
    Locator locator(bytes_, binary_);
    for (Pending& p : pending_) {
      Location loc = locator.at(p.offset);
      Diagnostic d;
      d.severity = p.severity;
      d.file = options_.file_name;
      d.line = loc.line;
      d.column = loc.column;
      d.offset = p.offset;
      d.expected = std::move(p.expected);
      d.found = std::move(p.found);
      d.note = std::move(p.note);
      result.diagnostics.push_back(std::move(d));
    }
    return result;
  }

private:
  // ---- diagnostics -------------------------------------------------------

  [[noreturn]] void fail(const char* at, std::string expected, std::string found, std::string note = {}) {
    throw ParseError{c_.offset_of(at), std::move(expected), std::move(found), std::move(note)};
  }
  [[noreturn]] void fail_here(std::string expected, std::string note = {}) {
    c_.skip_space();
    fail(c_.pos(), std::move(expected), describe_at(c_.pos(), c_.end()), std::move(note));
  }
  void warn(const char* at, std::string expected, std::string found, std::string note = {}) {
    if (options_.strict)
      fail(at, std::move(expected), std::move(found),
           note.empty() ? "a warning, fatal in strict mode" : note + " (fatal in strict mode)");
    // note: a file of a million stray braces must not cost a million stored
    // messages (gigabytes, and a log nobody reads): each kind of warning,
    // told apart by what was expected, is kept kMaxWarningsPerKind times,
    // then counted.
    WarningKind& kind = warning_kinds_[expected];
    if (++kind.count > kMaxWarningsPerKind) {
      if (kind.count == kMaxWarningsPerKind + 1) {
        kind.first_dropped = c_.offset_of(at);
        dropped_kinds_.push_back(expected);
      }
      return;
    }
    pending_.push_back(
        {Severity::Warning, c_.offset_of(at), std::move(expected), std::move(found), std::move(note)});
  }

  // ---- tokens ------------------------------------------------------------

  TagPeek peek_tag() {
    TagPeek t;
    std::string_view token = c_.peek_token();
    t.begin = c_.pos();
    t.token = token;
    t.end = t.begin + token.size();
    t.tag = tag_from_token(token);
    if (t.tag != Tag::Unknown) return t;
    if (token.size() > 4 && token.substr(0, 4) == "Mat#") { // "Mat#0"
      t.tag = Tag::MatNumber;
      t.end = t.begin + 4;
      return t;
    }
    // Spaced spellings ("V List:"): join with the next word on the line.
    const char* q = t.end;
    while (q < c_.end() && is_blank(*q))
      ++q;
    const char* w = q;
    while (w < c_.end() && !is_space(*w))
      ++w;
    Tag joined = tag_from_spaced(token, std::string_view(q, static_cast<size_t>(w - q)));
    if (joined != Tag::Unknown) {
      t.tag = joined;
      t.end = w;
    }
    return t;
  }

  void take(const TagPeek& t) { c_.set_pos(t.end); }

  /// Consumes the expected tag or fails naming what is there.
  void expect_tag(Tag tag, const char* context = nullptr) {
    TagPeek t = peek_tag();
    if (t.tag != tag) {
      std::string what = std::string(tag_text(tag));
      if (context) what += std::string(" ") + context;
      fail(t.begin, what, describe_at(t.begin, c_.end()));
    }
    take(t);
  }

  /// Accepts the opening brace of a block, warning when it is missing.
  void expect_open_brace(const char* block) {
    TagPeek t = peek_tag();
    if (t.tag == Tag::OpenBrace) {
      take(t);
      return;
    }
    warn(t.begin, std::string("{ opening ") + block, describe_at(t.begin, c_.end()),
         "the brace is missing; the tags still show the structure");
  }

  /// After a number: the next byte must separate it from what follows.
  void check_number_end(const char* start, const char* q, const char* what) {
    if (q >= c_.end() || is_space(*q)) return;
    if (*q == '#') // MSVC prints NaN and infinity as -1.#IND, 1.#INF, 1.#QNAN
      fail(start, std::string("a finite number for ") + what, describe_at(start, c_.end()),
           "an MSVC NaN or infinity");
    fail(start, std::string("a number for ") + what, describe_at(start, c_.end()));
  }

  int64_t expect_int(const char* what, int64_t lo, int64_t hi) {
    c_.skip_space();
    const char* start = c_.pos();
    int64_t v = 0;
    bool out_of_range = false;
    const char* q = c_.scan_int(&v, &out_of_range);
    if (!q) {
      if (out_of_range)
        fail(start,
             std::string("an integer for ") + what + " in " + std::to_string(lo) + ".." + std::to_string(hi),
             describe_at(start, c_.end()));
      fail(start, std::string("an integer for ") + what, describe_at(start, c_.end()));
    }
    check_number_end(start, q, what);
    if (v < lo || v > hi)
      fail(start, std::string(what) + " in " + std::to_string(lo) + ".." + std::to_string(hi),
           std::to_string(v));
    c_.set_pos(q);
    return v;
  }

  int32_t expect_i32(const char* what) {
    return static_cast<int32_t>(
        expect_int(what, std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max()));
  }

  float expect_float(const char* what) {
    c_.skip_space();
    const char* start = c_.pos();
    float v = 0;
    bool out_of_range = false;
    const char* q = c_.scan_float(&v, &out_of_range);
    if (!q) {
      if (out_of_range)
        fail(start, std::string("a number within float range for ") + what, describe_at(start, c_.end()));
      fail(start, std::string("a number for ") + what, describe_at(start, c_.end()));
    }
    check_number_end(start, q, what);
    if (!std::isfinite(v))
      fail(start, std::string("a finite number for ") + what, describe_at(start, c_.end()));
    c_.set_pos(q);
    return v;
  }

  template <size_t N> std::array<float, N> expect_floats(const char* what) {
    std::array<float, N> out{};
    for (float& f : out)
      f = expect_float(what);
    return out;
  }

  Color expect_color(const char* what) {
    auto v = expect_floats<3>(what);
    return {v[0], v[1], v[2]};
  }

  /// `Y` or `N` after Tx:, TS:, SKIN:, Anim_Ctrl:.
  Flag expect_yes_no(const char* what) {
    c_.skip_blanks();
    const char* start = c_.pos();
    std::string_view token = c_.peek_token_on_line();
    if (token == "Y" || token == "N") {
      c_.advance(1);
      if (!c_.at_line_end())
        fail(c_.pos(), std::string("end of line after ") + what, describe_at(c_.pos(), c_.end()));
      return token == "Y" ? Flag::Yes : Flag::No;
    }
    fail(start, std::string("Y or N after ") + what, describe_at(start, c_.end()));
  }

  std::string expect_rest_of_line() { return std::string(c_.take_rest_of_line()); }

  /// Where the value after a tag starts (for diagnostics that point at it).
  const char* value_start() {
    c_.skip_space();
    return c_.pos();
  }

  /// A count before a list: in range and small enough that `min_bytes` per
  /// item fit in what is left of the file. Checked before any allocation.
  uint64_t expect_count(const char* what, size_t min_bytes_per_item) {
    c_.skip_space();
    const char* start = c_.pos();
    int64_t n = expect_int(what, 0, std::numeric_limits<int32_t>::max());
    uint64_t need = static_cast<uint64_t>(n) * min_bytes_per_item;
    if (need > c_.remaining())
      fail(start,
           std::string("a ") + what + " the file can hold (at most " +
               std::to_string(c_.remaining() / std::max<size_t>(min_bytes_per_item, 1)) + " in the " +
               std::to_string(c_.remaining()) + " bytes left)",
           std::to_string(n));
    return static_cast<uint64_t>(n);
  }

  /// Binary payloads start right after the count line's LF.
  void expect_binary_payload_start(const char* what) {
    c_.skip_blanks();
    if (c_.starts_with("\r\n")) {
      c_.advance(2);
      return;
    }
    if (c_.starts_with("\n")) {
      c_.advance(1);
      return;
    }
    fail(c_.pos(), std::string("end of line before the binary ") + what, describe_at(c_.pos(), c_.end()));
  }

  // ---- stray braces ------------------------------------------------------

  /// A lone brace where no block opens or closes: AAM.md makes it a warning
  /// (the tags determine the structure), so it is skipped. Returns true when
  /// it took one.
  bool take_stray_brace(const TagPeek& t, const char* expected) {
    if (t.tag != Tag::OpenBrace && t.tag != Tag::CloseBrace) return false;
    warn(t.begin, expected, std::string("a stray ") + (t.tag == Tag::OpenBrace ? "{" : "}"), "ignored");
    take(t);
    return true;
  }

  /// The tag after the token `t` (for telling a stray } from a closing one).
  Tag tag_after(const TagPeek& t) {
    const char* saved = c_.pos();
    c_.set_pos(t.end);
    Tag next = peek_tag().tag;
    c_.set_pos(saved);
    return next;
  }

  // ---- opaque data -------------------------------------------------------

  /// If the next line starts with a word no context knows, keeps it (and the
  /// lines after it up to the next known tag, with any brace block) as
  /// opaque lines and returns true. Numbers are never opaque: a number where
  /// a tag belongs is an error the caller reports.
  bool take_opaque(std::vector<ExtraLine>& extras, uint32_t after) {
    TagPeek t = peek_tag();
    if (t.tag != Tag::Unknown || t.token.empty() || looks_numeric(t.token)) return false;
    warn(t.begin, "a known tag", quote(t.token), "kept as opaque data and written back");
    take_opaque_lines(extras, after);
    return true;
  }

  void take_opaque_lines(std::vector<ExtraLine>& extras, uint32_t after) {
    for (;;) {
      extras.push_back({after, expect_rest_of_line()});
      TagPeek next = peek_tag();
      if (next.token.empty()) return;
      if (next.tag == Tag::OpenBrace) {
        take_brace_block(extras, after);
        next = peek_tag();
        if (next.token.empty()) return;
      }
      if (next.tag != Tag::Unknown) return;
    }
  }

  void take_brace_block(std::vector<ExtraLine>& extras, uint32_t after) {
    const char* open = c_.pos();
    int depth = 0;
    do {
      if (c_.at_end())
        fail(c_.pos(), "} closing the opaque block", "end of file",
             "the block opens at offset " + std::to_string(c_.offset_of(open)));
      std::string line = expect_rest_of_line();
      if (line == "{") ++depth;
      if (line == "}") --depth;
      extras.push_back({after, std::move(line)});
      c_.skip_space();
    } while (depth > 0);
  }

  /// SHADERS ... ENDSHADERS, kept line by line.
  void take_shaders(std::vector<ExtraLine>& extras, uint32_t after) {
    TagPeek t = peek_tag();
    warn(t.begin, "a block aamio interprets", "SHADERS", "kept as opaque data and written back");
    for (;;) {
      if (c_.at_end()) fail(c_.pos(), "ENDSHADERS", "end of file");
      TagPeek line_start = peek_tag();
      bool end = line_start.tag == Tag::EndShaders;
      extras.push_back({after, expect_rest_of_line()});
      if (end) return;
      c_.skip_space();
    }
  }

  // ---- file --------------------------------------------------------------

  void parse_file() {
    detect_line_end();
    if (c_.starts_with("\xEF\xBB\xBF")) {
      warn(c_.pos(), "a tag", "a UTF-8 byte order mark", "skipped");
      c_.advance(3);
    }
    c_.skip_space();
    if (c_.at_end()) fail(c_.pos(), "an AAM file (MATERIALS or a header line)", "an empty file");

    TagPeek t = peek_tag();
    if (t.tag == Tag::Binary) {
      take(t);
      if (!c_.at_line_end()) fail(c_.pos(), "end of line after BINARY", describe_at(c_.pos(), c_.end()));
      binary_ = true;
      doc_.encoding = Encoding::Binary;
      doc_.line_end = LineEnd::Lf;
      t = peek_tag();
    }
    doc_.header = Header::None;
    switch (t.tag) {
    case Tag::HeaderMesh: doc_.header = Header::Mesh; break;
    case Tag::HeaderMeshMultiframe: doc_.header = Header::MeshMultiframe; break;
    case Tag::HeaderCharacter: doc_.header = Header::Character; break;
    case Tag::HeaderAvatar: doc_.header = Header::Avatar; break;
    default: break;
    }
    if (doc_.header != Header::None) {
      take(t);
      if (!c_.at_line_end()) fail(c_.pos(), "end of line after the header", describe_at(c_.pos(), c_.end()));
    }

    take_top_level_extras(kDocHeader);
    parse_materials();
    locate_texture_files();
    take_top_level_extras(kDocMaterials);
    parse_geometry();
    take_top_level_extras(kDocEnd);
    c_.skip_space();
    if (!c_.at_end()) fail_here("end of file after ENDGEOMETRY");
    sort_extras(doc_);
  }

  /// Line and column of every FN: tag, so that commands can point at a
  /// missing texture without scanning the input again. The materials come
  /// first in the file and, as the exporters write them, FN: offsets
  /// increase in the order the materials are walked here (depth-first,
  /// primary before secondary), so one forward scan over the materials
  /// section locates them all; another order costs a rescan, never a wrong
  /// position (Locator restarts for a smaller offset).
  void locate_texture_files() {
    Locator locator(bytes_, binary_);
    auto walk = [&](auto& self, std::vector<Material>& list) -> void {
      for (Material& m : list) {
        for (TextureSlot* slot : {&m.primary, &m.secondary}) {
          SourcePosition& p = slot->texture.file_position;
          if (!slot->texture.file) continue;
          const Location loc = locator.at(p.offset);
          p.line = loc.line;
          p.column = loc.column;
        }
        if (m.sub_materials) self(self, *m.sub_materials);
      }
    };
    walk(walk, doc_.materials);
  }

  void detect_line_end() {
    // An empty std::string_view{} has a null data(), and memchr's pointer
    // must be valid even for 0 bytes (UBSan: nonnull-attribute). No line end
    // gives CR LF below too.
    if (bytes_.empty()) {
      doc_.line_end = LineEnd::CrLf;
      return;
    }
    const char* p = static_cast<const char*>(std::memchr(bytes_.data(), '\n', bytes_.size()));
    const char* cr = static_cast<const char*>(std::memchr(bytes_.data(), '\r', bytes_.size()));
    if (cr && (!p || cr < p)) {
      doc_.line_end = (cr + 1 < bytes_.data() + bytes_.size() && cr[1] == '\n') ? LineEnd::CrLf : LineEnd::Cr;
    } else {
      doc_.line_end = p ? LineEnd::Lf : LineEnd::CrLf;
    }
  }

  void take_top_level_extras(uint32_t after) {
    for (;;) {
      TagPeek t = peek_tag();
      if (t.tag == Tag::Shaders) {
        take_shaders(doc_.extras, after);
        continue;
      }
      // No brace opens or closes a block at the top level.
      if (take_stray_brace(t, "a section tag (MATERIALS, GEOMETRY, NObj:, Frame:, ENDGEOMETRY, ...)"))
        continue;
      if (!take_opaque(doc_.extras, after)) return;
    }
  }

  // ---- materials ---------------------------------------------------------

  void parse_materials() {
    expect_tag(Tag::Materials, "(the material list)");
    expect_tag(Tag::MatCount);
    uint64_t count = expect_count("material count", kMinBytesPerMaterial);
    for (;;) {
      TagPeek t = peek_tag();
      if (t.tag == Tag::EndMaterials) {
        if (doc_.materials.size() < count)
          fail(t.begin,
               "Mat# " + std::to_string(doc_.materials.size()) + " (MatCount: " + std::to_string(count) +
                   " announces " + std::to_string(count) + " materials)",
               "ENDMATERIALS");
        take(t);
        return;
      }
      if (t.tag == Tag::MatNumber) {
        if (doc_.materials.size() >= count)
          fail(t.begin, "ENDMATERIALS (MatCount: " + std::to_string(count) + ")",
               "another material, " + describe_at(t.begin, c_.end()));
        take(t);
        const char* id_at = value_start();
        int32_t id = expect_i32("the material number");
        if (id != static_cast<int32_t>(doc_.materials.size()))
          warn(id_at, "Mat# " + std::to_string(doc_.materials.size()) + " (materials are numbered in order)",
               "Mat# " + std::to_string(id));
        if (!c_.at_line_end()) fail_here("end of line after Mat#");
        doc_.materials.push_back(parse_material_body(id, 0, "the material"));
        continue;
      }
      if (take_stray_brace(t, "Mat# or ENDMATERIALS")) continue;
      // Lines between materials stay with the material before them (at its
      // end); before the first one they go to the top level.
      std::vector<ExtraLine>& extras = doc_.materials.empty() ? doc_.extras : doc_.materials.back().extras;
      uint32_t after = doc_.materials.empty() ? kDocHeader : last_slot(doc_.materials.back());
      if (t.tag == Tag::Shaders) {
        take_shaders(extras, after);
        continue;
      }
      if (take_opaque(extras, after)) continue;
      fail(t.begin, "Mat# or ENDMATERIALS", describe_at(t.begin, c_.end()));
    }
  }

  /// Keeps a repeated field as an opaque line right after the first one (its
  /// own slot), so nothing is lost and a re-read sees the same two lines.
  void keep_duplicate(const TagPeek& t, std::vector<ExtraLine>& extras, uint32_t slot) {
    warn(t.begin, "each field once", "a second " + quote(t.token), "kept as opaque data and written back");
    extras.push_back({slot, expect_rest_of_line()});
  }

  /// Takes the tag of a field not read yet and records its slot in `last`;
  /// a repeated field is kept as an opaque line instead. Returns whether the
  /// caller should read the value.
  bool take_field(bool already_set, const TagPeek& t, uint32_t slot, std::vector<ExtraLine>& extras,
                  uint32_t& last) {
    if (already_set) {
      keep_duplicate(t, extras, slot);
      return false;
    }
    take(t);
    last = slot;
    return true;
  }

  /// The slot of the last field a material has (where trailing lines go).
  static uint32_t last_slot(const Material& m) {
    if (m.secondary.flag != Flag::Absent) return kMatSecondary;
    if (m.primary.flag != Flag::Absent) return kMatPrimary;
    if (m.shading) return kMatShading;
    if (m.wire_size) return kMatWireSize;
    if (m.shininess) return kMatShininess;
    if (m.transparency) return kMatTransparency;
    if (m.specular) return kMatSpecular;
    if (m.diffuse) return kMatDiffuse;
    if (m.ambient) return kMatAmbient;
    if (m.sub_materials) return kMatSubs;
    if (m.class_name) return kMatClass;
    if (m.name) return kMatName;
    return 0;
  }

  Material parse_material_body(int32_t id, int depth, const char* what) {
    if (depth > 64) fail(c_.pos(), "sub-materials nested at most 64 deep", "deeper nesting");
    Material m;
    m.id = id;
    expect_open_brace(what);
    uint32_t last = 0; // slot of the last field read
    auto field = [&](const auto& value, const TagPeek& t, uint32_t slot) {
      return take_field(value.has_value(), t, slot, m.extras, last);
    };
    for (;;) {
      TagPeek t = peek_tag();
      switch (t.tag) {
      case Tag::Name:
        if (field(m.name, t, kMatName)) m.name = expect_rest_of_line();
        continue;
      case Tag::Class:
        if (field(m.class_name, t, kMatClass)) m.class_name = expect_rest_of_line();
        continue;
      case Tag::NSubs:
        if (field(m.sub_materials, t, kMatSubs)) m.sub_materials = parse_sub_materials(depth);
        continue;
      case Tag::Ambient:
        if (field(m.ambient, t, kMatAmbient)) m.ambient = expect_color("Am:");
        continue;
      case Tag::Diffuse:
        if (field(m.diffuse, t, kMatDiffuse)) m.diffuse = expect_color("Di:");
        continue;
      case Tag::Specular:
        if (field(m.specular, t, kMatSpecular)) m.specular = expect_color("Sp:");
        continue;
      case Tag::Transparency:
        if (field(m.transparency, t, kMatTransparency)) m.transparency = expect_float("Tr:");
        continue;
      case Tag::WireSize:
        if (field(m.wire_size, t, kMatWireSize)) m.wire_size = expect_float("WS:");
        continue;
      case Tag::Shininess: {
        // "Sh: 0.1000" is the shininess; 3ds Max adds "Sh: PHONG" (shading type).
        const char* v = t.end;
        while (v < c_.end() && is_blank(*v))
          ++v;
        if (v < c_.end() && looks_numeric(std::string_view(v, 1))) {
          if (field(m.shininess, t, kMatShininess)) m.shininess = expect_float("Sh:");
        } else {
          if (field(m.shading, t, kMatShading)) m.shading = expect_rest_of_line();
        }
        continue;
      }
      case Tag::PrimaryTexture:
      case Tag::SecondaryTexture: {
        TextureSlot& slot = t.tag == Tag::PrimaryTexture ? m.primary : m.secondary;
        if (slot.flag != Flag::Absent) {
          fail(t.begin, "each of Tx: and TS: once per material", "a second " + quote(t.token));
        }
        take(t);
        last = t.tag == Tag::PrimaryTexture ? kMatPrimary : kMatSecondary;
        slot.flag = expect_yes_no(t.tag == Tag::PrimaryTexture ? "Tx:" : "TS:");
        if (slot.flag == Flag::Yes) slot.texture = parse_texture_block();
        continue;
      }
      case Tag::CloseBrace: take(t); return m;
      default: break;
      }
      if (t.tag == Tag::Sub && m.sub_materials)
        fail(t.begin,
             "} closing the multi-material (NSubs: " + std::to_string(m.sub_materials->size()) +
                 " announces " + std::to_string(m.sub_materials->size()) + " sub-materials)",
             "another sub-material, " + describe_at(t.begin, c_.end()));
      if (ends_material(t.tag) || t.token.empty()) {
        warn(t.begin, std::string("} closing ") + what, describe_at(t.begin, c_.end()),
             "the brace is missing; the tags still show the structure");
        return m;
      }
      if (t.tag == Tag::Shaders) {
        take_shaders(m.extras, last);
        continue;
      }
      if (t.tag == Tag::OpenBrace && take_stray_brace(t, "a material field or }")) continue;
      if (take_opaque(m.extras, last)) continue;
      fail(t.begin, "a material field (Name:, Class:, Am:, ...) or }", describe_at(t.begin, c_.end()));
    }
  }

  std::vector<Material> parse_sub_materials(int depth) {
    uint64_t count = expect_count("sub-material count", kMinBytesPerMaterial);
    std::vector<Material> subs;
    // note: no subs.reserve(count). The count is only checked against the
    // bytes left (6 per sub-material), a Material is ~100x that, and each
    // nesting level would reserve again while its parent's reservation is
    // live: 64 levels of "NSubs: <max>" made the reader reserve ~6000x its
    // input. Growing as sub-materials are read keeps memory to what exists.
    for (uint64_t k = 0; k < count; ++k) {
      TagPeek t = peek_tag();
      int32_t id = static_cast<int32_t>(k);
      if (t.tag == Tag::Sub) {
        take(t);
        const char* id_at = value_start();
        id = expect_i32("the sub-material number");
        if (id != static_cast<int32_t>(k))
          warn(id_at, "Sub " + std::to_string(k) + " (sub-materials are numbered in order)",
               "Sub " + std::to_string(id));
      } else if (t.tag == Tag::OpenBrace || t.tag == Tag::Name) {
        warn(t.begin, "Sub " + std::to_string(k), describe_at(t.begin, c_.end()),
             "the Sub line is missing; reading the sub-material that follows");
      } else {
        fail(t.begin,
             "Sub " + std::to_string(k) + " (NSubs: " + std::to_string(count) + " announces " +
                 std::to_string(count) + " sub-materials)",
             describe_at(t.begin, c_.end()));
      }
      subs.push_back(parse_material_body(id, depth + 1, "the sub-material"));
    }
    return subs;
  }

  Texture parse_texture_block() {
    Texture tex;
    expect_open_brace("the texture block");
    uint32_t last = 0; // slot of the last field read
    auto field = [&](const auto& value, const TagPeek& t, uint32_t slot) {
      return take_field(value.has_value(), t, slot, tex.extras, last);
    };
    for (;;) {
      TagPeek t = peek_tag();
      switch (t.tag) {
      case Tag::FileName:
        if (field(tex.file, t, kTexFile)) {
          tex.file_position.offset = c_.offset_of(t.begin);
          tex.file = expect_rest_of_line();
        }
        continue;
      case Tag::Filtering:
        if (field(tex.filtering, t, kTexFiltering)) tex.filtering = expect_rest_of_line();
        continue;
      case Tag::Channel:
        if (field(tex.channel, t, kTexChannel)) tex.channel = expect_i32("Ch:");
        continue;
      case Tag::Intensity:
        if (field(tex.intensity, t, kTexIntensity)) tex.intensity = expect_float("In:");
        continue;
      case Tag::UAngle:
        if (field(tex.u_angle, t, kTexUAngle)) tex.u_angle = expect_float("UA:");
        continue;
      case Tag::VAngle:
        if (field(tex.v_angle, t, kTexVAngle)) tex.v_angle = expect_float("VA:");
        continue;
      case Tag::WAngle:
        if (field(tex.w_angle, t, kTexWAngle)) tex.w_angle = expect_float("WA:");
        continue;
      case Tag::UOffset:
        if (field(tex.u_offset, t, kTexUOffset)) tex.u_offset = expect_float("UO:");
        continue;
      case Tag::VOffset:
        if (field(tex.v_offset, t, kTexVOffset)) tex.v_offset = expect_float("VO:");
        continue;
      case Tag::UTiling:
        if (field(tex.u_tiling, t, kTexUTiling)) tex.u_tiling = expect_float("UT:");
        continue;
      case Tag::VTiling:
        if (field(tex.v_tiling, t, kTexVTiling)) tex.v_tiling = expect_float("VT:");
        continue;
      case Tag::CloseBrace: take(t); return tex;
      default: break;
      }
      bool material_field = t.tag >= Tag::Name && t.tag <= Tag::SecondaryTexture;
      if (material_field || ends_material(t.tag) || t.token.empty()) {
        warn(t.begin, "} closing the texture block", describe_at(t.begin, c_.end()),
             "the brace is missing; the tags still show the structure");
        return tex;
      }
      if (t.tag == Tag::OpenBrace && take_stray_brace(t, "a texture field or }")) continue;
      if (take_opaque(tex.extras, last)) continue;
      fail(t.begin, "a texture field (FN:, Fi:, Ch:, In:, UA: ... VT:) or }", describe_at(t.begin, c_.end()));
    }
  }

  // ---- geometry ----------------------------------------------------------

  void parse_geometry() {
    expect_tag(Tag::Geometry, "(the geometry section)");
    std::string_view flag = c_.peek_token_on_line();
    if (flag == "SmGEnabled") {
      c_.advance(flag.size());
      doc_.smoothing_groups_enabled = true;
    } else if (flag.empty()) {
      doc_.smoothing_groups_enabled = false;
    } else {
      fail(c_.pos(), "SmGEnabled or end of line after GEOMETRY", describe_at(c_.pos(), c_.end()));
    }
    if (!c_.at_line_end()) fail_here("end of line after GEOMETRY SmGEnabled");
    take_top_level_extras(kDocGeometryLine);

    // NObj:, NFrames:, Animation_mode: (any order, each once, all required).
    std::optional<uint64_t> object_count;
    bool have_frames = false, have_mode = false;
    while (!(object_count && have_frames && have_mode)) {
      TagPeek t = peek_tag();
      if (t.tag == Tag::NObj && !object_count) {
        take(t);
        object_count = expect_count("object count", kMinBytesPerObject);
      } else if (t.tag == Tag::NFrames && !have_frames) {
        take(t);
        doc_.frame_count =
            static_cast<int32_t>(expect_int("NFrames:", 0, std::numeric_limits<int32_t>::max()));
        have_frames = true;
      } else if (t.tag == Tag::AnimationMode && !have_mode) {
        take(t);
        c_.skip_blanks();
        const char* at = c_.pos();
        std::string_view mode = c_.peek_token_on_line();
        if (mode == "None")
          doc_.animation_mode = AnimationMode::None;
        else if (mode == "Full")
          doc_.animation_mode = AnimationMode::Full;
        else if (mode == "Keyframe")
          doc_.animation_mode = AnimationMode::Keyframe;
        else
          fail(at, "None, Full or Keyframe after Animation_mode:", describe_at(at, c_.end()));
        c_.advance(mode.size());
        if (!c_.at_line_end()) fail_here("end of line after Animation_mode:");
        have_mode = true;
      } else {
        const char* missing = !object_count ? "NObj:" : !have_frames ? "NFrames:" : "Animation_mode:";
        fail(t.begin, missing, describe_at(t.begin, c_.end()));
      }
      // note: extras after these three lines keep their slot by tag, whatever
      // the order the file gave them in.
      take_top_level_extras(t.tag == Tag::NObj      ? kDocObjectCount
                            : t.tag == Tag::NFrames ? kDocFrameCount
                                                    : kDocAnimationMode);
    }

    doc_.frame_labels.clear();
    for (;;) {
      TagPeek t = peek_tag();
      if (t.tag == Tag::EndGeometry) {
        check_frame_count(t.begin, *object_count);
        take(t);
        return;
      }
      if (t.tag != Tag::Frame)
        fail(t.begin, doc_.frame_labels.empty() ? "Frame:" : "Frame: or ENDGEOMETRY",
             describe_at(t.begin, c_.end()));
      if (!doc_.frame_labels.empty() && doc_.animation_mode != AnimationMode::Full)
        fail(t.begin,
             std::string("ENDGEOMETRY (Animation_mode: ") + animation_mode_name(doc_.animation_mode) +
                 " has a single frame)",
             "a second Frame:");
      if (doc_.animation_mode == AnimationMode::Full &&
          doc_.frame_labels.size() >= static_cast<size_t>(std::max(doc_.frame_count, 1)))
        fail(t.begin, "ENDGEOMETRY (NFrames: " + std::to_string(doc_.frame_count) + ")", "another Frame:");
      take(t);
      doc_.frame_labels.push_back(expect_i32("the frame number"));
      if (!c_.at_line_end()) fail_here("end of line after Frame:");
      parse_frame(*object_count);
      take_top_level_extras(kDocFrames);
    }
  }

  void check_frame_count(const char* at, uint64_t object_count) {
    (void)object_count;
    if (doc_.frame_labels.empty()) fail(at, "Frame: 0 (the objects)", "ENDGEOMETRY");
    if (doc_.animation_mode == AnimationMode::Full &&
        doc_.frame_labels.size() != static_cast<size_t>(doc_.frame_count))
      fail(at,
           "Frame: (NFrames: " + std::to_string(doc_.frame_count) + " announces " +
               std::to_string(doc_.frame_count) + " frames, " + std::to_string(doc_.frame_labels.size()) +
               " read)",
           "ENDGEOMETRY");
  }

  void parse_frame(uint64_t object_count) {
    bool first = doc_.frame_labels.size() == 1;
    expect_open_brace("the frame");
    size_t index = 0;
    for (;;) {
      TagPeek t = peek_tag();
      if (t.tag == Tag::Obj) {
        if (index >= object_count)
          fail(t.begin, "} closing the frame (NObj: " + std::to_string(object_count) + ")", "another Obj:");
        if (first) {
          doc_.objects.emplace_back();
          parse_object(doc_.objects.back());
        } else {
          parse_later_frame_object(doc_.objects[index]);
        }
        ++index;
        continue;
      }
      bool closing = t.tag == Tag::CloseBrace;
      // A } with objects still to come, or a {, is stray.
      if ((closing && index < object_count && tag_after(t) == Tag::Obj) || t.tag == Tag::OpenBrace) {
        take_stray_brace(t, "Obj: or } closing the frame");
        continue;
      }
      if (closing || t.tag == Tag::Frame || t.tag == Tag::EndGeometry || t.token.empty()) {
        if (index < object_count)
          fail(t.begin,
               "Obj: (NObj: " + std::to_string(object_count) + " announces " + std::to_string(object_count) +
                   " objects, " + std::to_string(index) + " read)",
               describe_at(t.begin, c_.end()));
        if (closing) {
          take(t);
        } else {
          warn(t.begin, "} closing the frame", describe_at(t.begin, c_.end()),
               "the brace is missing; the tags still show the structure");
        }
        return;
      }
      // Lines between objects stay with the object before them (at its end);
      // elsewhere they go to the top level, before the frames.
      if (index > 0 && first) {
        const Object& prev = doc_.objects.back();
        if (take_opaque(doc_.objects.back().extras,
                        prev.anim_ctrl != Flag::Absent ? kObjAnimation : kObjGroups))
          continue;
      } else if (take_opaque(doc_.extras, kDocAnimationMode)) {
        continue;
      }
      fail(t.begin, "Obj: or }", describe_at(t.begin, c_.end()));
    }
  }

  // ---- objects -----------------------------------------------------------

  void parse_object(Object& obj) {
    expect_tag(Tag::Obj);
    obj.id = expect_i32("the object id");
    obj.name = expect_rest_of_line();
    expect_tag(Tag::Par, "(the parent id)");
    obj.parent = expect_i32("the parent id");

    uint32_t last = 0;
    bool have_vlist = false, have_tvlist = false, have_ilist = false, have_matid = false;
    auto once = [&](bool& seen, const TagPeek& t, uint32_t slot) {
      if (seen) fail(t.begin, "each object field once", "a second " + quote(t.token));
      seen = true;
      take(t);
      last = slot;
    };
    bool seen_piv = false, seen_mir = false, seen_tm = false, seen_prop = false, seen_skin = false,
         seen_clist = false, seen_anim = false;
    // The PDF's character example puts Piv:, Mir: and TM: before the
    // object's brace, real files inside it; both read the same.
    for (bool before_brace = true; before_brace;) {
      TagPeek t = peek_tag();
      switch (t.tag) {
      case Tag::Piv:
        once(seen_piv, t, kObjPivot);
        obj.pivot = expect_floats<7>("Piv:");
        break;
      case Tag::Mir:
        once(seen_mir, t, kObjMirror);
        obj.mirror = static_cast<int32_t>(expect_int("Mir:", 0, 1));
        break;
      case Tag::TM:
        once(seen_tm, t, kObjTransform);
        obj.transform = expect_floats<15>("TM:");
        break;
      default: before_brace = false;
      }
    }
    expect_open_brace("the object");
    for (;;) {
      TagPeek t = peek_tag();
      switch (t.tag) {
      case Tag::Piv:
        once(seen_piv, t, kObjPivot);
        obj.pivot = expect_floats<7>("Piv:");
        continue;
      case Tag::Mir:
        once(seen_mir, t, kObjMirror);
        obj.mirror = static_cast<int32_t>(expect_int("Mir:", 0, 1));
        continue;
      case Tag::TM:
        once(seen_tm, t, kObjTransform);
        obj.transform = expect_floats<15>("TM:");
        continue;
      case Tag::MatID: {
        once(have_matid, t, kObjMaterial);
        c_.skip_space();
        const char* at = c_.pos();
        obj.material_id = expect_i32("MatID:");
        if (obj.material_id != -1 && !find_material(doc_, obj.material_id))
          fail(at,
               doc_.materials.empty()
                   ? std::string("MatID: -1 (the file has no materials)")
                   : "a material id in 0.." + std::to_string(doc_.materials.size() - 1) + " or -1",
               std::to_string(obj.material_id));
        continue;
      }
      case Tag::UserProp:
        once(seen_prop, t, kObjUserProp);
        obj.user_prop = expect_rest_of_line();
        continue;
      case Tag::VList:
        once(have_vlist, t, kObjPositions);
        parse_positions(obj.positions);
        continue;
      case Tag::Skin:
        once(seen_skin, t, kObjSkin);
        parse_skin(obj.skin);
        continue;
      case Tag::CList:
        once(seen_clist, t, kObjColors);
        obj.colors.emplace();
        parse_colors(*obj.colors);
        continue;
      case Tag::TVList:
        once(have_tvlist, t, kObjTexCoords);
        parse_tex_coords(obj.tex_coords);
        continue;
      case Tag::IList:
        once(have_ilist, t, kObjGroups);
        parse_groups(obj);
        continue;
      case Tag::AnimCtrl:
        once(seen_anim, t, kObjAnimation);
        obj.anim_ctrl = expect_yes_no("Anim_Ctrl:");
        if (obj.anim_ctrl == Flag::Yes) parse_tracks(obj.tracks);
        continue;
      case Tag::CloseBrace:
        take(t);
        finish_object(obj, t.begin, have_vlist, have_ilist, have_matid);
        return;
      default: break;
      }
      if (ends_object(t.tag) || t.token.empty()) {
        warn(t.begin, "} closing the object", describe_at(t.begin, c_.end()),
             "the brace is missing; the tags still show the structure");
        finish_object(obj, t.begin, have_vlist, have_ilist, have_matid);
        return;
      }
      if (is_track_tag(t.tag)) fail(t.begin, "Anim_Ctrl: Y before animation tracks", quote(t.token));
      if (t.tag == Tag::NewGroup)
        fail(t.begin, have_ilist ? "no more groups (I_List: announced fewer)" : "I_List: before NEWGROUP:",
             "NEWGROUP:");
      if (t.tag == Tag::Shaders) {
        take_shaders(obj.extras, last);
        continue;
      }
      if (t.tag == Tag::OpenBrace && take_stray_brace(t, "an object field or }")) continue;
      if (take_opaque(obj.extras, last)) continue;
      fail(t.begin, "an object field (MatID:, V_List:, TV_List:, I_List:, ...) or }",
           describe_at(t.begin, c_.end()));
    }
  }

  void finish_object(Object& obj, const char* at, bool have_vlist, bool have_ilist, bool have_matid) {
    if (!have_vlist) fail(at, "V_List: in object " + quote(obj.name), describe_at(at, c_.end()));
    if (!have_ilist) fail(at, "I_List: in object " + quote(obj.name), describe_at(at, c_.end()));
    if (!have_matid)
      warn(at, "MatID: in object " + quote(obj.name), describe_at(at, c_.end()), "read as MatID: -1");
  }

  void parse_later_frame_object(Object& obj) {
    size_t frame = doc_.frame_labels.size() - 1;
    TagPeek t = peek_tag();
    take(t);
    const char* at = value_start();
    int32_t id = expect_i32("the object id");
    std::string name = expect_rest_of_line();
    if (id != obj.id || name != obj.name)
      fail(at, "Obj: " + std::to_string(obj.id) + " " + obj.name + " (objects keep frame 0's order)",
           "Obj: " + std::to_string(id) + " " + name);
    expect_tag(Tag::Par, "(the parent id)");
    at = value_start();
    int32_t parent = expect_i32("the parent id");
    if (parent != obj.parent)
      fail(at, "Par: " + std::to_string(obj.parent) + " (as in frame 0)", std::to_string(parent));
    expect_open_brace("the object");
    bool have_vlist = false;
    for (;;) {
      TagPeek f = peek_tag();
      if (f.tag == Tag::MatID) {
        take(f);
        c_.skip_space();
        const char* mat_at = c_.pos();
        int32_t mat = expect_i32("MatID:");
        if (mat != obj.material_id)
          fail(mat_at, "MatID: " + std::to_string(obj.material_id) + " (as in frame 0)", std::to_string(mat));
        continue;
      }
      if (f.tag == Tag::UserProp) {
        take(f);
        c_.skip_space();
        const char* prop_at = c_.pos();
        std::string prop = expect_rest_of_line();
        if (!obj.user_prop || prop != *obj.user_prop) fail(prop_at, "UserProp: as in frame 0", quote(prop));
        continue;
      }
      if (f.tag == Tag::VList && !have_vlist) {
        take(f);
        have_vlist = true;
        obj.frame_positions.emplace_back();
        parse_positions(obj.frame_positions.back(), obj.positions.size(), frame);
        continue;
      }
      if (f.tag == Tag::CloseBrace || ends_object(f.tag) || f.token.empty()) {
        if (!have_vlist)
          fail(f.begin, "V_List: of object " + quote(obj.name) + " in frame " + std::to_string(frame),
               describe_at(f.begin, c_.end()));
        if (f.tag == Tag::CloseBrace)
          take(f);
        else
          warn(f.begin, "} closing the object", describe_at(f.begin, c_.end()),
               "the brace is missing; the tags still show the structure");
        return;
      }
      fail(f.begin, "MatID:, V_List: or } (later frames of a Full animation hold positions only)",
           describe_at(f.begin, c_.end()));
    }
  }

  // ---- payloads ----------------------------------------------------------

  /// V_List: n and its positions. For later frames `expected_count` is frame
  /// 0's vertex count, which every frame must repeat.
  void parse_positions(std::vector<Vec3>& out, size_t expected_count = SIZE_MAX, size_t frame = 0) {
    c_.skip_space();
    const char* count_at = c_.pos();
    uint64_t n = expect_count("vertex count", binary_ ? 12 : 3 * kMinTextBytesPerFloat);
    if (expected_count != SIZE_MAX && n != expected_count)
      fail(count_at,
           "V_List: " + std::to_string(expected_count) + " (frame 0's vertex count) in frame " +
               std::to_string(frame),
           std::to_string(n));
    read_floats(reinterpret_cast<float*>(resize_for(out, n)), n, 3, "a vertex coordinate", "vertex");
  }

  void parse_tex_coords(std::vector<Vec2>& out) {
    uint64_t n = expect_count("texture vertex count", binary_ ? 8 : 2 * kMinTextBytesPerFloat);
    read_floats(reinterpret_cast<float*>(resize_for(out, n)), n, 2, "a texture coordinate", "texture vertex");
  }

  void parse_colors(std::vector<Color>& out) {
    // note: no file with C_List was available; the binary encoding is assumed
    // to store it like V_List (n x 3 float32), the exporters' scheme for lists.
    uint64_t n = expect_count("color count", binary_ ? 12 : 3 * kMinTextBytesPerFloat);
    read_floats(reinterpret_cast<float*>(resize_for(out, n)), n, 3, "a color component", "color");
  }

  template <class T> T* resize_for(std::vector<T>& v, uint64_t n) {
    v.resize(static_cast<size_t>(n)); // n was checked against the bytes left
    return v.data();
  }

  /// `items` x `per_item` floats, as text tokens or (binary) raw
  /// little-endian float32 right after the count line.
  void read_floats(float* out, uint64_t items, int per_item, const char* what, const char* item) {
    const uint64_t count = items * static_cast<uint64_t>(per_item);
    if (binary_) {
      expect_binary_payload_start(item);
      size_t bytes = static_cast<size_t>(count) * 4;
      if (c_.remaining() < bytes)
        fail(c_.end(), std::to_string(bytes) + " bytes of binary " + item + " data", "end of file");
      const char* data = c_.pos();
      // An empty list (V_List: 0) has out == nullptr, and memcpy's pointers
      // must be valid even for 0 bytes (UBSan: nonnull-attribute).
      if (bytes > 0) std::memcpy(out, data, bytes); // little-endian, as format.h asserts
      // A float is NaN or infinite when its exponent bits are all set. One
      // branch-free pass (vectorized) tells whether any is; the loop that
      // names the first one runs only then.
      uint32_t non_finite = 0;
      for (uint64_t i = 0; i < count; ++i) {
        uint32_t b;
        std::memcpy(&b, out + i, 4);
        non_finite |= static_cast<uint32_t>((b & 0x7F800000u) == 0x7F800000u);
      }
      for (uint64_t i = 0; non_finite && i < count; ++i) {
        if (!std::isfinite(out[i]))
          fail(data + i * 4, std::string("a finite number for ") + what,
               std::isnan(out[i]) ? "NaN" : "infinity",
               "in binary " + std::string(item) + " " + std::to_string(i / static_cast<uint64_t>(per_item)));
      }
      c_.advance(bytes);
      return;
    }
    const char* p = c_.pos();
    const char* end = c_.end();
    for (uint64_t i = 0; i < count; ++i) {
      while (p < end && is_space(*p))
        ++p;
      bool out_of_range = false;
      const char* q = parse_float(p, end, &out[i], &out_of_range);
      if (!q || (q < end && !is_space(*q)) || !std::isfinite(out[i])) {
        c_.set_pos(p);
        out[i] = expect_float(what); // re-parse to name the problem
      }
      p = q;
    }
    c_.set_pos(p);
  }

  void parse_skin(Skin& skin) {
    skin.flag = expect_yes_no("SKIN:");
    if (skin.flag != Flag::Yes) return;
    TagPeek t = peek_tag();
    warn(t.begin, "SKIN: N or a documented weight layout", "SKIN: Y",
         "the bone weights are kept verbatim up to the next tag and written back");
    for (;;) {
      TagPeek next = peek_tag();
      // A stray { is skipped here as anywhere in an object, and the weights
      // go on after it: written back without the brace, the lines after it
      // read as weights, so they must be weights now (else they were opaque
      // lines at the SKIN: slot and a round trip moved them into the skin).
      if (next.tag == Tag::OpenBrace && take_stray_brace(next, "an object field or }")) continue;
      if (next.token.empty() || next.tag != Tag::Unknown) return;
      skin.lines.push_back(expect_rest_of_line());
    }
  }

  void parse_groups(Object& obj) {
    c_.skip_space();
    const char* count_at = c_.pos();
    uint64_t triangles =
        expect_count("triangle count",
                     binary_ ? kBinaryTriangleTag.size() + kBinaryTriangleBytes : kMinTextBytesPerTriangle);
    uint64_t groups = expect_count("group count", 16 /* "NEWGROUP: 0" + "ENDGROUP" */);
    const Material* material = find_material(doc_, obj.material_id);
    uint64_t read = 0;
    obj.groups.reserve(static_cast<size_t>(groups));
    for (uint64_t g = 0; g < groups; ++g) {
      TagPeek t = peek_tag();
      if (t.tag != Tag::NewGroup)
        fail(t.begin,
             "NEWGROUP: (I_List: " + std::to_string(triangles) + " " + std::to_string(groups) +
                 " announces " + std::to_string(groups) + " groups, " + std::to_string(g) + " read)",
             describe_at(t.begin, c_.end()));
      take(t);
      c_.skip_space();
      const char* id_at = c_.pos();
      Group& group = obj.groups.emplace_back();
      group.id = expect_i32("the group id");
      check_group_id(material, group.id, id_at);
      uint64_t left = triangles - read;
      if (g + 1 == groups) group.triangles.reserve(static_cast<size_t>(left));
      if (binary_) {
        expect_binary_payload_start("triangles");
        parse_binary_records(obj, group, left, triangles);
      } else {
        parse_text_records(obj, group, left, triangles);
      }
      read += group.triangles.size();
    }
    if (read != triangles)
      fail(count_at, "I_List: " + std::to_string(read) + " (the triangles the groups hold)",
           "I_List: " + std::to_string(triangles));
  }

  void check_group_id(const Material* material, int32_t id, const char* at) {
    if (!material || !material->is_multi()) return;
    size_t n = material->sub_materials->size();
    std::string name = material->name ? quote(*material->name) : "material " + std::to_string(material->id);
    if (n == 0) fail(at, "a multi-material with sub-materials", name + " with NSubs: 0");
    if (id < 0)
      fail(at, "a sub-material index 0.." + std::to_string(n - 1) + " of " + name, std::to_string(id));
    if (static_cast<size_t>(id) >= n)
      warn(at, "a sub-material index 0.." + std::to_string(n - 1) + " of " + name, std::to_string(id),
           "XVR wraps it: " + std::to_string(id) + " mod " + std::to_string(n) + " = " +
               std::to_string(static_cast<size_t>(id) % n));
  }

  [[noreturn]] void fail_index(const char* at, const char* list, size_t size, int64_t value) {
    fail(at,
         size == 0 ? std::string("no index (") + list + " is empty)"
                   : std::string("an index into ") + list + " in 0.." + std::to_string(size - 1),
         std::to_string(value));
  }

  [[noreturn]] void fail_stream_count(const char* at, int expected, int found) {
    fail(at,
         std::to_string(expected) + " TI: line" + (expected == 1 ? "" : "s") +
             " after each I: (as after the group's first triangle)",
         std::to_string(found));
  }

  void check_triangle_budget(const Group& group, uint64_t left, uint64_t total, const char* at) {
    if (group.triangles.size() >= left)
      fail(at,
           "ENDGROUP (I_List: " + std::to_string(total) + " announces " + std::to_string(total) +
               " triangles)",
           "another I:");
  }

  /// Reads an int32 index token and checks it against a list size.
  uint32_t text_index(const char*& p, const char* end, const char* list, size_t size) {
    while (p < end && is_space(*p))
      ++p;
    int64_t v = 0;
    bool oor = false;
    const char* q = parse_int(p, end, &v, &oor);
    if (!q || (q < end && !is_space(*q))) {
      c_.set_pos(p);
      expect_int(list[0] == 'T' ? "a texture vertex index" : "a vertex index", 0, INT32_MAX);
      fail(p, "an index", describe_at(p, end)); // not reached: expect_int threw
    }
    if (v < 0 || static_cast<uint64_t>(v) >= size) fail_index(p, list, size, v);
    p = q;
    return static_cast<uint32_t>(v);
  }

  void parse_text_records(Object& obj, Group& group, uint64_t left, uint64_t total) {
    const size_t nv = obj.positions.size();
    const size_t nt = obj.tex_coords.size();
    const char* p = c_.pos();
    const char* end = c_.end();
    int streams = -1; // TI: lines per triangle, fixed by the first triangle
    for (;;) {
      while (p < end && is_space(*p))
        ++p;
      if (end - p >= 3 && p[0] == 'I' && p[1] == ':' && is_space(p[2])) {
        check_triangle_budget(group, left, total, p);
        Triangle tri;
        p += 2;
        for (uint32_t& v : tri.v)
          v = text_index(p, end, "V_List", nv);
        while (p < end && is_space(*p))
          ++p;
        int64_t s = 0;
        bool oor = false;
        const char* q = parse_int(p, end, &s, &oor);
        if (!q || (q < end && !is_space(*q)) || s < INT32_MIN || s > int64_t(UINT32_MAX)) {
          c_.set_pos(p);
          expect_int("the smoothing-group mask", INT32_MIN, UINT32_MAX);
          fail(p, "a smoothing-group mask", describe_at(p, end));
        }
        p = q;
        tri.smoothing = static_cast<uint32_t>(s);
        group.triangles.push_back(tri);
        int found = 0;
        for (; found < 3; ++found) {
          const char* r = p;
          while (r < end && is_space(*r))
            ++r;
          if (!(end - r >= 4 && r[0] == 'T' && r[1] == 'I' && r[2] == ':' && is_space(r[3]))) break;
          if (found == 2) fail(r, "at most 2 TI: lines after an I:", "a third TI:");
          if (streams >= 0 && found >= streams) fail_stream_count(r, streams, found + 1);
          p = r + 3;
          TexTriangle tt;
          for (uint32_t& v : tt)
            v = text_index(p, end, "TV_List", nt);
          group.tex[found].push_back(tt);
        }
        if (streams < 0)
          streams = found;
        else if (found != streams)
          fail_stream_count(p, streams, found);
        continue;
      }
      c_.set_pos(p);
      TagPeek t = peek_tag();
      if (t.tag == Tag::EndGroup) {
        take(t);
        return;
      }
      if (t.tag == Tag::TI) fail(t.begin, "I: before TI:", "TI:");
      fail(t.begin, "I:, TI: or ENDGROUP", describe_at(t.begin, end));
    }
  }

  /// Reserves a binary group's triangles and texture streams before they are
  /// read: once the first record shows how many TI: records follow it, every
  /// record has the same length, so a stride scan over the "I: " markers
  /// counts them. Capacity only (the loop still checks every record), and at
  /// most `left` and what the bytes can hold. Without it every group but the
  /// last grew by doubling, and texture streams always did; the copies took
  /// about a third of the binary read.
  static void reserve_binary_group(Group& group, const char* p, const char* end, uint64_t left) {
    const size_t avail = static_cast<size_t>(end - p);
    auto has = [&](size_t at, std::string_view tag) {
      return at + tag.size() <= avail && std::memcmp(p + at, tag.data(), tag.size()) == 0;
    };
    const size_t tri_record = kBinaryTriangleTag.size() + kBinaryTriangleBytes;
    const size_t tex_record = kBinaryTexTag.size() + kBinaryTexBytes;
    size_t streams = 0;
    while (streams < 2 && has(tri_record + tex_record * streams, kBinaryTexTag))
      ++streams;
    const size_t record = tri_record + tex_record * streams;
    uint64_t n = 0;
    for (size_t at = 0; n < left && at + record <= avail && has(at, kBinaryTriangleTag); at += record)
      ++n;
    group.triangles.reserve(static_cast<size_t>(n));
    for (size_t s = 0; s < streams; ++s)
      group.tex[s].reserve(static_cast<size_t>(n));
  }

  void parse_binary_records(Object& obj, Group& group, uint64_t left, uint64_t total) {
    const uint32_t nv = static_cast<uint32_t>(obj.positions.size());
    const uint32_t nt = static_cast<uint32_t>(obj.tex_coords.size());
    const char* p = c_.pos();
    const char* end = c_.end();
    reserve_binary_group(group, p, end, left);
    int streams = -1;
    for (;;) {
      if (end - p >= 3 && std::memcmp(p, "I: ", 3) == 0) {
        check_triangle_budget(group, left, total, p);
        if (end - p < 3 + 16) fail(p, "a 16-byte binary triangle record after 'I: '", "end of file");
        Triangle tri;
        std::memcpy(&tri, p + 3, 16);
        for (int k = 0; k < 3; ++k)
          if (tri.v[k] >= nv) fail_index(p + 3 + 4 * k, "V_List", nv, static_cast<int32_t>(tri.v[k]));
        group.triangles.push_back(tri);
        p += 19;
        int found = 0;
        while (end - p >= 5 && std::memcmp(p, "\nTI: ", 5) == 0) {
          if (found == 2) fail(p + 1, "at most 2 TI: records after an I:", "a third TI:");
          if (streams >= 0 && found >= streams) fail_stream_count(p + 1, streams, found + 1);
          if (end - p < 5 + 12) fail(p + 1, "a 12-byte binary TI: record", "end of file");
          TexTriangle tt;
          std::memcpy(tt.data(), p + 5, 12);
          for (int k = 0; k < 3; ++k)
            if (tt[k] >= nt) fail_index(p + 5 + 4 * k, "TV_List", nt, static_cast<int32_t>(tt[k]));
          group.tex[found].push_back(tt);
          ++found;
          p += 17;
        }
        if (streams < 0)
          streams = found;
        else if (found != streams)
          fail_stream_count(p, streams, found);
        continue;
      }
      // Between records only the end of the group (after blanks) may come.
      c_.set_pos(p);
      TagPeek t = peek_tag();
      if (t.tag == Tag::EndGroup) {
        take(t);
        return;
      }
      fail(p, "a binary 'I: ' record or ENDGROUP", describe_at(p, end));
    }
  }

  void parse_tracks(std::vector<Track>& tracks) {
    for (;;) {
      TagPeek t = peek_tag();
      if (!is_track_tag(t.tag)) return;
      take(t);
      Track& track = tracks.emplace_back();
      track.kind = static_cast<TrackKind>(static_cast<int>(t.tag) - static_cast<int>(Tag::PsBez));
      const int floats = track_floats_per_key(track.kind);
      const bool flag = track_has_flag(track.kind);
      const size_t tokens = 1 + static_cast<size_t>(floats) + (flag ? 1 : 0);
      uint64_t keys = expect_count("key count", tokens * 2);
      track.frames.reserve(static_cast<size_t>(keys));
      track.values.reserve(static_cast<size_t>(keys) * floats);
      if (flag) track.flags.reserve(static_cast<size_t>(keys));
      for (uint64_t k = 0; k < keys; ++k) {
        track.frames.push_back(expect_i32("the key's frame number"));
        for (int i = 0; i < floats; ++i)
          track.values.push_back(expect_float("a key value"));
        if (flag) track.flags.push_back(expect_i32("the Bezier key's flag"));
      }
    }
  }

  std::string_view bytes_;
  Cursor c_;
  ReadOptions options_;
  bool binary_ = false;
  Document doc_;
  /// How many warnings of one kind (one `expected` text) were seen, and
  /// where the first one not stored was.
  struct WarningKind {
    size_t count = 0;
    size_t first_dropped = 0;
  };
  static constexpr size_t kMaxWarningsPerKind = 100;
  std::unordered_map<std::string, WarningKind> warning_kinds_;
  std::vector<std::string> dropped_kinds_; ///< kinds over the limit, in the order they went over
  std::optional<Pending> error_;
  std::vector<Pending> pending_;
};

} // namespace
} // namespace detail

const Diagnostic* ReadResult::error() const {
  for (const Diagnostic& d : diagnostics)
    if (d.severity == Severity::Error) return &d;
  return nullptr;
}

ReadResult read_memory(std::string_view bytes, const ReadOptions& options) {
  return detail::Reader(bytes, options).run();
}

ReadResult read_file(const std::string& path, ReadOptions options) {
  options.file_name = path;
  std::string error;
  std::optional<std::string> bytes = read_bytes(path, &error);
  if (!bytes) {
    ReadResult result;
    Diagnostic d;
    d.file = path;
    d.expected = "a readable file";
    d.found = error;
    result.diagnostics.push_back(std::move(d));
    return result;
  }
  return read_memory(*bytes, options);
}

} // namespace aam
