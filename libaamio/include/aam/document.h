// aamio — the AAM document model.
//
// A Document holds everything an AAM file can hold, so that reading and then
// writing a file loses nothing (see ../shared/spec/AAM.md, "Materials" to
// "What real files show"). It is plain data: structs and vectors, no hidden
// state, so filters can change it freely and tests can compare it.
//
// Values are stored as the file stores them: 32-bit floats (the binary
// encoding's type, so text -> binary -> text is exact), 32-bit indices.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace aam {

struct Vec2 {
  float x = 0, y = 0;
};
struct Vec3 {
  float x = 0, y = 0, z = 0;
};
struct Color {
  float r = 0, g = 0, b = 0;
};

/// The optional first line naming the kind of file.
enum class Header : uint8_t { None, Mesh, MeshMultiframe, Character, Avatar };

/// How the file was (or will be) encoded: every tag is text in both; binary
/// stores vertex lists, texture-vertex lists and triangles as raw bytes.
enum class Encoding : uint8_t { Text, Binary };

enum class LineEnd : uint8_t { CrLf, Lf, Cr };

/// `Animation_mode:`. Full = one vertex list per frame (multi-frame mesh);
/// Keyframe = characters with animation tracks.
enum class AnimationMode : uint8_t { None, Full, Keyframe };

/// A `Y | N` tag that may also be missing: `Tx:`, `TS:`, `SKIN:`, `Anim_Ctrl:`.
enum class Flag : uint8_t { Absent, No, Yes };

/// A line the reader did not understand, kept verbatim (without indentation
/// and line end) so that the writer puts it back where it was.
///
/// `after` names the known field of the enclosing block that the line
/// follows, as its number in the writer's canonical field order (from 1;
/// 0 = before every field; the numbering is in libaamio/src/format.h). The
/// writer puts the line right after that field, so reading the output gives
/// the same `after`: the position survives any number of round trips.
struct ExtraLine {
  uint32_t after = 0;
  std::string text;
};

/// Where a field was read from: line and column from 1 (counted as
/// Diagnostic counts them) and the byte offset; all 0 when it was not read
/// from a file. Not content: documents compare equal whatever it holds.
struct SourcePosition {
  uint32_t line = 0;
  uint32_t column = 0;
  uint64_t offset = 0;
};

/// A texture block (after `Tx: Y` or `TS: Y`). Every field is optional
/// because files omit some (`Ch:` appears only for secondary maps).
struct Texture {
  std::optional<std::string> file;                ///< FN: image file name (may contain spaces)
  SourcePosition file_position;                   ///< of the FN: tag, when read from a file
  std::optional<std::string> filtering;           ///< Fi: e.g. PYRAMIDAL (ignored by XVR, kept)
  std::optional<int32_t> channel;                 ///< Ch: 3ds Max map channel (5 = self-illumination)
  std::optional<float> intensity;                 ///< In:
  std::optional<float> u_angle, v_angle, w_angle; ///< UA: VA: WA:
  std::optional<float> u_offset, v_offset;        ///< UO: VO:
  std::optional<float> u_tiling, v_tiling;        ///< UT: VT:
  std::vector<ExtraLine> extras;
};

/// `Tx:` / `TS:` of a material: missing, `N`, or `Y` with its block.
struct TextureSlot {
  Flag flag = Flag::Absent;
  Texture texture; ///< meaningful only when flag == Flag::Yes
};

/// A material (`Mat# id { ... }`) or a sub-material (`Sub id { ... }`).
///
/// A multi-material (`Class: Multi`) has `sub_materials`; an object whose
/// `MatID` names it selects, per triangle group, the sub-material whose index
/// is the group id (wrapped modulo the count, as XVR's loader does).
struct Material {
  int32_t id = 0;                                     ///< the number after `Mat#` or `Sub`
  std::optional<std::string> name;                    ///< Name:
  std::optional<std::string> class_name;              ///< Class: Standard, Multi, Color, ...
  std::optional<std::vector<Material>> sub_materials; ///< NSubs: + Sub blocks
  std::optional<Color> ambient, diffuse, specular;    ///< Am: Di: Sp:
  std::optional<float> transparency;                  ///< Tr:
  std::optional<float> shininess;                     ///< Sh: <float>
  std::optional<float> wire_size;                     ///< WS: (3ds Max)
  std::optional<std::string> shading;                 ///< Sh: PHONG|BLINN|METAL (3ds Max)
  TextureSlot primary;                                ///< Tx:
  TextureSlot secondary;                              ///< TS:
  std::vector<ExtraLine> extras;

  bool is_multi() const { return sub_materials.has_value(); }
};

/// One `I:` record: three indices into the object's positions and the
/// 32-bit smoothing-group mask (3ds Max semantics). Same layout as the
/// binary record, 16 bytes.
struct Triangle {
  std::array<uint32_t, 3> v{};
  uint32_t smoothing = 0;
};

/// One `TI:` record: three indices into the object's texture vertices.
using TexTriangle = std::array<uint32_t, 3>;

/// `NEWGROUP: id` ... `ENDGROUP`: triangles sharing one (sub-)material.
///
/// `tex[k]` holds the k-th `TI:` line of each triangle; it is empty or has
/// exactly one entry per triangle, and tex[1] is non-empty only if tex[0] is.
/// Which texture layer a stream addresses depends on the material (see
/// texture_layer_of_stream in aamio.h): the streams are in file order.
struct Group {
  int32_t id = 0;
  std::vector<Triangle> triangles;
  std::array<std::vector<TexTriangle>, 2> tex;
  /// Per-corner indices into Object::normals, one entry per triangle, or
  /// empty when the object has no normals. Not part of AAM files (see
  /// Object::normals).
  std::vector<std::array<uint32_t, 3>> normal_indices;

  /// Number of `TI:` lines per triangle: 0, 1 or 2.
  int tex_stream_count() const { return tex[1].empty() ? (tex[0].empty() ? 0 : 1) : 2; }
};

/// The eight track kinds of character animation (AAM.md, "Animation tracks").
enum class TrackKind : uint8_t { PsBez, RtBez, ScBez, PsSam, RtSam, ScSam, RtTcb, RtIPA };

/// Number of floats per key after the frame number (the flag excluded).
int track_floats_per_key(TrackKind kind);
/// Bezier keys end with an integer flag (ignored by XVR, kept).
bool track_has_flag(TrackKind kind);
/// The tag without colon, e.g. "PsBez".
const char* track_tag(TrackKind kind);

/// An animation track: `<Tag>: <key count>` followed by the keys.
struct Track {
  TrackKind kind = TrackKind::PsSam;
  std::vector<int32_t> frames; ///< one per key
  std::vector<float> values;   ///< track_floats_per_key(kind) per key, key after key
  std::vector<int32_t> flags;  ///< one per key for Bezier kinds, else empty

  size_t key_count() const { return frames.size(); }
};

/// `SKIN: N` or `SKIN: Y` with per-vertex bone weights. The weight layout is
/// not documented anywhere we know of, so the lines after `SKIN: Y` are kept
/// verbatim up to the next known tag.
struct Skin {
  Flag flag = Flag::Absent;
  std::vector<std::string> lines;
};

/// An object (`Obj: id name`, `Par: parent`, `{ ... }`) of frame 0, with the
/// positions of the later frames of a `Full` animation.
struct Object {
  int32_t id = 0;
  std::string name;
  int32_t parent = -1;

  // Characters only: pivot (position xyz + orientation quaternion xyzw),
  // mirror flag and the 15-value transform (3x3 rotation row by row,
  // translation xyz, scale xyz).
  std::optional<std::array<float, 7>> pivot;
  std::optional<int32_t> mirror;
  std::optional<std::array<float, 15>> transform;

  int32_t material_id = -1;             ///< MatID: (-1 = no material)
  std::optional<std::string> user_prop; ///< UserProp: (3ds Max; "(null)" when empty)

  std::vector<Vec3> positions;                    ///< V_List of frame 0
  std::vector<std::vector<Vec3>> frame_positions; ///< V_List of frames 1.. (Full only)
  Skin skin;                                      ///< SKIN:
  std::optional<std::vector<Color>> colors;       ///< C_List: per-vertex colors
  std::vector<Vec2> tex_coords;                   ///< TV_List, shared by both layers
  std::vector<Group> groups;                      ///< I_List

  /// Render normals of frame 0, addressed per corner by Group::normal_indices.
  /// AAM has no normal field: the `normals` filter computes them from the
  /// smoothing groups, later filters and the exports (OBJ, PLY, glTF) use
  /// them, and the AAM writer leaves them out. Filters that change the
  /// triangles keep them consistent (or clear them).
  std::vector<Vec3> normals;

  Flag anim_ctrl = Flag::Absent; ///< Anim_Ctrl:
  std::vector<Track> tracks;     ///< after Anim_Ctrl: Y

  std::vector<ExtraLine> extras;

  size_t triangle_count() const;
};

/// A whole AAM file.
struct Document {
  Header header = Header::Mesh;

  /// How the file was read; the writer does not look at these (WriteOptions
  /// decide) and documents compare equal whatever they hold.
  Encoding encoding = Encoding::Text;
  LineEnd line_end = LineEnd::CrLf;

  std::vector<Material> materials;

  bool smoothing_groups_enabled = true; ///< GEOMETRY SmGEnabled
  int32_t frame_count = 1;              ///< NFrames: (animation length for characters)
  AnimationMode animation_mode = AnimationMode::None;
  /// The number after each `Frame:`. Full animation has one per frame
  /// (and every object has frame_labels.size() - 1 frame_positions);
  /// otherwise there is exactly one, normally 0.
  std::vector<int32_t> frame_labels{0};

  std::vector<Object> objects;

  /// Unknown top-level lines and opaque blocks (SHADERS ... ENDSHADERS, avatar
  /// data). `after` names the top-level item before the line: 0 = right
  /// after the header, 1 = after ENDMATERIALS, 2 = after the GEOMETRY line,
  /// 3 = after NObj:, 4 = after NFrames:, 5 = after Animation_mode:,
  /// 6 = after the frames (before ENDGEOMETRY), 7 = after ENDGEOMETRY.
  std::vector<ExtraLine> extras;

  size_t triangle_count() const;
  size_t vertex_count() const;
};

/// Equality of content: every field except Document::encoding and
/// Document::line_end. Floats compare bit for bit (so 0.0 and -0.0 differ).
bool operator==(const Document& a, const Document& b);
inline bool operator!=(const Document& a, const Document& b) {
  return !(a == b);
}

/// The path and values of the first difference between two documents, e.g.
/// "objects[1].groups[0].triangles[7].v[2]: 5 vs 6", or "" when equal. For
/// test failure messages and `aamopt` diagnostics.
std::string first_difference(const Document& a, const Document& b);

/// The material an object's MatID names, or nullptr (-1 or not found).
const Material* find_material(const Document& doc, int32_t material_id);

/// The material a group's triangles use: the object's material, or for a
/// multi-material its sub-material `group_id mod NSubs` (XVR's rule).
/// nullptr when the object has no material.
const Material* group_material(const Document& doc, const Object& object, const Group& group);

/// Which texture layer (0 = primary `Tx`, 1 = secondary `TS`) the `stream`-th
/// `TI:` line of a group addresses. The layers present are taken in the order
/// primary, secondary (AAM.md): with `Tx: N` and `TS: Y` the single stream is
/// layer 1. Without a material (or with no texture declared) streams map to
/// layers in order.
int texture_layer_of_stream(const Material* material, int stream_count, int stream);

} // namespace aam
