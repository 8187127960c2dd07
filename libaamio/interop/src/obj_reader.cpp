// OBJ reader (see obj_reader.h and read_mesh_file in aam/mesh_files.h).
//
// One pass over the lines: `v`, `vt` and `vn` values go to global lists (OBJ
// indexes them across the whole file), each face is checked, triangulated
// and appended as triangles whose corners hold global indices, in groups
// that record their object and material name. Only then are the objects
// built: each gets the vertices, texture vertices and normals its triangles
// use, and the material names are resolved against every library read
// (a `usemtl` may come before its `mtllib`). Failures are thrown as
// ReadFailure inside and come back from read_obj as a Status.
#include "obj_reader.h"

#include "polygon.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace aam::interop {
namespace {

using detail::describe_at;
using detail::quoted;
using detail::ReadFailure;
using detail::TextCursor;

constexpr uint32_t kNone = UINT32_MAX;

/// Distinct material libraries an OBJ may name (real files name one or two).
constexpr size_t kMaxLibraries = 64;

/// One corner of a face: indices (from 0) into the global v, vt and vn
/// lists; kNone for what the corner does not name.
struct Corner {
  uint32_t v = kNone, t = kNone, n = kNone;
};
struct ObjTriangle {
  Corner c[3];
  uint32_t smoothing = 0;
};
/// Consecutive triangles of one object with one material name (`slot`, an
/// index into the names `usemtl` gave, -1 before any) and one `g`.
struct ObjGroup {
  size_t begin = 0, end = 0; ///< into the triangles
  int32_t slot = -1;
};
struct ObjObject {
  std::string name;
  size_t first_group = 0; ///< its groups run to the next object's first
};

/// The index `i` of an OBJ line (from 1; negative: -1 is the last one read)
/// into a list of `count`, from 0; kNone when 0 or outside the list.
uint32_t resolve(int64_t i, size_t count) {
  if (i > 0) return static_cast<uint64_t>(i) <= count ? static_cast<uint32_t>(i - 1) : kNone;
  if (i < 0 && i >= -static_cast<int64_t>(count))
    return static_cast<uint32_t>(static_cast<int64_t>(count) + i);
  return kNone;
}

bool starts_with_bom(std::string_view bytes) {
  return bytes.size() >= 3 && bytes.compare(0, 3, "\xEF\xBB\xBF") == 0;
}

/// The rest of the logical line at the cursor, without leading and trailing
/// blanks or a comment (a `#` starting a token); blanks between words are
/// kept, and a line continuation becomes one space. The cursor ends at the
/// line end (not consumed). For names: allocates.
std::string rest_of_line(TextCursor& c) {
  std::string out;
  bool first = true;
  for (;;) {
    const char* before = c.pos();
    c.skip_blanks();
    if (c.at_end() || detail::is_line_end(*c.pos())) break;
    if (!first) {
      std::string_view gap(before, static_cast<size_t>(c.pos() - before));
      if (gap.find_first_of("\r\n") != std::string_view::npos)
        out += ' ';
      else
        out.append(gap);
    }
    const std::string_view token = c.token();
    out.append(token);
    c.advance(token.size());
    first = false;
  }
  return out;
}

/// Blank-separated words of a name list ("a.mtl b.mtl").
std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && detail::is_blank(s[i]))
      ++i;
    size_t j = i;
    while (j < s.size() && !detail::is_blank(s[j]))
      ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

// ---- materials --------------------------------------------------------------------

/// What a material the library does not set gets: OpenGL's defaults, the
/// colors XVR's renderer would use for a surface without a material.
Material default_material(const std::string& name) {
  Material m;
  m.name = name;
  m.class_name = "Standard";
  m.ambient = Color{0.2f, 0.2f, 0.2f};
  m.diffuse = Color{0.8f, 0.8f, 0.8f};
  m.specular = Color{0, 0, 0};
  m.transparency = 0.0f;
  m.shininess = 0.0f;
  m.primary.flag = Flag::No;
  m.secondary.flag = Flag::No;
  return m;
}

/// Every material of the libraries an OBJ names, the first definition of a
/// name winning.
struct Library {
  std::vector<Material> materials;
  std::unordered_map<std::string, uint32_t> index;
};

/// Arguments of the texture map options of MTL (`-s 1 1 1 file.png`): a
/// fixed count, or 1 to 3 numbers for -o, -s and -t.
int option_arguments(std::string_view option) {
  static const char* const kOne[] = {"-blendu", "-blendv", "-cc",      "-clamp", "-bm",
                                     "-boost",  "-texres", "-imfchan", "-type"};
  for (const char* o : kOne)
    if (option == o) return 1;
  if (option == "-mm") return 2;
  if (option == "-o" || option == "-s" || option == "-t") return -3;
  return 0; // unknown: its numbers, if any, are skipped
}

/// One MTL file into the library; problems are warnings.
class MtlParser {
public:
  MtlParser(std::string_view bytes, const std::string& file, Library& library, detail::Warnings& warnings)
      : bytes_(bytes), file_(file), c_(bytes, starts_with_bom(bytes) ? 3 : 0, true, true), library_(library),
        warnings_(warnings) {}

  void run() {
    for (;;) {
      c_.skip_blanks();
      if (c_.at_end()) break;
      if (detail::is_line_end(*c_.pos())) {
        c_.take_line_end();
        continue;
      }
      const char* at = c_.pos();
      const std::string_view keyword = c_.token();
      c_.advance(keyword.size());
      statement(keyword, at);
      c_.skip_line();
    }
  }

private:
  void warn(const char* at, const std::string& text) {
    warnings_.add([&] { return detail::text_position(file_, bytes_, c_.offset_of(at)) + text; });
  }
  std::string material_name() const { return quoted(*current_->name); }

  void statement(std::string_view keyword, const char* at) {
    if (keyword == "newmtl") {
      const std::string name = rest_of_line(c_);
      current_ = nullptr;
      if (name.empty()) {
        warn(at, "'newmtl' without a name: the values up to the next 'newmtl' are ignored");
        return;
      }
      if (library_.index.count(name)) {
        warn(at, "material " + quoted(name) + " is defined again: the first definition is kept");
        return;
      }
      library_.index.emplace(name, static_cast<uint32_t>(library_.materials.size()));
      library_.materials.push_back(default_material(name));
      current_ = &library_.materials.back();
      return;
    }
    const bool known = keyword == "Kd" || keyword == "Ka" || keyword == "Ks" || keyword == "Ns" ||
                       keyword == "d" || keyword == "Tr" || keyword == "map_Kd";
    if (!known) return; // Ke, Ni, illum, other maps, PBR extensions: nothing AAM has
    if (!current_) {
      if (!warned_outside_) warn(at, quoted(keyword) + " before any 'newmtl': ignored");
      warned_outside_ = true;
      return;
    }
    if (keyword == "Kd" || keyword == "Ka" || keyword == "Ks") {
      Color color;
      if (!read_color(keyword, &color)) return;
      (keyword == "Kd"   ? current_->diffuse
       : keyword == "Ka" ? current_->ambient
                         : current_->specular) = color;
    } else if (keyword == "Ns") {
      float ns = 0;
      if (read_number(keyword, &ns)) current_->shininess = std::clamp(ns / 1000.0f, 0.0f, 1.0f);
    } else if (keyword == "d") {
      c_.skip_blanks();
      if (c_.token() == "-halo") c_.advance(5);
      float d = 0;
      if (read_number(keyword, &d)) current_->transparency = 1.0f - d;
    } else if (keyword == "Tr") {
      float tr = 0;
      if (read_number(keyword, &tr)) current_->transparency = tr;
    } else {
      texture_map(at);
    }
  }

  /// A finite number on the line; false (warned) otherwise.
  bool read_number(std::string_view keyword, float* out) {
    c_.skip_blanks();
    const char* at = c_.pos();
    if (!c_.take_float(out) || !std::isfinite(*out)) {
      warn(at, "expected a finite number for " + quoted(keyword) + " of material " + material_name() +
                   ", found " + describe_at(at, c_.end()) + "; ignored");
      return false;
    }
    return true;
  }

  /// `r [g b]` (one value is a gray); the spectral and CIE XYZ forms are
  /// warned about and ignored.
  bool read_color(std::string_view keyword, Color* out) {
    c_.skip_blanks();
    const char* at = c_.pos();
    const std::string_view first = c_.token();
    if (first == "spectral" || first == "xyz") {
      warn(at, quoted(keyword) + " " + std::string(first) + " of material " + material_name() +
                   " is not supported (only r g b): ignored");
      return false;
    }
    float v[3];
    if (!read_number(keyword, &v[0])) return false;
    if (c_.at_line_end()) {
      *out = Color{v[0], v[0], v[0]};
      return true;
    }
    if (!read_number(keyword, &v[1]) || !read_number(keyword, &v[2])) return false;
    *out = Color{v[0], v[1], v[2]};
    return true;
  }

  /// `map_Kd [options] file`: the file as written, options skipped.
  void texture_map(const char* at) {
    for (;;) {
      c_.skip_blanks();
      const std::string_view option = c_.token();
      if (option.size() < 2 || option[0] != '-' || (option[1] >= '0' && option[1] <= '9') || option[1] == '.')
        break;
      c_.advance(option.size());
      const int n = option_arguments(option);
      const int most = n < 0 ? -n : n == 0 ? 3 : n;
      for (int k = 0; k < most && !c_.at_line_end(); ++k) {
        // Numeric arguments may be fewer than `most` (-s 2 2): they end at
        // the first word that is no number. Fixed ones (-clamp on) take any.
        float f;
        if (n > 0)
          c_.advance(c_.token().size());
        else if (!c_.take_float(&f))
          break;
      }
    }
    const std::string file = rest_of_line(c_);
    if (file.empty()) {
      warn(at, "'map_Kd' of material " + material_name() + " names no file: ignored");
      return;
    }
    current_->primary.flag = Flag::Yes;
    current_->primary.texture = Texture{};
    current_->primary.texture.file = file;
  }

  std::string_view bytes_;
  const std::string& file_;
  TextCursor c_;
  Library& library_;
  detail::Warnings& warnings_;
  Material* current_ = nullptr; ///< null outside a material (or in one ignored)
  bool warned_outside_ = false;
};

// ---- the OBJ file -----------------------------------------------------------------

/// What kind of statement a skipped keyword is, for the warning.
const char* skipped_kind(std::string_view k) {
  static const char* const kFreeForm[] = {"vp",   "cstype", "deg",  "bmat", "step", "curv", "curv2", "surf",
                                          "parm", "trim",   "hole", "scrv", "sp",   "end",  "con"};
  static const char* const kDisplay[] = {"mg",     "bevel",  "c_interp",   "d_interp",  "lod",
                                         "maplib", "usemap", "shadow_obj", "trace_obj", "ctech",
                                         "stech",  "call",   "csh"};
  for (const char* f : kFreeForm)
    if (k == f) return "free-form geometry is not read";
  for (const char* d : kDisplay)
    if (k == d) return "a display or rendering attribute AAM has no place for";
  return "not an OBJ statement this reader knows";
}

class ObjReader {
public:
  ObjReader(std::string_view bytes, const std::string& file, const std::string& object_name,
            const MaterialLibraryLoader& load_library, detail::FaceRule& rule, MeshReadStats& stats,
            detail::Warnings& warnings)
      : bytes_(bytes), file_(file), object_name_(object_name), load_library_(load_library),
        n_(bytes, starts_with_bom(bytes) ? 3 : 0, true, file, true, true), c_(n_.cursor()), rule_(rule),
        stats_(stats), warnings_(warnings) {}

  void parse() {
    for (;;) {
      c_.skip_blanks();
      if (c_.at_end()) break;
      if (detail::is_line_end(*c_.pos())) {
        c_.take_line_end();
        continue;
      }
      line_ = c_.pos();
      const std::string_view keyword = c_.token();
      c_.advance(keyword.size());
      statement(keyword);
    }
  }

  Document build();

private:
  void statement(std::string_view k) {
    if (k == "v") return vertex();
    if (k == "f" || k == "fo") return face();
    if (k == "vt") return tex_coord();
    if (k == "vn") return normal();
    if (k == "o") return object();
    if (k == "g") {
      group_open_ = false; // group names: AAM groups have none
      return c_.skip_line();
    }
    if (k == "s") return smoothing();
    if (k == "usemtl") return use_material();
    if (k == "mtllib") return material_library();
    if (k == "l") {
      ++stats_.lines;
      return c_.skip_line();
    }
    if (k == "p") {
      ++stats_.points;
      return c_.skip_line();
    }
    skip_statement(k);
  }

  std::string at_text(const char* p) const { return detail::text_position(file_, bytes_, c_.offset_of(p)); }
  void warn(const char* at, const std::string& text) {
    warnings_.add([&] { return at_text(at) + text; });
  }

  /// The statement must end here (blanks and a comment may follow).
  void end_statement(const char* keyword) {
    if (!c_.at_line_end()) n_.fail_at(c_.pos(), std::string("the end of the '") + keyword + "' line");
    c_.take_line_end();
  }

  void vertex() {
    if (positions_.size() >= detail::kMaxVertices) n_.fail_at(line_, detail::kMaxVerticesText);
    const size_t number = positions_.size() + 1; // its OBJ index
    Vec3 p;
    p.x = n_.finite([&] { return "the x coordinate of vertex " + std::to_string(number); });
    p.y = n_.finite([&] { return "the y coordinate of vertex " + std::to_string(number); });
    p.z = n_.finite([&] { return "the z coordinate of vertex " + std::to_string(number); });
    // A weight w, or a color r g b (with alpha): up to 4 numbers, ignored.
    for (int k = 0; k < 4 && !c_.at_line_end(); ++k)
      n_.real([&] { return "the weight or color of vertex " + std::to_string(number); });
    end_statement("v");
    positions_.push_back(p);
  }

  void tex_coord() {
    if (uvs_.size() >= kNone) n_.fail_at(line_, "at most 4294967294 'vt' lines");
    const size_t number = uvs_.size() + 1;
    Vec2 uv;
    uv.x = n_.finite([&] { return "the u of texture coordinate " + std::to_string(number); });
    if (!c_.at_line_end())
      uv.y = n_.finite([&] { return "the v of texture coordinate " + std::to_string(number); });
    if (!c_.at_line_end()) n_.real([&] { return "the w of texture coordinate " + std::to_string(number); });
    end_statement("vt");
    uvs_.push_back(uv);
  }

  void normal() {
    if (normals_.size() >= kNone) n_.fail_at(line_, "at most 4294967294 'vn' lines");
    const size_t number = normals_.size() + 1;
    // NaN is allowed here (some exporters write it for degenerate faces): an
    // object using such a normal gets no normals, with a warning.
    Vec3 n;
    n.x = n_.real([&] { return "the x of normal " + std::to_string(number); });
    n.y = n_.real([&] { return "the y of normal " + std::to_string(number); });
    n.z = n_.real([&] { return "the z of normal " + std::to_string(number); });
    end_statement("vn");
    normals_.push_back(n);
  }

  /// "expected a vt index in 1..4 or -4..-1 (the 4 vt lines so far), found '7'".
  std::string index_message(const char* at, const char* end, const char* kind, size_t count) const {
    const std::string found = "'" + std::string(at, static_cast<size_t>(end - at)) + "'";
    if (count == 0)
      return at_text(at) + "expected a " + kind + " index, but no '" + kind +
             "' line comes before this face, found " + found;
    const std::string n = std::to_string(count);
    return at_text(at) + "expected a " + kind + " index in 1.." + n + " or -" + n + "..-1 (the " + n + " '" +
           kind + "' lines so far), found " + found;
  }

  /// Drops the face (lenient) after the rule counted it; strict mode threw.
  void drop_face() { c_.skip_line(); }

  void face() {
    ++stats_.faces;
    corners_.clear();
    int form = -1; // 1: vt, 2: vn
    const char* first_corner = nullptr;
    while (!c_.at_line_end()) {
      const char* at = c_.pos();
      const char* end = c_.end();
      int64_t index[3] = {0, 0, 0};
      const char* start[3] = {at, nullptr, nullptr};
      const char* stop[3] = {nullptr, nullptr, nullptr};
      const char* q = detail::parse_int(at, end, &index[0]);
      stop[0] = q;
      if (q && q < end && *q == '/') {
        ++q;
        int slot = 1;
        if (q < end && *q == '/') { // v//vn
          ++q;
          slot = 2;
        }
        start[slot] = q;
        q = detail::parse_int(q, end, &index[slot]);
        stop[slot] = q;
        if (slot == 1 && q && q < end && *q == '/') { // v/vt/vn
          start[2] = ++q;
          q = detail::parse_int(q, end, &index[2]);
          stop[2] = q;
        }
      }
      if (!q || !c_.token_ends_at(q))
        n_.fail_at(at, "a face corner (v, v/vt, v//vn or v/vt/vn, with integer indices)");
      c_.set_pos(q);
      const int this_form = (start[1] ? 1 : 0) | (start[2] ? 2 : 0);
      if (form < 0) {
        form = this_form;
        first_corner = at;
      } else if (this_form != form) {
        rule_.invalid([&] {
          static const char* const kForms[] = {"v", "v/vt", "v//vn", "v/vt/vn"};
          return at_text(at) + "expected a corner of the form " + kForms[form] + ", as the face's first (" +
                 describe_at(first_corner, c_.end()) + "), found " + describe_at(at, c_.end());
        });
        return drop_face();
      }
      Corner k;
      k.v = resolve(index[0], positions_.size());
      if (k.v == kNone) {
        rule_.invalid([&] { return index_message(start[0], stop[0], "v", positions_.size()); });
        return drop_face();
      }
      if (start[1]) {
        k.t = resolve(index[1], uvs_.size());
        if (k.t == kNone) {
          rule_.invalid([&] { return index_message(start[1], stop[1], "vt", uvs_.size()); });
          return drop_face();
        }
      }
      if (start[2]) {
        k.n = resolve(index[2], normals_.size());
        if (k.n == kNone) {
          rule_.invalid([&] { return index_message(start[2], stop[2], "vn", normals_.size()); });
          return drop_face();
        }
      }
      corners_.push_back(k);
    }
    if (corners_.size() < 3) {
      rule_.invalid([&] {
        return n_.message_at(c_.pos(), "3 or more corners for the face (it has " +
                                           std::to_string(corners_.size()) + ")");
      });
      return drop_face();
    }
    c_.take_line_end();
    add_polygon();
  }

  void add_polygon() {
    open_group();
    const size_t n = corners_.size();
    if (n == 3) {
      add_triangle(0, 1, 2);
    } else {
      points_.resize(n);
      for (size_t i = 0; i < n; ++i)
        points_[i] = positions_[corners_[i].v];
      pieces_.clear();
      triangulator_.triangulate(points_.data(), n, pieces_);
      for (const detail::CornerTriangle& t : pieces_)
        add_triangle(t[0], t[1], t[2]);
    }
    groups_.back().end = triangles_.size();
  }

  void add_triangle(uint32_t a, uint32_t b, uint32_t c) {
    const Corner &ca = corners_[a], &cb = corners_[b], &cc = corners_[c];
    if (ca.v == cb.v || cb.v == cc.v || ca.v == cc.v) {
      ++stats_.degenerate_triangles;
      return;
    }
    triangles_.push_back({{ca, cb, cc}, smoothing_});
  }

  /// The group faces go to now: a new one after `o`, `g` and `usemtl`.
  void open_group() {
    if (objects_.empty()) objects_.push_back({object_name_, 0});
    if (group_open_) return;
    ObjGroup g;
    g.begin = g.end = triangles_.size();
    g.slot = slot_;
    groups_.push_back(g);
    group_open_ = true;
  }

  void object() {
    std::string name = rest_of_line(c_);
    c_.take_line_end();
    objects_.push_back({name.empty() ? object_name_ : std::move(name), groups_.size()});
    group_open_ = false;
  }

  void smoothing() {
    c_.skip_blanks();
    const char* at = c_.pos();
    const std::string_view word = c_.token();
    int64_t n = 0;
    if (word == "off") {
      n = 0;
      c_.advance(word.size());
    } else if (word == "on") {
      n = 1; // not in the OBJ spec, but written: one group for all
      c_.advance(word.size());
    } else if (!c_.take_int(&n) || n < 0) {
      n_.fail_at(at, "a smoothing group (an integer 0 or more, or 'off')");
    }
    end_statement("s");
    smoothing_ = n == 0 ? 0u : 1u << ((n - 1) % 32);
    any_smoothing_ = true;
  }

  void use_material() {
    c_.skip_blanks();
    const char* at = c_.pos();
    const std::string name = rest_of_line(c_);
    c_.take_line_end();
    group_open_ = false;
    if (name.empty()) {
      slot_ = -1; // no material
      return;
    }
    auto [it, added] = slot_of_name_.try_emplace(name, static_cast<int32_t>(slot_names_.size()));
    if (added) {
      slot_names_.push_back(name);
      slot_at_.push_back(at);
    }
    slot_ = it->second;
  }

  void material_library() {
    c_.skip_blanks();
    const char* at = c_.pos();
    const std::string names = rest_of_line(c_);
    c_.take_line_end();
    if (names.empty()) {
      warn(at, "'mtllib' names no file");
      return;
    }
    if (!load_library_) {
      warn(at, "the material library " + quoted(names) + " is not read here; its materials are unknown");
      return;
    }
    std::string error;
    if (load_once(names, at, &error)) return;
    // Not one file: a list of them (the OBJ spec's form).
    const std::vector<std::string> list = words(names);
    if (list.size() < 2) {
      warn(at, "the material library " + quoted(shown_) + " cannot be read (" + error +
                   "); its materials are unknown");
      return;
    }
    for (const std::string& name : list)
      if (!load_once(name, at, &error))
        warn(at, "the material library " + quoted(shown_) + " cannot be read (" + error +
                     "); its materials are unknown");
  }

  /// Reads and parses the library `name`, unless it was read already; false
  /// (with `*error`, and shown_ naming it) when it cannot be read. Libraries
  /// are read at most kMaxLibraries times in all, so that a file of many
  /// `mtllib` lines cannot make the reader parse one big library over and
  /// over.
  bool load_once(const std::string& name, const char* at, std::string* error) {
    shown_ = name;
    if (!libraries_read_.insert(name).second) return true;
    if (libraries_read_.size() > kMaxLibraries) {
      if (libraries_read_.size() == kMaxLibraries + 1)
        warn(at, "more than " + std::to_string(kMaxLibraries) +
                     " material libraries: this one and those after it are not read");
      return true;
    }
    std::optional<std::string> bytes = load_library_(name, &shown_, error);
    if (!bytes) return false;
    MtlParser(*bytes, shown_, library_, warnings_).run();
    return true;
  }

  void skip_statement(std::string_view keyword) {
    ++stats_.other_statements;
    // The first of each kind is named; past a few kinds, only counted (a
    // file of random keywords must not grow this list).
    if (warned_kinds_.size() < MeshReadStats::kMaxWarnings &&
        std::find(warned_kinds_.begin(), warned_kinds_.end(), keyword) == warned_kinds_.end()) {
      warned_kinds_.emplace_back(keyword);
      warn(line_, describe_at(line_, c_.end()) + " statements skipped (" + skipped_kind(keyword) + ")");
    }
    c_.skip_line();
  }

  void build_object(const ObjObject& obj, size_t first_group, size_t last_group, uint32_t ordinal,
                    Document& doc);
  int32_t material_of(const std::vector<int32_t>& keys, Document& doc);

  std::string_view bytes_;
  const std::string& file_;
  const std::string& object_name_;
  const MaterialLibraryLoader& load_library_;
  detail::TextNumbers n_;
  TextCursor& c_;
  detail::FaceRule& rule_;
  MeshReadStats& stats_;
  detail::Warnings& warnings_;
  const char* line_ = nullptr; ///< start of the current statement

  std::vector<Vec3> positions_;
  std::vector<Vec2> uvs_;
  std::vector<Vec3> normals_;
  std::vector<ObjTriangle> triangles_;
  std::vector<ObjGroup> groups_;
  std::vector<ObjObject> objects_;

  // State that statements set for the faces after them.
  uint32_t smoothing_ = 0;
  bool any_smoothing_ = false;
  int32_t slot_ = -1;
  bool group_open_ = false;

  std::unordered_map<std::string, int32_t> slot_of_name_;
  std::vector<std::string> slot_names_;
  std::vector<const char*> slot_at_; ///< the first `usemtl` naming each, for warnings
  Library library_;
  std::unordered_set<std::string> libraries_read_; ///< names as `mtllib` writes them
  std::string shown_;                              ///< the last library's name for messages
  std::vector<std::string> warned_kinds_;

  // Scratch memory, reused from face to face.
  std::vector<Corner> corners_;
  std::vector<Vec3> points_;
  std::vector<detail::CornerTriangle> pieces_;
  detail::PolygonTriangulator triangulator_;

  // Building: per global index, the ordinal of the last object that used it
  // and its index there.
  std::vector<int32_t> material_of_slot_;
  std::vector<uint32_t> v_stamp_, v_local_, t_stamp_, t_local_, n_stamp_, n_local_;
  std::unordered_map<int32_t, int32_t> single_material_;   ///< library index -> MatID
  std::map<std::vector<int32_t>, int32_t> multi_material_; ///< sub-material keys -> MatID
  detail::UvIndex tv_of_value_;                            ///< of the object being built
};

/// The MatID for an object whose groups use `keys` (library indices, -1 for
/// none) in order of first use: -1, a library material's, or a Multi's.
int32_t ObjReader::material_of(const std::vector<int32_t>& keys, Document& doc) {
  if (keys.size() == 1 && keys[0] < 0) return -1;
  if (keys.size() == 1) {
    auto [it, added] = single_material_.try_emplace(keys[0], static_cast<int32_t>(doc.materials.size()));
    if (added) {
      Material m = library_.materials[static_cast<size_t>(keys[0])];
      m.id = it->second;
      doc.materials.push_back(std::move(m));
    }
    return it->second;
  }
  auto [it, added] = multi_material_.try_emplace(keys, static_cast<int32_t>(doc.materials.size()));
  if (added) {
    Material multi;
    multi.id = it->second;
    multi.class_name = "Multi";
    std::string name = "Multi:";
    std::vector<Material> subs;
    for (size_t i = 0; i < keys.size(); ++i) {
      Material sub =
          keys[i] < 0 ? default_material("default") : library_.materials[static_cast<size_t>(keys[i])];
      sub.id = static_cast<int32_t>(i);
      name += (i ? ", " : " ") + *sub.name;
      subs.push_back(std::move(sub));
    }
    multi.name = name;
    multi.sub_materials = std::move(subs);
    doc.materials.push_back(std::move(multi));
  }
  return it->second;
}

void ObjReader::build_object(const ObjObject& obj, size_t first_group, size_t last_group, uint32_t ordinal,
                             Document& doc) {
  size_t triangle_count = 0;
  bool any_uv = false, all_normals = true;
  for (size_t g = first_group; g < last_group; ++g)
    for (size_t t = groups_[g].begin; t < groups_[g].end; ++t) {
      ++triangle_count;
      any_uv = any_uv || triangles_[t].c[0].t != kNone;
      all_normals = all_normals && triangles_[t].c[0].n != kNone; // a face's corners share one form
    }
  if (triangle_count == 0) return; // an object without triangles is not kept

  Object o;
  o.id = static_cast<int32_t>(doc.objects.size());
  o.name = obj.name;
  o.parent = -1;

  // Vertices: those the triangles use, in file order. Faces usually use one
  // contiguous run of `v` lines, which needs no sort.
  std::vector<uint32_t> used;
  uint32_t lo = kNone, hi = 0;
  for (size_t g = first_group; g < last_group; ++g)
    for (size_t t = groups_[g].begin; t < groups_[g].end; ++t)
      for (const Corner& k : triangles_[t].c)
        if (v_stamp_[k.v] != ordinal) {
          v_stamp_[k.v] = ordinal;
          used.push_back(k.v);
          lo = std::min(lo, k.v);
          hi = std::max(hi, k.v);
        }
  if (size_t(hi - lo) + 1 == used.size()) {
    for (uint32_t v = lo; v <= hi; ++v)
      used[v - lo] = v;
  } else {
    std::sort(used.begin(), used.end());
  }
  o.positions.reserve(used.size());
  for (size_t i = 0; i < used.size(); ++i) {
    v_local_[used[i]] = static_cast<uint32_t>(i);
    o.positions.push_back(positions_[used[i]]);
  }

  // Normals, when every face has them and they are finite.
  if (all_normals) {
    for (size_t g = first_group; g < last_group && all_normals; ++g)
      for (size_t t = groups_[g].begin; t < groups_[g].end && all_normals; ++t)
        for (const Corner& k : triangles_[t].c) {
          if (n_stamp_[k.n] == ordinal) continue;
          const Vec3& n = normals_[k.n];
          if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) {
            warnings_.add([&] {
              return file_ + ": object " + quoted(obj.name) + " uses normal " + std::to_string(k.n + 1) +
                     ", which is not finite: the object gets no normals (the normals filter computes them)";
            });
            all_normals = false;
            o.normals.clear();
            break;
          }
          n_stamp_[k.n] = ordinal;
          n_local_[k.n] = static_cast<uint32_t>(o.normals.size());
          o.normals.push_back(n);
        }
  }

  // Materials of the groups, in order of first use.
  // (A map, not a search of `keys`: a file can give one object a million
  // materials, one face each.)
  std::vector<int32_t> keys;
  std::unordered_map<int32_t, int32_t> sub_of_key;
  auto key_of = [&](const ObjGroup& g) {
    return g.slot < 0 ? -1 : material_of_slot_[static_cast<size_t>(g.slot)];
  };
  for (size_t g = first_group; g < last_group; ++g) {
    if (groups_[g].begin == groups_[g].end) continue;
    const int32_t key = key_of(groups_[g]);
    if (sub_of_key.try_emplace(key, static_cast<int32_t>(keys.size())).second) keys.push_back(key);
  }
  o.material_id = material_of(keys, doc);
  const bool multi = keys.size() > 1;

  // Texture vertices: distinct UVs in order of first use; corners without
  // one get (0, 0), which stands in as the vt after the last one. First the
  // `vt` lines in order of first use (a sequential pass), then their values
  // through the hash table, prefetched ahead: its lookups are cache misses
  // that would otherwise come one at a time.
  if (any_uv) {
    const uint32_t zero = static_cast<uint32_t>(uvs_.size());
    auto uv_of = [&](uint32_t t) { return t == zero ? Vec2{0, 0} : uvs_[t]; };
    std::vector<uint32_t> order;
    for (size_t g = first_group; g < last_group; ++g)
      for (size_t t = groups_[g].begin; t < groups_[g].end; ++t)
        for (const Corner& k : triangles_[t].c) {
          const uint32_t vt = k.t == kNone ? zero : k.t;
          if (t_stamp_[vt] == ordinal) continue;
          t_stamp_[vt] = ordinal;
          order.push_back(vt);
        }
    tv_of_value_.clear();
    tv_of_value_.reserve(order.size());
    constexpr size_t kAhead = 16;
    for (size_t i = 0; i < order.size(); ++i) {
      if (i + kAhead < order.size()) tv_of_value_.prefetch(detail::uv_bits(uv_of(order[i + kAhead])));
      const Vec2 uv = uv_of(order[i]);
      bool added = false;
      t_local_[order[i]] =
          tv_of_value_.find_or_add(detail::uv_bits(uv), static_cast<uint32_t>(o.tex_coords.size()), &added);
      if (added) o.tex_coords.push_back(uv);
    }
  }

  for (size_t g = first_group; g < last_group; ++g) {
    const ObjGroup& og = groups_[g];
    if (og.begin == og.end) continue;
    Group group;
    if (multi) {
      group.id = sub_of_key[key_of(og)];
    } else {
      group.id = std::max(o.material_id, 0);
    }
    const size_t count = og.end - og.begin;
    group.triangles.reserve(count);
    if (any_uv) group.tex[0].reserve(count);
    if (all_normals) group.normal_indices.reserve(count);
    for (size_t t = og.begin; t < og.end; ++t) {
      const ObjTriangle& ot = triangles_[t];
      Triangle tri;
      tri.smoothing = ot.smoothing;
      TexTriangle tex{};
      std::array<uint32_t, 3> normal{};
      for (size_t k = 0; k < 3; ++k) {
        const Corner& c = ot.c[k];
        tri.v[k] = v_local_[c.v];
        if (any_uv) tex[k] = t_local_[c.t == kNone ? uvs_.size() : c.t];
        if (all_normals) normal[k] = n_local_[c.n];
      }
      group.triangles.push_back(tri);
      if (any_uv) group.tex[0].push_back(tex);
      if (all_normals) group.normal_indices.push_back(normal);
    }
    o.groups.push_back(std::move(group));
  }
  doc.objects.push_back(std::move(o));
}

Document ObjReader::build() {
  // Material names to library materials; unknown ones are no material.
  material_of_slot_.assign(slot_names_.size(), -1);
  for (size_t s = 0; s < slot_names_.size(); ++s) {
    auto it = library_.index.find(slot_names_[s]);
    if (it != library_.index.end()) {
      material_of_slot_[s] = static_cast<int32_t>(it->second);
    } else {
      warn(slot_at_[s], "material " + quoted(slot_names_[s]) +
                            " is in no material library read: its faces get no material");
    }
  }

  Document doc;
  doc.header = Header::Mesh;
  doc.smoothing_groups_enabled = any_smoothing_;
  v_stamp_.assign(positions_.size(), 0);
  v_local_.assign(positions_.size(), 0);
  t_stamp_.assign(uvs_.size() + 1, 0); // and one for the (0, 0) of corners without vt
  t_local_.assign(uvs_.size() + 1, 0);
  n_stamp_.assign(normals_.size(), 0);
  n_local_.assign(normals_.size(), 0);
  for (size_t i = 0; i < objects_.size(); ++i) {
    const size_t last = i + 1 < objects_.size() ? objects_[i + 1].first_group : groups_.size();
    build_object(objects_[i], objects_[i].first_group, last, static_cast<uint32_t>(i + 1), doc);
  }
  stats_.unused_vertices = static_cast<size_t>(std::count(v_stamp_.begin(), v_stamp_.end(), 0u));

  if (doc.triangle_count() == 0) {
    throw ReadFailure{Status::Code::InvalidInput, file_ + ": no faces: " + std::to_string(positions_.size()) +
                                                      " 'v' lines and " + std::to_string(stats_.faces) +
                                                      " faces" + detail::skipped_note(stats_)};
  }
  return doc;
}

} // namespace

Status read_obj(std::string_view bytes, const std::string& file_name, const std::string& object_name,
                Document* doc, MeshReadStats* stats, const MeshReadOptions& options,
                const MaterialLibraryLoader& load_library) {
  return detail::run_reader(file_name, [&] {
    MeshReadStats counts;
    detail::FaceRule rule(options, counts);
    detail::Warnings warnings(counts);
    ObjReader reader(bytes, file_name, object_name, load_library, rule, counts, warnings);
    reader.parse();
    Document result = reader.build();
    warnings.finish();
    *doc = std::move(result);
    if (stats) *stats = std::move(counts);
  });
}

} // namespace aam::interop
