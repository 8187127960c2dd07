// Document helpers: track tables, lookups, equality and first difference.
#include <aam/aamio.h>

#include <cstring>
#include <sstream>
#include <type_traits>

namespace aam {

static_assert(sizeof(Vec3) == 12 && sizeof(Vec2) == 8 && sizeof(Color) == 12,
              "positions, texture vertices and colors are read and written as packed float32");
static_assert(sizeof(Triangle) == 16 && sizeof(TexTriangle) == 12,
              "triangle records have the binary record's layout");

namespace {

struct TrackInfo {
  const char* tag;
  int floats;
  bool flag;
};
// AAM.md, "Animation tracks": floats per key after the frame number.
constexpr TrackInfo kTracks[] = {
    {"PsBez", 9, true},  {"RtBez", 9, true},  {"ScBez", 13, true}, {"PsSam", 3, false},
    {"RtSam", 4, false}, {"ScSam", 7, false}, {"RtTcb", 9, false}, {"RtIPA", 3, false},
};

} // namespace

int track_floats_per_key(TrackKind kind) {
  return kTracks[static_cast<int>(kind)].floats;
}
bool track_has_flag(TrackKind kind) {
  return kTracks[static_cast<int>(kind)].flag;
}
const char* track_tag(TrackKind kind) {
  return kTracks[static_cast<int>(kind)].tag;
}

size_t Object::triangle_count() const {
  size_t n = 0;
  for (const Group& g : groups)
    n += g.triangles.size();
  return n;
}

size_t Document::triangle_count() const {
  size_t n = 0;
  for (const Object& o : objects)
    n += o.triangle_count();
  return n;
}

size_t Document::vertex_count() const {
  size_t n = 0;
  for (const Object& o : objects)
    n += o.positions.size();
  return n;
}

const Material* find_material(const Document& doc, int32_t material_id) {
  if (material_id < 0) return nullptr;
  // Mat# numbers are progressive, so the id is normally the index.
  if (static_cast<size_t>(material_id) < doc.materials.size() &&
      doc.materials[static_cast<size_t>(material_id)].id == material_id)
    return &doc.materials[static_cast<size_t>(material_id)];
  for (const Material& m : doc.materials)
    if (m.id == material_id) return &m;
  return nullptr;
}

const Material* group_material(const Document& doc, const Object& object, const Group& group) {
  const Material* m = find_material(doc, object.material_id);
  if (!m || !m->is_multi() || m->sub_materials->empty()) return m;
  if (group.id < 0) return nullptr;
  return &(*m->sub_materials)[static_cast<size_t>(group.id) % m->sub_materials->size()];
}

int texture_layer_of_stream(const Material* material, int stream_count, int stream) {
  if (material && stream_count == 1 && material->primary.flag != Flag::Yes &&
      material->secondary.flag == Flag::Yes)
    return 1; // Tx: N, TS: Y: the one TI: line addresses the lighting map
  return stream;
}

// ---- equality ---------------------------------------------------------------

namespace {

/// Walks two documents in parallel and records the path to the first
/// difference. Vectors of plain data compare with memcmp first, so equal
/// documents cost one pass over their bytes.
class Differ {
public:
  std::string result;

  bool done() const { return !result.empty(); }

  void doc(const Document& a, const Document& b) {
    value("header", static_cast<int>(a.header), static_cast<int>(b.header));
    materials("materials", a.materials, b.materials);
    value("smoothing_groups_enabled", a.smoothing_groups_enabled, b.smoothing_groups_enabled);
    value("frame_count", a.frame_count, b.frame_count);
    value("animation_mode", static_cast<int>(a.animation_mode), static_cast<int>(b.animation_mode));
    pods("frame_labels", a.frame_labels, b.frame_labels);
    size("objects", a.objects.size(), b.objects.size());
    for (size_t i = 0; i < a.objects.size() && !done(); ++i)
      object("objects[" + std::to_string(i) + "]", a.objects[i], b.objects[i]);
    extras("extras", a.extras, b.extras);
  }

private:
  template <class T> static std::string show(const T& v) {
    std::ostringstream s;
    if constexpr (std::is_same_v<T, float>) s.precision(9);
    if constexpr (std::is_same_v<T, std::string>)
      s << '"' << v << '"';
    else if constexpr (std::is_same_v<T, bool>)
      s << (v ? "true" : "false");
    else
      s << v;
    return s.str();
  }

  static bool same(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
  template <class T> static bool same(const T& a, const T& b) { return a == b; }

  template <class T> void value(const std::string& path, const T& a, const T& b) {
    if (!done() && !same(a, b)) result = path + ": " + show(a) + " vs " + show(b);
  }
  template <class T> void opt(const std::string& path, const std::optional<T>& a, const std::optional<T>& b) {
    if (done()) return;
    if (a.has_value() != b.has_value()) {
      result = path + ": " + (a ? "present" : "absent") + " vs " + (b ? "present" : "absent");
      return;
    }
    if (a) value(path, *a, *b);
  }
  template <class T, size_t N>
  void opt(const std::string& path, const std::optional<std::array<T, N>>& a,
           const std::optional<std::array<T, N>>& b) {
    if (done()) return;
    if (a.has_value() != b.has_value()) {
      result = path + ": " + (a ? "present" : "absent") + " vs " + (b ? "present" : "absent");
      return;
    }
    if (a)
      for (size_t i = 0; i < N; ++i)
        value(path + "[" + std::to_string(i) + "]", (*a)[i], (*b)[i]);
  }
  void opt(const std::string& path, const std::optional<Color>& a, const std::optional<Color>& b) {
    if (done()) return;
    if (a.has_value() != b.has_value()) {
      result = path + ": " + (a ? "present" : "absent") + " vs " + (b ? "present" : "absent");
      return;
    }
    if (a) {
      value(path + ".r", a->r, b->r);
      value(path + ".g", a->g, b->g);
      value(path + ".b", a->b, b->b);
    }
  }
  void size(const std::string& path, size_t a, size_t b) {
    if (!done() && a != b) result = path + ": " + std::to_string(a) + " vs " + std::to_string(b) + " items";
  }

  /// Vectors of plain data (floats compared bit for bit).
  template <class T> void pods(const std::string& path, const std::vector<T>& a, const std::vector<T>& b) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (done()) return;
    size(path, a.size(), b.size());
    if (done() || a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0) return;
    for (size_t i = 0; i < a.size(); ++i) {
      if (std::memcmp(&a[i], &b[i], sizeof(T)) == 0) continue;
      result = path + "[" + std::to_string(i) + "]: differs";
      describe(result, a[i], b[i]);
      return;
    }
  }
  static void describe(std::string& r, const Vec3& a, const Vec3& b) {
    r += " (" + show(a.x) + " " + show(a.y) + " " + show(a.z) + " vs " + show(b.x) + " " + show(b.y) + " " +
         show(b.z) + ")";
  }
  static void describe(std::string& r, const Vec2& a, const Vec2& b) {
    r += " (" + show(a.x) + " " + show(a.y) + " vs " + show(b.x) + " " + show(b.y) + ")";
  }
  static void describe(std::string& r, const Triangle& a, const Triangle& b) {
    r += " (I: " + show(a.v[0]) + " " + show(a.v[1]) + " " + show(a.v[2]) + " " + show(a.smoothing) + " vs " +
         show(b.v[0]) + " " + show(b.v[1]) + " " + show(b.v[2]) + " " + show(b.smoothing) + ")";
  }
  static void describe(std::string& r, const TexTriangle& a, const TexTriangle& b) {
    r += " (TI: " + show(a[0]) + " " + show(a[1]) + " " + show(a[2]) + " vs " + show(b[0]) + " " +
         show(b[1]) + " " + show(b[2]) + ")";
  }
  template <class T> static void describe(std::string& r, const T& a, const T& b) {
    r += " (" + show(a) + " vs " + show(b) + ")";
  }
  static void describe(std::string&, const Color&, const Color&) {}

  void extras(const std::string& path, const std::vector<ExtraLine>& a, const std::vector<ExtraLine>& b) {
    size(path, a.size(), b.size());
    for (size_t i = 0; i < a.size() && !done(); ++i) {
      std::string p = path + "[" + std::to_string(i) + "]";
      value(p + ".after", a[i].after, b[i].after);
      value(p + ".text", a[i].text, b[i].text);
    }
  }

  void materials(const std::string& path, const std::vector<Material>& a, const std::vector<Material>& b) {
    size(path, a.size(), b.size());
    for (size_t i = 0; i < a.size() && !done(); ++i)
      material(path + "[" + std::to_string(i) + "]", a[i], b[i]);
  }

  void material(const std::string& p, const Material& a, const Material& b) {
    value(p + ".id", a.id, b.id);
    opt(p + ".name", a.name, b.name);
    opt(p + ".class_name", a.class_name, b.class_name);
    if (!done() && a.sub_materials.has_value() != b.sub_materials.has_value())
      result = p + ".sub_materials: " + (a.sub_materials ? "present" : "absent") + " vs " +
               (b.sub_materials ? "present" : "absent");
    if (!done() && a.sub_materials) materials(p + ".sub_materials", *a.sub_materials, *b.sub_materials);
    opt(p + ".ambient", a.ambient, b.ambient);
    opt(p + ".diffuse", a.diffuse, b.diffuse);
    opt(p + ".specular", a.specular, b.specular);
    opt(p + ".transparency", a.transparency, b.transparency);
    opt(p + ".shininess", a.shininess, b.shininess);
    opt(p + ".wire_size", a.wire_size, b.wire_size);
    opt(p + ".shading", a.shading, b.shading);
    slot(p + ".primary", a.primary, b.primary);
    slot(p + ".secondary", a.secondary, b.secondary);
    extras(p + ".extras", a.extras, b.extras);
  }

  void slot(const std::string& p, const TextureSlot& a, const TextureSlot& b) {
    value(p + ".flag", static_cast<int>(a.flag), static_cast<int>(b.flag));
    if (done() || a.flag != Flag::Yes) return;
    const Texture &x = a.texture, &y = b.texture;
    opt(p + ".file", x.file, y.file);
    opt(p + ".filtering", x.filtering, y.filtering);
    opt(p + ".channel", x.channel, y.channel);
    opt(p + ".intensity", x.intensity, y.intensity);
    opt(p + ".u_angle", x.u_angle, y.u_angle);
    opt(p + ".v_angle", x.v_angle, y.v_angle);
    opt(p + ".w_angle", x.w_angle, y.w_angle);
    opt(p + ".u_offset", x.u_offset, y.u_offset);
    opt(p + ".v_offset", x.v_offset, y.v_offset);
    opt(p + ".u_tiling", x.u_tiling, y.u_tiling);
    opt(p + ".v_tiling", x.v_tiling, y.v_tiling);
    extras(p + ".extras", x.extras, y.extras);
  }

  void object(const std::string& p, const Object& a, const Object& b) {
    value(p + ".id", a.id, b.id);
    value(p + ".name", a.name, b.name);
    value(p + ".parent", a.parent, b.parent);
    opt(p + ".pivot", a.pivot, b.pivot);
    opt(p + ".mirror", a.mirror, b.mirror);
    opt(p + ".transform", a.transform, b.transform);
    value(p + ".material_id", a.material_id, b.material_id);
    opt(p + ".user_prop", a.user_prop, b.user_prop);
    pods(p + ".positions", a.positions, b.positions);
    size(p + ".frame_positions", a.frame_positions.size(), b.frame_positions.size());
    for (size_t f = 0; f < a.frame_positions.size() && !done(); ++f)
      pods(p + ".frame_positions[" + std::to_string(f) + "]", a.frame_positions[f], b.frame_positions[f]);
    value(p + ".skin.flag", static_cast<int>(a.skin.flag), static_cast<int>(b.skin.flag));
    if (!done() && a.skin.lines != b.skin.lines) result = p + ".skin.lines differ";
    if (!done() && a.colors.has_value() != b.colors.has_value())
      result =
          p + ".colors: " + (a.colors ? "present" : "absent") + " vs " + (b.colors ? "present" : "absent");
    if (!done() && a.colors) pods(p + ".colors", *a.colors, *b.colors);
    pods(p + ".tex_coords", a.tex_coords, b.tex_coords);
    size(p + ".groups", a.groups.size(), b.groups.size());
    for (size_t g = 0; g < a.groups.size() && !done(); ++g) {
      std::string q = p + ".groups[" + std::to_string(g) + "]";
      value(q + ".id", a.groups[g].id, b.groups[g].id);
      pods(q + ".triangles", a.groups[g].triangles, b.groups[g].triangles);
      pods(q + ".tex[0]", a.groups[g].tex[0], b.groups[g].tex[0]);
      pods(q + ".tex[1]", a.groups[g].tex[1], b.groups[g].tex[1]);
      pods(q + ".normal_indices", a.groups[g].normal_indices, b.groups[g].normal_indices);
    }
    pods(p + ".normals", a.normals, b.normals);
    value(p + ".anim_ctrl", static_cast<int>(a.anim_ctrl), static_cast<int>(b.anim_ctrl));
    size(p + ".tracks", a.tracks.size(), b.tracks.size());
    for (size_t t = 0; t < a.tracks.size() && !done(); ++t) {
      std::string q = p + ".tracks[" + std::to_string(t) + "]";
      value(q + ".kind", static_cast<int>(a.tracks[t].kind), static_cast<int>(b.tracks[t].kind));
      pods(q + ".frames", a.tracks[t].frames, b.tracks[t].frames);
      pods(q + ".values", a.tracks[t].values, b.tracks[t].values);
      pods(q + ".flags", a.tracks[t].flags, b.tracks[t].flags);
    }
    extras(p + ".extras", a.extras, b.extras);
  }
};

} // namespace

std::string first_difference(const Document& a, const Document& b) {
  Differ d;
  d.doc(a, b);
  return d.result;
}

bool operator==(const Document& a, const Document& b) {
  return first_difference(a, b).empty();
}

const char* header_tag(Header header) {
  switch (header) {
  case Header::Mesh: return "AAM_MESH";
  case Header::MeshMultiframe: return "AAM_MESH_MULTIFRAME";
  case Header::Character: return "AAM_CHARACTER";
  case Header::Avatar: return "AAM_AVATAR";
  case Header::None: break;
  }
  return "";
}

const char* animation_mode_name(AnimationMode mode) {
  switch (mode) {
  case AnimationMode::Full: return "Full";
  case AnimationMode::Keyframe: return "Keyframe";
  case AnimationMode::None: break;
  }
  return "None";
}

const char* encoding_name(Encoding encoding) {
  return encoding == Encoding::Binary ? "binary" : "text";
}

const char* line_end_name(LineEnd line_end) {
  switch (line_end) {
  case LineEnd::Lf: return "lf";
  case LineEnd::Cr: return "cr";
  case LineEnd::CrLf: break;
  }
  return "crlf";
}

} // namespace aam
